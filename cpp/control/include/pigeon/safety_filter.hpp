// A control barrier function filter run after whichever controller fills the law's 20 Hz slot:
// the acceleration closest to the controller's U (least squares) that keeps every neighbour and
// every obstacle in range outside a margin, for a double integrator with bounded acceleration.
// docs/safety-filter.md derives the barrier, the margin and the responsibility split.
#pragma once

#include <memory>
#include <string>

#include "pigeon/math_types.hpp"
#include "pigeon/parameter_declaration.hpp"

namespace pigeon {

// The plant follows U with a delay: the time its horizontal acceleration takes to reach 63 % of a
// step in U through the cascade (eq. (11), attitude and rate loops, motors). Measured on the
// paper's vehicle by cpp/sim/tests/test_safety_tracking_lag.cpp, which fails when this is short.
constexpr double kCascadeTrackingLag = 0.13;  // s

// Constraints the filter keeps per step; beyond these the nearest ones are kept.
constexpr int kMaxSafetyNeighbours = 16;
constexpr int kMaxSafetyObstacles = 16;

enum class SafetyFilterKind { None, Barrier };

struct SafetyParameters {
  double separation = 0.8;        // m, centre to centre between two vehicles
  double clearance = 0.4;         // m, vehicle centre to obstacle surface
  double gamma = 4.0;             // 1/s, class-K gain of dh/dt >= -gamma h
  double range = 5.0;             // m, neighbours and obstacle surfaces farther away are ignored
  double max_acceleration = 5.0;  // a_max, m/s^2: the box |u_k| <= a_max the output keeps
  // Share of a_max the barrier counts on for braking, per vehicle; the rest is left for tracking
  // error and for the other constraints that may be active at the same time.
  double braking_share = 0.5;
  double law_period = 0.05;                   // s, the slot the filter runs in
  double tracking_lag = kCascadeTrackingLag;  // s
  // Cost per m/s^2 of violation of the relaxed barrier rows (an exact penalty: no relaxation while
  // the rows can all be met).
  double slack_penalty = 1000.0;
  // The chance, per report, that a neighbour stays silent longer than its margin counts on: the
  // margin covers the silence that the loss measured on its link exceeds only this rarely.
  double silence_risk = 0.05;
  // s of silence past a report's successor being due after which a neighbour is no longer counted
  // on to do its half of the work (it may have failed): it is then avoided whole.
  double silence_timeout = 0.5;
};

// Empty when valid; otherwise "field: value: what was expected".
std::string validate(const SafetyParameters& parameters);

// m/s^2: the deceleration a vehicle counts on braking at, braking_share * a_max: the barrier's a_b
// on its own (an obstacle, a neighbour that does not do its half) and where a failsafe hold holds
// (braking_stop_point).
inline double own_braking_deceleration(const SafetyParameters& parameters) noexcept {
  return parameters.braking_share * parameters.max_acceleration;
}

template <>
struct ParameterDeclaration<SafetyParameters> {
  static constexpr const char* type_name = "SafetyParameters";
  static constexpr const char* description = "The barrier safety filter (docs/safety-filter.md).";
  template <typename Visit>
  static constexpr void fields(Visit&& visit) {
    using P = SafetyParameters;
    visit(field("separation", &P::separation, "m", above(0.0), "kept between two vehicles, centre to centre")
              .in_scenario("separation_m"));
    visit(field("clearance", &P::clearance, "m", above(0.0), "kept from a vehicle's centre to an obstacle's surface")
              .in_scenario("clearance_m"));
    visit(field("gamma", &P::gamma, "1/s", above(0.0), "class-K gain of dh/dt >= -gamma h"));
    visit(field("range", &P::range, "m", above(0.0), "neighbours and obstacle surfaces farther away are ignored")
              .in_scenario("range_m"));
    visit(field("max_acceleration", &P::max_acceleration, "m/s^2", above(0.0),
                "the box |u_k| <= a_max the output keeps (default: the controller's a_max)"));
    visit(field("braking_share", &P::braking_share, "", above_up_to(0.0, 1.0),
                "share of a_max the barrier counts on for braking, per vehicle"));
    visit(field("law_period", &P::law_period, "s", above(0.0), "the slot the filter runs in"));
    visit(field("tracking_lag", &P::tracking_lag, "s", at_least(0.0), "the cascade's lag behind U (63 % of a step)"));
    visit(
        field("slack_penalty", &P::slack_penalty, "", above(0.0), "cost per m/s^2 of violating a relaxed barrier row"));
    visit(field("silence_risk", &P::silence_risk, "", strictly_between(0.0, 1.0),
                "chance per report that a neighbour is silent longer than its margin counts on (at its link's loss)"));
    visit(field("silence_timeout", &P::silence_timeout, "s", above(0.0),
                "silent this long past its next report, a neighbour is no longer counted on: avoided whole")
              .in_scenario("silence_timeout_s"));
  }
};

// A neighbour as last heard: its state when it was sent, how old that is now, what its link has
// been like, and whether it says it runs this filter.
struct SafetyNeighbour {
  Vector3 position = Vector3::Zero();  // m
  Vector3 velocity = Vector3::Zero();  // m/s
  double age = 0.0;                    // s, now - send time
  // s, the age this report had at the first filter step that saw it: the link's delay then.
  double received_age = 0.0;
  // Share of this neighbour's reports that did not reach the vehicle, as it measures them
  // (LinkLossEstimate over the reports' sequence numbers), in [0, 1].
  double link_loss = 0.0;
  // It reports flying with this filter on (not switched off, not in a failsafe): it does its half.
  bool cooperative = true;
};

// An obstacle as plain geometry, computed by the layer that owns the shapes (FCL in the simulator
// and the plant): the surface point nearest to the vehicle and the outward unit normal there.
struct SafetyObstacle {
  Vector3 nearest_point = Vector3::Zero();  // m
  Vector3 normal = Vector3::UnitX();        // unit, from the obstacle toward the vehicle
  Vector3 velocity = Vector3::Zero();       // m/s of the obstacle
};

struct SafetyInputs {
  KinematicState own;                              // the vehicle's estimate of itself
  Vector3 desired_acceleration = Vector3::Zero();  // U from the controller, m/s^2
  const SafetyNeighbour* neighbours = nullptr;
  int neighbour_count = 0;
  const SafetyObstacle* obstacles = nullptr;
  int obstacle_count = 0;
};

struct SafetyOutput {
  Vector3 acceleration = Vector3::Zero();  // u, m/s^2; exactly U when the filter did not act
  bool acted = false;                      // u != U
  bool relaxed = false;                    // the barrier rows could not all be met: slack > 0
  // Not even the obstacle rows could be met inside the box (they are relaxed only then).
  bool obstacle_relaxed = false;
  int constraint_count = 0;     // barrier rows in range this step
  int active_constraints = 0;   // rows (barrier and box) active at the solution
  double correction = 0.0;      // ||u - U||, m/s^2
  double slack = 0.0;           // m/s^2 of the worst relaxed row
  bool input_rejected = false;  // non-finite input: u = U when finite, else zero
};

// Totals since construction or reset(), for telemetry and metrics.
struct SafetyStatistics {
  long long steps = 0;
  long long acted_steps = 0;
  long long relaxed_steps = 0;
  long long relaxed_episodes = 0;  // runs of consecutive relaxed steps
  long long obstacle_relaxed_steps = 0;
  double correction_sum = 0.0;  // sum of ||u - U|| over steps, m/s^2
};

class SafetyFilter {
 public:
  // Validates (throws std::invalid_argument naming the field) and preallocates the solver.
  explicit SafetyFilter(const SafetyParameters& parameters = SafetyParameters());
  ~SafetyFilter();
  SafetyFilter(SafetyFilter&&) noexcept;
  SafetyFilter& operator=(SafetyFilter&&) noexcept;

  // One 20 Hz step. No allocation, no exception, bounded time (a fixed-size active-set QP with
  // an iteration cap).
  SafetyOutput filter(const SafetyInputs& inputs) noexcept;

  void reset() noexcept;
  const SafetyParameters& parameters() const { return parameters_; }
  const SafetyStatistics& statistics() const { return statistics_; }

  // The distances the barrier keeps, separation or clearance plus what the vehicle cannot see at
  // the instant of decision (docs/safety-filter.md, "The margin").
  double look_ahead() const;
  // The age the neighbour's report may reach before the next one arrives, at the loss measured on
  // its link (it is exceeded with the chance silence_risk per report), and never less than its age.
  double margin_age(const SafetyNeighbour& neighbour) const;
  double neighbour_margin(double margin_age) const;
  double obstacle_margin() const;
  // It says it runs this filter and has not been silent past silence_timeout: it takes half of the
  // pair's work. Otherwise the vehicle takes all of it.
  bool shares_the_work(const SafetyNeighbour& neighbour) const;
  // The obstacle's barrier h (m/s) as the next filter() would evaluate it for this state: h >= 0
  // says braking along its normal stops the approach outside the clearance and margin (NaN when
  // the obstacle is invalid or out of range).
  double obstacle_barrier(const KinematicState& own, const SafetyObstacle& obstacle) const noexcept;

 private:
  struct Solver;
  SafetyParameters parameters_;
  std::unique_ptr<Solver> solver_;
  SafetyStatistics statistics_;
  bool was_relaxed_ = false;
  // What the plant produces at the next step, modelled as a first-order lag behind the outputs.
  void follow_with_the_plant(const Vector3& command) noexcept;
  // Where the vehicle will be when this step's command takes effect (docs/safety-filter.md, "The margin").
  void predicted_state(const KinematicState& own, Vector3* position, Vector3* velocity) const noexcept;
  // Toward the right of every neighbour whose row U violates (docs/safety-filter.md, "Crowds").
  Vector3 rotational_bias(const Vector3& desired, int neighbour_count) const noexcept;
  Vector3 plant_acceleration_ = Vector3::Zero();
  // From the parameters: the lag's decay over one period, and its free response over the look-ahead.
  double plant_decay_per_period_ = 0.0;
  double free_response_velocity_gain_ = 0.0;  // s
  double free_response_position_gain_ = 0.0;  // s^2
};

}  // namespace pigeon
