// The vehicle's mode state machine (waiting, formation, failsafe hold and descent, landing, landed),
// apart from the loops and the transport: once per rate-loop tick update() takes the latest sample's
// sequence number and position, the plant's flight state, the latched LAND command and the loop's
// time, and says which mode holds and what the motors must get; law_setpoint() gives the set-point
// the law flies in that mode, with the ground station's silence for the link-loss failsafe. No clock, no allocation, no
// exception after the parameters are set.
#pragma once

#include <cstdint>

#include "pigeon/math_types.hpp"

namespace pigeon {

// The values of controller_telemetry_t.MODE_* (checked where the message is encoded).
enum class VehicleMode : std::int8_t {
  Waiting = 0,          // no flight yet: motors at hover thrust, controllers held in reset
  Formation = 1,        // the law flies the formation
  FailsafeHold = 2,     // sensors (or the station) silent too long: hold where braking stops it
  FailsafeDescend = 3,  // then descend
  Landing = 4,          // COMMAND land: descend where it is
  Landed = 5,           // on the ground after a descent: motors off
};
const char* vehicle_mode_name(VehicleMode mode);
bool is_airborne_mode(VehicleMode mode) noexcept;  // formation, failsafe hold or descent, landing

struct VehicleModeParameters {
  // s of sensor silence before the failsafe, counted in the rate-loop ticks the vehicle ran without
  // a new sample (a machine that stops altogether is no silence of the sensors)
  double sensor_timeout = 0.1;
  double failsafe_hold_time = 2.0;  // s of holding before descending
  // s of fresh samples without a gap that end a hold and resume the formation; once the descent
  // has started the failsafe is latched.
  double failsafe_recovery_time = 0.5;
  double descent_speed = 0.5;  // m/s
  // The land detector, in the spirit of PX4's: a descending vehicle flies closed loop down to the
  // ground and is on it (motors off) once, on fresh samples and for landed_time without a break,
  // it is low (height at most landed_height), does not move vertically (|v_z| at most
  // landed_vertical_speed) and its commanded collective thrust is low (at most
  // landed_thrust_fraction of its weight). In the air a thrust that low accelerates the vehicle
  // down by 1 m/s^2 or more, so it cannot stay still for landed_time: only the ground carries it.
  double landed_height = 0.1;           // m
  double landed_vertical_speed = 0.25;  // m/s, five times the sensors' velocity noise
  double landed_thrust_fraction = 0.9;  // of the weight
  double landed_time = 0.5;             // s
  // m: the descending set-point stops here, pressing the vehicle onto the ground: with the
  // paper's K1 the thrust on the ground is then 75 % of the weight, below landed_thrust_fraction.
  double descent_floor_height = -1.0;
  // Link loss, as PX4's data-link-loss failsafe: once a station command has been heard, a ground
  // station silent for longer than this while in formation makes the vehicle hold, and after
  // station_loss_hold_time land where it is (a station heard again during the hold resumes the
  // formation). 0: off.
  double station_timeout = 5.0;         // s
  double station_loss_hold_time = 3.0;  // s
  // A blind descent (no samples) cannot see the ground: the motors go off this long after it must
  // have reached the ground from the descent's start height at descent_speed, plus the time
  // constant of the equal-thrust descent (mass / vertical drag; the vehicle runtime sets it).
  double blind_descent_time_constant = 0.0;  // s
  double blind_disarm_margin = 2.0;          // s
};

// What the rate loop sends to the motors after this tick's transitions.
enum class VehicleMotorDemand : std::int8_t {
  WaitingHover,  // the cascade held in reset, four equal hover thrusts
  ClosedLoop,    // the cascade's rate loop on the fresh sample
  BlindHover,    // holding without samples: four equal hover thrusts, no torque
  BlindDescent,  // descending without samples: four equal descent thrusts, no torque
  Off,           // landed
};

struct VehicleModeInputs {
  double time = 0.0;                          // s, the loop's clock (CLOCK_MONOTONIC in the runtime)
  std::int64_t sensor_sequence = -1;          // of the latest sample (-1: none ever arrived)
  Vector3 sensor_position = Vector3::Zero();  // m, the latest sample's
  bool plant_flying = false;                  // the latest sample says the plant's flight has started
  bool land_commanded = false;                // a LAND for this vehicle was received (latched)
  double station_silence = -1.0;              // s since the last station command (-1: none heard yet)
  Vector3 sensor_velocity = Vector3::Zero();  // m/s, the latest sample's
  // The cascade's commanded collective thrust over the vehicle's weight (the land detector's "low
  // thrust"); 1: hover.
  double collective_thrust_fraction = 1.0;
};

struct VehicleModeOutput {
  VehicleMode mode = VehicleMode::Waiting;
  bool sensors_fresh = false;
  // Waiting has just become formation: the law and the cascade must start from reset.
  bool entered_formation = false;
  VehicleMotorDemand motors = VehicleMotorDemand::WaitingHover;
  bool input_rejected = false;  // time or position not finite: nothing changed this tick
};

// The law's set-point in the present mode.
struct VehicleModeSetpoint {
  KinematicState reference;                          // c_i: the formation's, the hold or the descent
  Vector3 reference_acceleration = Vector3::Zero();  // m/s^2
  bool follows_formation = true;                     // false while holding or descending: the consensus term is dropped
};

class VehicleModeLogic {
 public:
  // rate_loop_hz: how often update() is called; the sensor timeout becomes a count of its ticks.
  // braking_deceleration (m/s^2, the vehicle's own_braking_deceleration): a hold holds the point
  // where braking at it from the hold's start stops the vehicle (braking_stop_point), not the
  // point where the hold began.
  // Both throw std::invalid_argument on values out of range.
  VehicleModeLogic(const VehicleModeParameters& parameters, double rate_loop_hz, double braking_deceleration);
  void set_parameters(const VehicleModeParameters& parameters, double rate_loop_hz);
  const VehicleModeParameters& parameters() const noexcept { return parameters_; }
  int sensor_silence_ticks() const noexcept { return sensor_silence_ticks_; }  // the timeout, at least 1

  // Once per rate-loop tick.
  VehicleModeOutput update(const VehicleModeInputs& inputs) noexcept;

  // The set-point the law flies at `time` (the clock of update()): the formation's reference as
  // given while waiting, in formation or landed, else the hold position or the descending set-point.
  VehicleModeSetpoint law_setpoint(const KinematicState& formation_reference,
                                   const Vector3& formation_reference_acceleration, double time) const noexcept;

  VehicleMode mode() const noexcept { return mode_; }
  // A sample has arrived, and fewer than sensor_silence_ticks() ticks have run since the last new one.
  bool sensors_fresh() const noexcept;
  // The law and the attitude loop run: airborne, on fresh samples.
  bool flies_closed_loop() const noexcept { return is_airborne_mode(mode_) && sensors_fresh(); }
  std::uint64_t sensor_silence_episodes() const noexcept { return silence_episodes_; }  // while airborne
  std::uint64_t failsafe_recoveries() const noexcept { return failsafe_recoveries_; }   // holds ended by samples
  std::uint64_t station_silence_episodes() const noexcept { return station_silence_episodes_; }  // link-loss holds
  bool blind_disarmed() const noexcept { return blind_disarmed_; }  // landed by the blind descent's time bound
  std::uint64_t rejected_input_count() const noexcept { return rejected_inputs_; }

 private:
  void count_tick(std::int64_t sensor_sequence) noexcept;
  void begin_descent(const Vector3& from, double time, VehicleMode descent_mode) noexcept;
  void begin_hold(const VehicleModeInputs& inputs, bool station_silent) noexcept;
  bool station_silent(const VehicleModeInputs& inputs) const noexcept;
  double blind_disarm_time() const noexcept;
  bool on_the_ground(const VehicleModeInputs& inputs, bool fresh) noexcept;
  VehicleModeOutput output(bool entered_formation, bool input_rejected) const noexcept;

  VehicleModeParameters parameters_;
  int sensor_silence_ticks_ = 1;
  double braking_deceleration_ = 0.0;  // m/s^2
  VehicleMode mode_ = VehicleMode::Waiting;
  std::int64_t last_sample_sequence_ = -1;  // of the sample the last tick saw
  int ticks_without_new_sample_ = 0;
  bool was_fresh_ = false;
  double fresh_since_ = 0.0;  // s, the time of the first fresh tick after a gap
  Vector3 hold_position_ = Vector3::Zero();
  double hold_start_time_ = 0.0;
  Vector3 descent_start_ = Vector3::Zero();
  double descent_start_time_ = 0.0;
  bool hold_for_station_ = false;  // the hold is the link-loss failsafe's (sensors fresh)
  bool blind_disarmed_ = false;
  double ground_contact_since_ = -1.0;  // s, the first tick of the present ground contact (-1: none)
  std::uint64_t station_silence_episodes_ = 0;
  std::uint64_t silence_episodes_ = 0;
  std::uint64_t failsafe_recoveries_ = 0;
  std::uint64_t rejected_inputs_ = 0;
};

}  // namespace pigeon
