// Where a vehicle comes to rest if it brakes from now on: the point a failsafe hold holds, in the
// vehicle's mode logic and in the lockstep simulator's failsafe_hold fault alike. Holding the
// position where the hold began instead makes a fast vehicle overshoot it and fly back against
// whoever is behind it (docs/safety-filter.md, "Neighbours that do not do their half"); PX4's Hold
// likewise places a multicopter's hold point at its braking distance ahead.
#pragma once

#include "pigeon/math_types.hpp"

namespace pigeon {

// position + v |v| / (2 a) for the horizontal velocity v, braking at `deceleration` (a, m/s^2: the
// vehicle's own_braking_deceleration); the altitude stays the position's (the hold keeps its
// height). The position itself when the velocity is not finite or the deceleration not positive.
inline Vector3 braking_stop_point(const Vector3& position, const Vector3& velocity, double deceleration) noexcept {
  Vector3 stop = position;
  const Vector2 horizontal = velocity.head<2>();
  if (!horizontal.allFinite() || !(deceleration > 0.0)) return stop;
  stop.head<2>() += horizontal * horizontal.norm() / (2.0 * deceleration);
  return stop;
}

}  // namespace pigeon
