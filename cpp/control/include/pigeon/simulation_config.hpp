// What one flight is: vehicles, formation, graph, obstacles, which controller runs in the law's slot,
// and the parameters of every model. Plain data, so it lives in the lowest layer: the lockstep
// simulator flies it and the runtime's processes read it from one config file.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "pigeon/artificial_potential_field.hpp"
#include "pigeon/formation_reference.hpp"
#include "pigeon/law_parameters.hpp"
#include "pigeon/model_predictive_controller.hpp"
#include "pigeon/network_parameters.hpp"
#include "pigeon/obstacle_description.hpp"
#include "pigeon/policy_controller.hpp"
#include "pigeon/quadrotor_parameters.hpp"
#include "pigeon/safety_filter.hpp"
#include "pigeon/sensor_noise_parameters.hpp"
#include "pigeon/shared_library_controller.hpp"
#include "pigeon/vehicle_cascade.hpp"
#include "pigeon/wind_parameters.hpp"

namespace pigeon {

// Which controller runs in each vehicle's 20 Hz slot: the paper's law or one of the baselines.
// All three take the same LawInputs and give a LawOutput, so everything else is the same.
// External: a controller outside the core (a Python class, docs/controllers.md) reads each tick's
// LawInputs from the stack and sets U itself (VehicleStack::set_external_acceleration); the
// filter and the cascade run under it as under the others.
// Policy: a policy saved from the learning environment, evaluated here (policy_controller.hpp).
// SharedLibrary: a controller of your own built against the C ABI of pigeon/controller_plugin.h,
// loaded by path at start-up (shared_library_controller.hpp).
enum class FormationController { PaperLaw, ArtificialPotentialField, ModelPredictive, External, Policy, SharedLibrary };

// What flies: the quadrotor (rigid body, motors, the cascade of (11)), or a point mass whose
// acceleration is the controller's U exactly, held over each law period (no attitude, motor or
// rate-loop lag, no wind) — to tell the law's own behaviour from the cascade's lag.
enum class VehicleModel { Quadrotor, PointMass };

// A vehicle that stops cooperating with the others' safety filters from a time on: its own filter
// switched off (it flies its controller alone), or frozen in a failsafe (it holds where braking
// stops it, as the vehicle's failsafe hold does, and avoids no one). Reported: its neighbour
// messages say so; otherwise they still claim it filters. The lockstep simulator flies it; launch
// refuses it.
enum class VehicleFaultKind { FilterOff, FailsafeHold };
struct VehicleFault {
  int vehicle = 0;
  double start_time = 0.0;  // s
  VehicleFaultKind kind = VehicleFaultKind::FilterOff;
  bool reported = true;
};

// Empty when valid; otherwise "field: value: what was expected".
std::string validate(const VehicleFault& fault);

template <>
struct ParameterDeclaration<VehicleFault> {
  static constexpr const char* type_name = "VehicleFault";
  static constexpr const char* description = "A vehicle that stops cooperating with the others' safety filters.";
  template <typename Visit>
  static constexpr void fields(Visit&& visit) {
    using P = VehicleFault;
    visit(field("vehicle", &P::vehicle, "", at_least(0), "the vehicle's id (at most one fault per vehicle)")
              .with(kRequiredInScenario));
    visit(field("start_time", &P::start_time, "s", at_least(0.0), "the fault begins here").in_scenario("at_s"));
    visit(choice("kind", &P::kind, {"filter_off", "failsafe_hold"},
                 "its filter switched off (its controller alone), or frozen where braking stops it, avoiding no one"));
    visit(field("reported", &P::reported, "", any_number(),
                "its messages say so (false: they still claim it filters, as a silent failure would)"));
  }
};

struct SimulationConfig {
  int vehicle_count = 0;
  std::vector<Vector3> initial_positions;  // m, one per vehicle
  std::vector<double> initial_yaws;        // rad, empty: all zero
  double duration = 60.0;                  // s
  int physics_rate_hz = 1000;              // a multiple of 500
  int record_rate_hz = 50;                 // divides physics_rate_hz
  // MB the stored record may take at most: a run that would store more stores every k-th sample
  // (the smallest k that fits); the metrics still see every sample of every vehicle.
  double record_budget_mb = 64.0;
  // Which vehicles run() records, in increasing order; empty: every vehicle.
  std::vector<int> recorded_vehicles;
  // Threads of the lockstep step (1 to 64; at most one per 8 vehicles is used): the result is the
  // same for any number.
  int threads = 1;
  std::uint64_t seed = 1;
  // A neighbour silent for longer leaves the consensus sum; it is still avoided at its position
  // extrapolated from the last message.
  double neighbour_timeout = 0.5;  // s
  FormationDescription formation;
  std::vector<std::pair<int, int>> edges;  // (j, i): i hears j (w_ij = 1)
  std::vector<ObstacleDescription> obstacles;
  FormationController controller = FormationController::PaperLaw;
  LawParameters law;                                   // PaperLaw
  ArtificialPotentialFieldParameters potential_field;  // ArtificialPotentialField
  ModelPredictiveParameters model_predictive;          // ModelPredictive
  PolicyParameters policy;                             // Policy
  SharedLibraryParameters shared_library;              // SharedLibrary
  // After whichever controller, in the same slot: none (the controller alone) or the barrier filter.
  SafetyFilterKind safety_filter = SafetyFilterKind::None;
  SafetyParameters safety;
  VehicleModel vehicle_model = VehicleModel::Quadrotor;
  std::vector<VehicleFault> vehicle_faults;  // at most one per vehicle; none by default
  QuadrotorParameters vehicle;
  CascadeParameters cascade;
  SensorNoiseParameters sensors;
  WindParameters wind;
  NetworkParameters network;
};

// Empty when valid; otherwise "field: value: what was expected".
std::string validate(const SimulationConfig& config);

// The scenario file's names where they differ (docs/scenarios.md): its vehicles, formation,
// topology, gains, controller and safety sections hold these fields.
template <>
struct ParameterDeclaration<SimulationConfig> {
  static constexpr const char* type_name = "SimulationConfig";
  static constexpr const char* description = "One flight: vehicles, formation, graph, obstacles, every model.";
  template <typename Visit>
  static constexpr void fields(Visit&& visit) {
    using P = SimulationConfig;
    // At most 100 000: the lockstep simulator has flown 10 000 (docs/lockstep-scaling.md); far more
    // would only make the loader build arrays for minutes before anything failed.
    visit(field("vehicle_count", &P::vehicle_count, "", between(1, 100000), "how many vehicles fly")
              .in_scenario("vehicles.count"));
    visit(field("initial_positions", &P::initial_positions, "m", any_number(), "one per vehicle")
              .in_scenario("vehicles.initial_positions"));
    visit(field("initial_yaws", &P::initial_yaws, "rad", any_number(), "one per vehicle, or none: all zero")
              .in_scenario("vehicles.initial_yaws_rad"));
    visit(field("duration", &P::duration, "s", above(0.0), "simulated or flown time").in_scenario("duration_s"));
    visit(field("physics_rate_hz", &P::physics_rate_hz, "Hz", at_least(1),
                "the plant's rate, a multiple of 500 (the 250, 50 and 20 Hz loops divide it)"));
    visit(
        field("record_rate_hz", &P::record_rate_hz, "Hz", at_least(1), "the record's rate, a divisor of the physics'"));
    visit(field("record_budget_mb", &P::record_budget_mb, "MB", above(0.0),
                "the stored record's most memory; beyond it every k-th sample is stored (metrics see all)"));
    visit(field("recorded_vehicles", &P::recorded_vehicles, "", at_least(0),
                "the vehicles recorded, increasing; none: every vehicle")
              .in_scenario("record_vehicles"));
    visit(field("threads", &P::threads, "", between(1, 64), "of the lockstep step; the result is the same for any"));
    visit(field("seed", &P::seed, "", any_number(), "of every random draw (sensors, wind, network)"));
    visit(field("neighbour_timeout", &P::neighbour_timeout, "s", above(0.0),
                "a neighbour silent for longer leaves the consensus sum (still avoided)")
              .in_scenario("network.neighbour_timeout_s"));
    visit(group("formation", &P::formation, "the desired formation c(t)"));
    visit(field("edges", &P::edges, "", any_number(), "(j, i): vehicle i hears vehicle j, w_ij = 1")
              .in_scenario("topology"));
    visit(group("obstacles", &P::obstacles, "the obstacles, static or moving"));
    visit(choice("controller", &P::controller, {"paper", "apf", "mpc", "python", "policy", "shared_library"},
                 "in each vehicle's 20 Hz slot: the paper's law, a baseline, a Python class (lockstep only), a "
                 "saved policy or a controller library of your own")
              .in_scenario("controller.kind"));
    visit(group("law", &P::law, "the paper's law").in_scenario("gains"));
    visit(group("potential_field", &P::potential_field, "the APF baseline")
              .in_scenario("controller")
              .when("controller", "apf"));
    visit(group("model_predictive", &P::model_predictive, "the MPC baseline")
              .in_scenario("controller")
              .when("controller", "mpc"));
    visit(group("policy", &P::policy, "a policy saved from the learning environment")
              .in_scenario("controller")
              .when("controller", "policy"));
    visit(group("shared_library", &P::shared_library, "a controller library of your own (pigeon/controller_plugin.h)")
              .in_scenario("controller")
              .when("controller", "shared_library"));
    visit(choice("safety_filter", &P::safety_filter, {"none", "barrier"}, "after the controller, in the same slot")
              .in_scenario("safety.filter"));
    visit(group("safety", &P::safety, "the barrier filter").when("safety_filter", "barrier"));
    visit(choice("vehicle_model", &P::vehicle_model, {"quadrotor", "point_mass"},
                 "what flies in the lockstep simulator: the quadrotor, or a point mass following U exactly "
                 "(needs the estimator none; launch flies quadrotors)")
              .in_scenario("vehicle.model"));
    visit(group("vehicle_faults", &P::vehicle_faults,
                "vehicles that stop cooperating during the flight (lockstep simulator only)")
              .in_scenario("safety.vehicle_faults"));
    visit(group("vehicle", &P::vehicle, "the quadrotor"));
    visit(group("cascade", &P::cascade, "the onboard cascade below the law"));
    visit(group("sensors", &P::sensors, "the sensors' noise"));
    visit(group("wind", &P::wind, "the wind"));
    visit(group("network", &P::network, "the WLAN of the lockstep simulator"));
  }
};

}  // namespace pigeon
