// The 6-DOF rigid body of paper eq. (1)-(3) with four lagged motors, linear drag and wind,
// integrated with RK4. Attitude is a unit quaternion (no gimbal lock); Euler angles (ZYX, as R in
// eq. (2)) are derived from it. Motor order and spin directions: see motor_mixer.hpp. Drag acts in
// the body frame (linear_drag per body axis). RK4 integrates the motor lag too: keep dt well below
// 2.7 motor time constants (1 ms against 30 ms by default).
#pragma once

#include "pigeon/math_types.hpp"
#include "pigeon/quadrotor_parameters.hpp"

namespace pigeon {

struct QuadrotorState {
  Vector3 position = Vector3::Zero();            // m, inertial
  Vector3 velocity = Vector3::Zero();            // m/s, inertial
  Quaternion attitude = Quaternion::Identity();  // body to inertial
  Vector3 body_rates = Vector3::Zero();          // rad/s, body frame (p, q, r)
  Vector4 motor_speeds = Vector4::Zero();        // rad/s
};

// Roll, pitch, yaw (phi, theta, psi) of the ZYX convention used by eq. (2).
Vector3 euler_angles_from_quaternion(const Quaternion& attitude) noexcept;
Quaternion quaternion_from_euler_angles(const Vector3& roll_pitch_yaw) noexcept;

class QuadrotorPlant {
 public:
  // Throws std::invalid_argument naming the field when the parameters are invalid.
  explicit QuadrotorPlant(const QuadrotorParameters& parameters = QuadrotorParameters());

  const QuadrotorParameters& parameters() const { return parameters_; }
  const QuadrotorState& state() const { return state_; }
  void set_state(const QuadrotorState& state) { state_ = state; }
  // Hovering at rest at the given position and yaw, motors spinning at hover speed.
  void reset_to_hover(const Vector3& position, double yaw = 0.0);

  // Motor thrust commands in N (clamped to the motor limits), wind velocity in m/s. RK4, no allocation.
  // The ground (z = 0) stops a descending vehicle.
  void step(const Vector4& motor_thrust_commands, const Vector3& wind_velocity, double dt) noexcept;
  // first.step(first_commands, ...) and second.step(second_commands, ...) with the same wind and
  // dt, bit for bit, the two integrated together in the two lanes of SIMD registers.
  static void step_pair(QuadrotorPlant& first, const Vector4& first_commands, QuadrotorPlant& second,
                        const Vector4& second_commands, const Vector3& wind_velocity, double dt) noexcept;
  // The same for four plants, in one AVX register where the processor has AVX (else two pairs).
  static void step_four(QuadrotorPlant* const plants[4], const Vector4* const commands[4], const Vector3& wind_velocity,
                        double dt) noexcept;

  double hover_motor_speed() const;

  // Everything the derivative needs that stays constant during one step: the parameters' part is
  // computed once at construction, the commanded motor speeds only when the commands change (the
  // rate loop holds them for several physics steps), the wind every step.
  struct StepConstants {
    double thrust_coefficient = 0.0;
    double yaw_torque_coefficient = 0.0;
    double arm_thrust_coefficient = 0.0;  // thrust coefficient times the motor's x and y offsets
    double inverse_mass = 0.0;
    Vector3 inertia = Vector3::Zero();
    Vector3 inverse_inertia = Vector3::Zero();
    Vector3 linear_drag = Vector3::Zero();
    double inverse_motor_time_constant = 0.0;
    Vector4 commanded_motor_speeds = Vector4::Zero();
    Vector3 wind_velocity = Vector3::Zero();
  };

 private:
  void prepare_step(const Vector4& motor_thrust_commands, const Vector3& wind_velocity) noexcept;
  void update_commanded_motor_speeds(const Vector4& motor_thrust_commands) noexcept;

  QuadrotorParameters parameters_;
  QuadrotorState state_;
  StepConstants constants_;
  Vector4 last_motor_thrust_commands_;  // the commands constants_.commanded_motor_speeds were computed for
  bool have_commanded_motor_speeds_ = false;
};

// Steps plant_at(i) with commands_at(i) for i in [begin, end), four or two at a time (step_four,
// step_pair): the same bits as one step() each, in a fraction of the time per plant
// (benchmarks/plant_step_benchmark.cpp).
template <typename PlantAt, typename CommandsAt>
void step_plants(int begin, int end, PlantAt&& plant_at, CommandsAt&& commands_at, const Vector3& wind_velocity,
                 double dt) noexcept {
  int i = begin;
  for (; i + 3 < end; i += 4) {
    QuadrotorPlant* const plants[4] = {&plant_at(i), &plant_at(i + 1), &plant_at(i + 2), &plant_at(i + 3)};
    const Vector4 command_values[4] = {commands_at(i), commands_at(i + 1), commands_at(i + 2), commands_at(i + 3)};
    const Vector4* const commands[4] = {&command_values[0], &command_values[1], &command_values[2], &command_values[3]};
    QuadrotorPlant::step_four(plants, commands, wind_velocity, dt);
  }
  for (; i + 1 < end; i += 2) {
    QuadrotorPlant::step_pair(plant_at(i), commands_at(i), plant_at(i + 1), commands_at(i + 1), wind_velocity, dt);
  }
  if (i < end) plant_at(i).step(commands_at(i), wind_velocity, dt);
}

}  // namespace pigeon
