// The vehicle's mode state machine: sensor silence counted in rate-loop ticks, the failsafe hold and
// its recovery, the latched descent, landing on command, and the set-point each mode flies.
#include "pigeon/vehicle_mode_logic.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "pigeon/braking_stop_point.hpp"
#include "pigeon/parameter_checks.hpp"

namespace pigeon {

const char* vehicle_mode_name(VehicleMode mode) {
  switch (mode) {
    case VehicleMode::Waiting: return "waiting";
    case VehicleMode::Formation: return "formation";
    case VehicleMode::FailsafeHold: return "failsafe-hold";
    case VehicleMode::FailsafeDescend: return "failsafe-descend";
    case VehicleMode::Landing: return "landing";
    case VehicleMode::Landed: return "landed";
  }
  return "?";
}

bool is_airborne_mode(VehicleMode mode) noexcept {
  return mode == VehicleMode::Formation || mode == VehicleMode::FailsafeHold || mode == VehicleMode::FailsafeDescend ||
         mode == VehicleMode::Landing;
}

VehicleModeLogic::VehicleModeLogic(const VehicleModeParameters& parameters, double rate_loop_hz,
                                   double braking_deceleration) {
  const std::string problem = first_parameter_problem(
      {{"braking_deceleration", braking_deceleration, braking_deceleration > 0.0, "> 0 m/s^2"}});
  if (!problem.empty()) throw std::invalid_argument(problem);
  braking_deceleration_ = braking_deceleration;
  set_parameters(parameters, rate_loop_hz);
}

void VehicleModeLogic::set_parameters(const VehicleModeParameters& parameters, double rate_loop_hz) {
  const std::string problem = first_parameter_problem({
      {"rate_loop_hz", rate_loop_hz, rate_loop_hz > 0.0, "> 0 Hz"},
      {"VehicleModeParameters.sensor_timeout", parameters.sensor_timeout, parameters.sensor_timeout > 0.0, "> 0 s"},
      {"VehicleModeParameters.failsafe_hold_time", parameters.failsafe_hold_time, parameters.failsafe_hold_time >= 0.0,
       ">= 0 s"},
      {"VehicleModeParameters.failsafe_recovery_time", parameters.failsafe_recovery_time,
       parameters.failsafe_recovery_time >= 0.0, ">= 0 s"},
      {"VehicleModeParameters.descent_speed", parameters.descent_speed, parameters.descent_speed > 0.0, "> 0 m/s"},
      {"VehicleModeParameters.landed_height", parameters.landed_height, true, "a height in m"},
      {"VehicleModeParameters.landed_vertical_speed", parameters.landed_vertical_speed,
       parameters.landed_vertical_speed > 0.0, "> 0 m/s"},
      {"VehicleModeParameters.landed_thrust_fraction", parameters.landed_thrust_fraction,
       parameters.landed_thrust_fraction > 0.0 && parameters.landed_thrust_fraction < 1.0,
       "in (0, 1): a fraction of the weight"},
      {"VehicleModeParameters.landed_time", parameters.landed_time, parameters.landed_time >= 0.0, ">= 0 s"},
      {"VehicleModeParameters.descent_floor_height", parameters.descent_floor_height, true, "a height in m"},
      {"VehicleModeParameters.station_timeout", parameters.station_timeout, parameters.station_timeout >= 0.0,
       ">= 0 s (0: off)"},
      {"VehicleModeParameters.station_loss_hold_time", parameters.station_loss_hold_time,
       parameters.station_loss_hold_time >= 0.0, ">= 0 s"},
      {"VehicleModeParameters.blind_descent_time_constant", parameters.blind_descent_time_constant,
       parameters.blind_descent_time_constant >= 0.0, ">= 0 s"},
      {"VehicleModeParameters.blind_disarm_margin", parameters.blind_disarm_margin,
       parameters.blind_disarm_margin >= 0.0, ">= 0 s"},
  });
  if (!problem.empty()) throw std::invalid_argument(problem);
  parameters_ = parameters;
  sensor_silence_ticks_ = std::max(1, static_cast<int>(std::ceil(parameters.sensor_timeout * rate_loop_hz - 1e-9)));
}

bool VehicleModeLogic::sensors_fresh() const noexcept {
  return last_sample_sequence_ >= 0 && ticks_without_new_sample_ < sensor_silence_ticks_;
}

// Silence is counted in the ticks this vehicle ran without a new sample, not in wall time: when the
// whole machine stops (a virtual machine's host pausing it for 100-700 ms was seen), the plant and
// the loops stop together and the sensors were not silent.
void VehicleModeLogic::count_tick(std::int64_t sensor_sequence) noexcept {
  if (sensor_sequence != last_sample_sequence_) {
    last_sample_sequence_ = sensor_sequence;
    ticks_without_new_sample_ = 0;
  } else if (ticks_without_new_sample_ < sensor_silence_ticks_) {
    ++ticks_without_new_sample_;
  }
}

void VehicleModeLogic::begin_descent(const Vector3& from, double time, VehicleMode descent_mode) noexcept {
  ground_contact_since_ = -1.0;
  descent_start_ = from;
  descent_start_time_ = time;
  mode_ = descent_mode;
}

// Where braking from here stops, as PX4's Hold does: holding the hold's first position instead, a
// vehicle at speed overshoots it and flies back against whoever follows it.
void VehicleModeLogic::begin_hold(const VehicleModeInputs& inputs, bool station_silent) noexcept {
  hold_position_ = braking_stop_point(inputs.sensor_position, inputs.sensor_velocity, braking_deceleration_);
  hold_start_time_ = inputs.time;
  hold_for_station_ = station_silent;
  if (station_silent) ++station_silence_episodes_;
  mode_ = VehicleMode::FailsafeHold;
}

bool VehicleModeLogic::station_silent(const VehicleModeInputs& inputs) const noexcept {
  return parameters_.station_timeout > 0.0 && inputs.station_silence > parameters_.station_timeout;
}

// When a blind descent from descent_start_ must have reached the ground: at descent_speed, plus
// the time the equal thrusts take to reach that speed from rest, plus a margin.
double VehicleModeLogic::blind_disarm_time() const noexcept {
  const double height = std::max(0.0, descent_start_.z() - parameters_.landed_height);
  return descent_start_time_ + height / parameters_.descent_speed + parameters_.blind_descent_time_constant +
         parameters_.blind_disarm_margin;
}

// The land detector: low, no vertical motion and low thrust, on fresh samples, without a break.
// A non-finite thrust or velocity is no ground contact.
bool VehicleModeLogic::on_the_ground(const VehicleModeInputs& inputs, bool fresh) noexcept {
  const bool contact = fresh && inputs.sensor_position.z() <= parameters_.landed_height &&
                       std::fabs(inputs.sensor_velocity.z()) <= parameters_.landed_vertical_speed &&
                       inputs.collective_thrust_fraction <= parameters_.landed_thrust_fraction;
  if (!contact) {
    ground_contact_since_ = -1.0;
    return false;
  }
  if (ground_contact_since_ < 0.0) ground_contact_since_ = inputs.time;
  return inputs.time - ground_contact_since_ >= parameters_.landed_time;
}

VehicleModeOutput VehicleModeLogic::update(const VehicleModeInputs& inputs) noexcept {
  if (!std::isfinite(inputs.time) || !inputs.sensor_position.allFinite()) {
    ++rejected_inputs_;
    return output(false, true);
  }
  count_tick(inputs.sensor_sequence);
  const bool fresh = sensors_fresh();
  const double now = inputs.time;
  if (is_airborne_mode(mode_) && was_fresh_ && !fresh) ++silence_episodes_;
  if (fresh && !was_fresh_) fresh_since_ = now;
  was_fresh_ = fresh;
  bool entered_formation = false;
  switch (mode_) {
    case VehicleMode::Waiting:
      if (fresh && inputs.plant_flying) {
        entered_formation = true;
        mode_ = VehicleMode::Formation;
      }
      break;
    case VehicleMode::Formation:
      if (!fresh) {
        begin_hold(inputs, false);
      } else if (inputs.land_commanded) {
        begin_descent(inputs.sensor_position, now, VehicleMode::Landing);
      } else if (station_silent(inputs)) {
        begin_hold(inputs, true);
      }
      break;
    case VehicleMode::FailsafeHold:
      if (hold_for_station_ && !fresh) hold_for_station_ = false;  // now the sensors' failsafe
      if (inputs.land_commanded) {
        begin_descent(hold_position_, now, VehicleMode::Landing);
      } else if (hold_for_station_) {
        if (!station_silent(inputs)) {
          mode_ = VehicleMode::Formation;  // the station is heard again
        } else if (now - hold_start_time_ >= parameters_.station_loss_hold_time) {
          begin_descent(hold_position_, now, VehicleMode::FailsafeDescend);
        }
      } else if (fresh && now - fresh_since_ >= parameters_.failsafe_recovery_time) {
        // A short gap (a loaded, non-real-time host) must not ground the swarm: the samples have
        // been back long enough, and the vehicle has flown closed-loop on them meanwhile.
        ++failsafe_recoveries_;
        mode_ = VehicleMode::Formation;
      } else if (now - hold_start_time_ >= parameters_.failsafe_hold_time) {
        begin_descent(hold_position_, now, VehicleMode::FailsafeDescend);
      }
      break;
    case VehicleMode::FailsafeDescend:
    case VehicleMode::Landing:
      if (on_the_ground(inputs, fresh)) {
        mode_ = VehicleMode::Landed;
      } else if (!fresh && now >= blind_disarm_time()) {
        blind_disarmed_ = true;  // blind, it cannot see the ground: it must be there by now
        mode_ = VehicleMode::Landed;
      }
      break;
    case VehicleMode::Landed: break;
  }
  return output(entered_formation, false);
}

VehicleModeOutput VehicleModeLogic::output(bool entered_formation, bool input_rejected) const noexcept {
  VehicleModeOutput result;
  result.mode = mode_;
  result.sensors_fresh = sensors_fresh();
  result.entered_formation = entered_formation;
  result.input_rejected = input_rejected;
  switch (mode_) {
    case VehicleMode::Waiting: result.motors = VehicleMotorDemand::WaitingHover; break;
    case VehicleMode::Landed: result.motors = VehicleMotorDemand::Off; break;
    default:
      if (result.sensors_fresh) {
        result.motors = VehicleMotorDemand::ClosedLoop;
      } else {
        result.motors =
            mode_ == VehicleMode::FailsafeHold ? VehicleMotorDemand::BlindHover : VehicleMotorDemand::BlindDescent;
      }
      break;
  }
  return result;
}

VehicleModeSetpoint VehicleModeLogic::law_setpoint(const KinematicState& formation_reference,
                                                   const Vector3& formation_reference_acceleration,
                                                   double time) const noexcept {
  VehicleModeSetpoint setpoint;
  if (mode_ != VehicleMode::FailsafeHold && mode_ != VehicleMode::FailsafeDescend && mode_ != VehicleMode::Landing) {
    setpoint.reference = formation_reference;
    setpoint.reference_acceleration = formation_reference_acceleration;
    return setpoint;
  }
  setpoint.follows_formation = false;
  if (mode_ == VehicleMode::FailsafeHold) {
    setpoint.reference.position = hold_position_;
    return setpoint;
  }
  // A time that is not finite counts as the descent's start (std::max returns its first argument).
  const double elapsed = std::max(0.0, time - descent_start_time_);
  setpoint.reference.position = descent_start_;
  setpoint.reference.position.z() = descent_start_.z() - parameters_.descent_speed * elapsed;
  if (setpoint.reference.position.z() > parameters_.descent_floor_height) {
    setpoint.reference.velocity.z() = -parameters_.descent_speed;
  } else {
    setpoint.reference.position.z() = parameters_.descent_floor_height;
  }
  return setpoint;
}

}  // namespace pigeon
