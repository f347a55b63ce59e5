// RK4 integration of the quadrotor rigid body (paper eq. (1)-(3)) with lagged motors, body-frame
// linear drag on the air-relative velocity, and a ground plane at z = 0. The derivative uses no
// trigonometry: attitude is a quaternion and R is built from it algebraically.
#include "pigeon/quadrotor_plant.hpp"

#include <cmath>
#include <cstring>
#include <stdexcept>

namespace pigeon {
namespace {

// Flat integration state: position 0-2, velocity 3-5, quaternion (w, x, y, z) 6-9,
// body rates 10-12, motor speeds 13-16.
constexpr int kStateSize = 17;

using StepConstants = QuadrotorPlant::StepConstants;

// The integration is written once over a lane type T: double for one plant, or two doubles in one
// SSE register for two plants at once (GCC/Clang vector extension: +, -, * act on each lane, one
// IEEE operation each, exactly as on a double). Every lane computes what a plant alone computes.
typedef double TwoLanes __attribute__((vector_size(16)));
// Four plants in one AVX register, used only where the processor has AVX (and no FMA: without it
// the operations are the same IEEE operations as SSE2's).
typedef double FourLanes __attribute__((vector_size(32)));

template <typename T>
struct LaneInputs {
  T thrust_coefficient, yaw_torque_coefficient, arm_thrust_coefficient, inverse_mass;
  T inertia[3], inverse_inertia[3], linear_drag[3];
  T inverse_motor_time_constant;
  T commanded_motor_speeds[4];
  T wind_velocity[3];
};

template <typename T>
inline __attribute__((always_inline)) void derivative(const T (&x)[kStateSize], const LaneInputs<T>& c,
                                                      T (&dx)[kStateSize]) {
  const T qw = x[6], qx = x[7], qy = x[8], qz = x[9];
  const T p = x[10], q = x[11], r = x[12];
  const T w0 = x[13] * x[13], w1 = x[14] * x[14], w2 = x[15] * x[15], w3 = x[16] * x[16];

  // Motor order and spin: 0 front-right CCW, 1 rear-left CCW, 2 front-left CW, 3 rear-right CW
  // (body x forward, y left, z up; a CCW rotor pushes the body clockwise seen from above).
  const T thrust = c.thrust_coefficient * (w0 + w1 + w2 + w3);
  const T torque_x = c.arm_thrust_coefficient * (-w0 + w1 + w2 - w3);
  const T torque_y = c.arm_thrust_coefficient * (-w0 + w1 - w2 + w3);
  const T torque_z = c.yaw_torque_coefficient * (-w0 - w1 + w2 + w3);

  // R (body to inertial) from the quaternion.
  const T xx = qx * qx, yy = qy * qy, zz = qz * qz;
  const T xy = qx * qy, xz = qx * qz, yz = qy * qz;
  const T wx = qw * qx, wy = qw * qy, wz = qw * qz;
  const T r00 = 1.0 - 2.0 * (yy + zz), r01 = 2.0 * (xy - wz), r02 = 2.0 * (xz + wy);
  const T r10 = 2.0 * (xy + wz), r11 = 1.0 - 2.0 * (xx + zz), r12 = 2.0 * (yz - wx);
  const T r20 = 2.0 * (xz - wy), r21 = 2.0 * (yz + wx), r22 = 1.0 - 2.0 * (xx + yy);

  // Drag on the air-relative velocity in body axes, plus thrust along body z, back to inertial.
  const T air_x = x[3] - c.wind_velocity[0], air_y = x[4] - c.wind_velocity[1], air_z = x[5] - c.wind_velocity[2];
  const T body_force_x = -c.linear_drag[0] * (r00 * air_x + r10 * air_y + r20 * air_z);
  const T body_force_y = -c.linear_drag[1] * (r01 * air_x + r11 * air_y + r21 * air_z);
  const T body_force_z = thrust - c.linear_drag[2] * (r02 * air_x + r12 * air_y + r22 * air_z);

  dx[0] = x[3];
  dx[1] = x[4];
  dx[2] = x[5];
  dx[3] = (r00 * body_force_x + r01 * body_force_y + r02 * body_force_z) * c.inverse_mass;
  dx[4] = (r10 * body_force_x + r11 * body_force_y + r12 * body_force_z) * c.inverse_mass;
  dx[5] = (r20 * body_force_x + r21 * body_force_y + r22 * body_force_z) * c.inverse_mass - kGravity;

  dx[6] = -0.5 * (qx * p + qy * q + qz * r);
  dx[7] = 0.5 * (qw * p + qy * r - qz * q);
  dx[8] = 0.5 * (qw * q + qz * p - qx * r);
  dx[9] = 0.5 * (qw * r + qx * q - qy * p);

  // Euler's equations with the gyroscopic term -Omega x J Omega.
  const T jx = c.inertia[0], jy = c.inertia[1], jz = c.inertia[2];
  dx[10] = (torque_x - (jz - jy) * q * r) * c.inverse_inertia[0];
  dx[11] = (torque_y - (jx - jz) * r * p) * c.inverse_inertia[1];
  dx[12] = (torque_z - (jy - jx) * p * q) * c.inverse_inertia[2];

  for (int motor = 0; motor < 4; ++motor) {
    dx[13 + motor] = (c.commanded_motor_speeds[motor] - x[13 + motor]) * c.inverse_motor_time_constant;
  }
}

// One classical RK4 step of x over dt.
template <typename T>
inline __attribute__((always_inline)) void integrate(T (&x)[kStateSize], const LaneInputs<T>& c, double dt) {
  const double half_dt = 0.5 * dt;
  T k1[kStateSize], k2[kStateSize], k3[kStateSize], k4[kStateSize], stage[kStateSize];
  derivative(x, c, k1);
  for (int i = 0; i < kStateSize; ++i) stage[i] = x[i] + half_dt * k1[i];
  derivative(stage, c, k2);
  for (int i = 0; i < kStateSize; ++i) stage[i] = x[i] + half_dt * k2[i];
  derivative(stage, c, k3);
  for (int i = 0; i < kStateSize; ++i) stage[i] = x[i] + dt * k3[i];
  derivative(stage, c, k4);
  const double sixth_dt = dt / 6.0;
  for (int i = 0; i < kStateSize; ++i) x[i] += sixth_dt * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
}

// Lane `lane` of T: a double is its own only lane.
inline void set_lane(double* value, int, double from) { *value = from; }
inline double get_lane(const double& value, int) { return value; }
inline void set_lane(TwoLanes* value, int lane, double from) { (*value)[lane] = from; }
inline double get_lane(const TwoLanes& value, int lane) { return value[lane]; }
inline __attribute__((always_inline)) void set_lane(FourLanes* value, int lane, double from) { (*value)[lane] = from; }
inline __attribute__((always_inline)) double get_lane(const FourLanes& value, int lane) { return value[lane]; }

template <typename T>
inline __attribute__((always_inline)) void load_lane(const StepConstants& c, const QuadrotorState& state, int lane,
                                                     LaneInputs<T>* in, T (&x)[kStateSize]) {
  set_lane(&in->thrust_coefficient, lane, c.thrust_coefficient);
  set_lane(&in->yaw_torque_coefficient, lane, c.yaw_torque_coefficient);
  set_lane(&in->arm_thrust_coefficient, lane, c.arm_thrust_coefficient);
  set_lane(&in->inverse_mass, lane, c.inverse_mass);
  set_lane(&in->inverse_motor_time_constant, lane, c.inverse_motor_time_constant);
  for (int axis = 0; axis < 3; ++axis) {
    set_lane(&in->inertia[axis], lane, c.inertia[axis]);
    set_lane(&in->inverse_inertia[axis], lane, c.inverse_inertia[axis]);
    set_lane(&in->linear_drag[axis], lane, c.linear_drag[axis]);
    set_lane(&in->wind_velocity[axis], lane, c.wind_velocity[axis]);
    set_lane(&x[axis], lane, state.position[axis]);
    set_lane(&x[3 + axis], lane, state.velocity[axis]);
    set_lane(&x[10 + axis], lane, state.body_rates[axis]);
  }
  set_lane(&x[6], lane, state.attitude.w());
  set_lane(&x[7], lane, state.attitude.x());
  set_lane(&x[8], lane, state.attitude.y());
  set_lane(&x[9], lane, state.attitude.z());
  for (int motor = 0; motor < 4; ++motor) {
    set_lane(&in->commanded_motor_speeds[motor], lane, c.commanded_motor_speeds[motor]);
    set_lane(&x[13 + motor], lane, state.motor_speeds[motor]);
  }
}

template <typename T>
inline __attribute__((always_inline)) void store_lane(const T (&x)[kStateSize], int lane, QuadrotorState* state) {
  for (int axis = 0; axis < 3; ++axis) {
    state->position[axis] = get_lane(x[axis], lane);
    state->velocity[axis] = get_lane(x[3 + axis], lane);
    state->body_rates[axis] = get_lane(x[10 + axis], lane);
  }
  state->attitude =
      Quaternion(get_lane(x[6], lane), get_lane(x[7], lane), get_lane(x[8], lane), get_lane(x[9], lane)).normalized();
  for (int motor = 0; motor < 4; ++motor) state->motor_speeds[motor] = get_lane(x[13 + motor], lane);
  // The ground stops a vehicle that reaches it; friction takes the horizontal speed too.
  if (state->position.z() < 0.0) {
    state->position.z() = 0.0;
    state->velocity.setZero();
  }
}

__attribute__((target("avx"))) void integrate_four(QuadrotorPlant::StepConstants* const constants[4],
                                                   QuadrotorState* const states[4], double dt) noexcept {
  LaneInputs<FourLanes> inputs;
  FourLanes x[kStateSize];
  for (int lane = 0; lane < 4; ++lane) load_lane(*constants[lane], *states[lane], lane, &inputs, x);
  integrate(x, inputs, dt);
  for (int lane = 0; lane < 4; ++lane) store_lane(x, lane, states[lane]);
}

bool processor_has_avx() noexcept {
  static const bool has_avx = __builtin_cpu_supports("avx");
  return has_avx;
}

}  // namespace

Vector3 euler_angles_from_quaternion(const Quaternion& attitude) noexcept {
  const double w = attitude.w(), x = attitude.x(), y = attitude.y(), z = attitude.z();
  const double roll = std::atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
  const double sine_pitch = 2.0 * (w * y - z * x);
  const double pitch = std::asin(sine_pitch > 1.0 ? 1.0 : (sine_pitch < -1.0 ? -1.0 : sine_pitch));
  const double yaw = std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
  return Vector3(roll, pitch, yaw);
}

Quaternion quaternion_from_euler_angles(const Vector3& roll_pitch_yaw) noexcept {
  const double half_roll = 0.5 * roll_pitch_yaw.x();
  const double half_pitch = 0.5 * roll_pitch_yaw.y();
  const double half_yaw = 0.5 * roll_pitch_yaw.z();
  const double cr = std::cos(half_roll), sr = std::sin(half_roll);
  const double cp = std::cos(half_pitch), sp = std::sin(half_pitch);
  const double cy = std::cos(half_yaw), sy = std::sin(half_yaw);
  // q = q_z(yaw) * q_y(pitch) * q_x(roll), i.e. R = Rz Ry Rx as in eq. (2).
  return Quaternion(cy * cp * cr + sy * sp * sr, cy * cp * sr - sy * sp * cr, cy * sp * cr + sy * cp * sr,
                    sy * cp * cr - cy * sp * sr);
}

QuadrotorPlant::QuadrotorPlant(const QuadrotorParameters& parameters) : parameters_(parameters) {
  const std::string problem = validate(parameters);
  if (!problem.empty()) throw std::invalid_argument(problem);
  const QuadrotorParameters& p = parameters_;
  constants_.thrust_coefficient = p.thrust_coefficient;
  constants_.yaw_torque_coefficient = p.drag_torque_coefficient;
  // arm length / sqrt(2): the motor's x and y offsets in the X configuration
  constants_.arm_thrust_coefficient = p.thrust_coefficient * (p.arm_length() * std::sqrt(0.5));
  constants_.inverse_mass = 1.0 / p.mass;
  constants_.inertia = p.inertia;
  constants_.inverse_inertia = p.inertia.cwiseInverse();
  constants_.linear_drag = p.linear_drag;
  constants_.inverse_motor_time_constant = 1.0 / p.motor_time_constant;
  reset_to_hover(Vector3::Zero());
}

double QuadrotorPlant::hover_motor_speed() const {
  return std::sqrt(parameters_.mass * kGravity / (4.0 * parameters_.thrust_coefficient));
}

void QuadrotorPlant::reset_to_hover(const Vector3& position, double yaw) {
  state_ = QuadrotorState();
  state_.position = position;
  state_.attitude = quaternion_from_euler_angles(Vector3(0.0, 0.0, yaw));
  state_.motor_speeds = Vector4::Constant(hover_motor_speed());
}

// The same bits of command give the same speeds: compared bit for bit (so -0 and NaN are too).
void QuadrotorPlant::update_commanded_motor_speeds(const Vector4& motor_thrust_commands) noexcept {
  if (have_commanded_motor_speeds_ &&
      std::memcmp(motor_thrust_commands.data(), last_motor_thrust_commands_.data(), sizeof(double) * 4) == 0) {
    return;
  }
  const QuadrotorParameters& p = parameters_;
  for (int motor = 0; motor < 4; ++motor) {
    const double speed = std::sqrt(motor_thrust_commands[motor] / p.thrust_coefficient);
    // Written so that a NaN or negative command falls to the minimum speed.
    constants_.commanded_motor_speeds[motor] =
        speed > p.max_motor_speed ? p.max_motor_speed : (speed >= p.min_motor_speed ? speed : p.min_motor_speed);
  }
  last_motor_thrust_commands_ = motor_thrust_commands;
  have_commanded_motor_speeds_ = true;
}

void QuadrotorPlant::prepare_step(const Vector4& motor_thrust_commands, const Vector3& wind_velocity) noexcept {
  update_commanded_motor_speeds(motor_thrust_commands);
  constants_.wind_velocity = wind_velocity.allFinite() ? wind_velocity : Vector3::Zero();
}

void QuadrotorPlant::step(const Vector4& motor_thrust_commands, const Vector3& wind_velocity, double dt) noexcept {
  if (!(dt > 0.0) || !std::isfinite(dt)) return;
  prepare_step(motor_thrust_commands, wind_velocity);
  LaneInputs<double> inputs;
  double x[kStateSize];
  load_lane(constants_, state_, 0, &inputs, x);
  integrate(x, inputs, dt);
  store_lane(x, 0, &state_);
}

void QuadrotorPlant::step_pair(QuadrotorPlant& first, const Vector4& first_commands, QuadrotorPlant& second,
                               const Vector4& second_commands, const Vector3& wind_velocity, double dt) noexcept {
  if (!(dt > 0.0) || !std::isfinite(dt)) return;
  first.prepare_step(first_commands, wind_velocity);
  second.prepare_step(second_commands, wind_velocity);
  LaneInputs<TwoLanes> inputs;
  TwoLanes x[kStateSize];
  load_lane(first.constants_, first.state_, 0, &inputs, x);
  load_lane(second.constants_, second.state_, 1, &inputs, x);
  integrate(x, inputs, dt);
  store_lane(x, 0, &first.state_);
  store_lane(x, 1, &second.state_);
}

void QuadrotorPlant::step_four(QuadrotorPlant* const plants[4], const Vector4* const commands[4],
                               const Vector3& wind_velocity, double dt) noexcept {
  if (!(dt > 0.0) || !std::isfinite(dt)) return;
  if (!processor_has_avx()) {
    step_pair(*plants[0], *commands[0], *plants[1], *commands[1], wind_velocity, dt);
    step_pair(*plants[2], *commands[2], *plants[3], *commands[3], wind_velocity, dt);
    return;
  }
  StepConstants* constants[4];
  QuadrotorState* states[4];
  for (int lane = 0; lane < 4; ++lane) {
    plants[lane]->prepare_step(*commands[lane], wind_velocity);
    constants[lane] = &plants[lane]->constants_;
    states[lane] = &plants[lane]->state_;
  }
  integrate_four(constants, states, dt);
}

}  // namespace pigeon
