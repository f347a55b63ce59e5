// The barrier filter: one row per neighbour and obstacle in range, six box rows, one slack, solved
// by eiquadprog's fixed-size Goldfarb-Idnani solver (no allocation, iteration cap). The rows and the
// margin are derived in docs/safety-filter.md.
#include "pigeon/safety_filter.hpp"

#include <eiquadprog/eiquadprog-rt.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "pigeon/parameter_checks.hpp"
#include "pigeon/parameter_validation.hpp"

namespace pigeon {
namespace {

constexpr int kVariables = 4;  // u (3) and one slack shared by the barrier rows
constexpr int kBarrierRows = kMaxSafetyNeighbours + kMaxSafetyObstacles;
constexpr int kBoxRows = 6;
constexpr int kRows = kBarrierRows + kBoxRows + 1;
constexpr int kSlackRow = kRows - 1;
constexpr int kMaxIterations = 4 * kRows;  // far above what 4 variables need; bounds the time
constexpr double kRelaxedSlack = 1e-7;     // m/s^2
// A neighbour's extrapolation stops here (as the law's); the margin does too.
constexpr double kMaxNeighbourAge = 1.0;  // s
// A link that loses more than this is counted as losing this much (the silence stays finite; the
// extrapolation's cap bounds it anyway).
constexpr double kMostLossCounted = 0.95;
// When even the obstacle rows cannot be met, how much cheaper a neighbour row is to relax.
constexpr double kEmergencyNeighbourWeight = 100.0;

using QuadraticProgram = eiquadprog::solvers::RtEiquadprog<kVariables, 0, kRows>;

// One barrier row n.u + s >= bound, and the distance past the margin it was built from (rows
// beyond a category's capacity replace the farthest one kept).
struct BarrierRow {
  Vector3 normal = Vector3::Zero();
  double bound = 0.0;
  double distance = 0.0;
  double weight = 1.0;  // of the shared slack: how much of the violation this row takes
};

// Rows of one category (neighbours or obstacles), at most `capacity`, nearest kept.
class NearestRows {
 public:
  NearestRows(BarrierRow* rows, int capacity) : rows_(rows), capacity_(capacity) {}
  void add(const BarrierRow& row) {
    if (count_ < capacity_) {
      rows_[count_++] = row;
      return;
    }
    int farthest = 0;
    for (int k = 1; k < count_; ++k) {
      if (rows_[k].distance > rows_[farthest].distance) farthest = k;
    }
    if (row.distance < rows_[farthest].distance) rows_[farthest] = row;
  }
  int count() const { return count_; }

 private:
  BarrierRow* rows_;
  int capacity_;
  int count_ = 0;
};

// The braking-distance barrier h = s(d) + d', s(d) = sqrt(2 a_b d), and the bound on the normal
// component of the relative acceleration that dh/dt >= -gamma h asks for (d'' >= n.(u - u_other) on
// a convex distance, so the curvature term is dropped on the safe side). Below d0, where the root
// reaches the speed braking takes off in one law period, s continues along its tangent (slope 1/T):
// at the margin the row asks for a stop within a period instead of an unbounded acceleration, and
// inside it (where sensor noise or a disturbance puts a vehicle) h < 0 asks for a way back out.
struct Barrier {
  double h = 0.0;      // m/s
  double bound = 0.0;  // m/s^2
};

Barrier braking_barrier(double distance, double rate, double braking, double gamma, double period) {
  const double held_root = braking * period;
  const double tangent_from = 0.5 * braking * period * period;
  const bool on_the_root = distance >= tangent_from;
  const double s = on_the_root ? std::sqrt(2.0 * braking * distance) : held_root + (distance - tangent_from) / period;
  const double slope = on_the_root ? braking / s : 1.0 / period;
  Barrier barrier;
  barrier.h = s + rate;
  barrier.bound = -gamma * barrier.h - slope * rate;
  return barrier;
}

double barrier_bound(double distance, double rate, double braking, double gamma, double period) {
  return braking_barrier(distance, rate, braking, gamma, period).bound;
}

// Obstacles do not brake: the whole bound is the vehicle's. False when the obstacle is invalid or
// out of range.
bool obstacle_row(const SafetyParameters& p, double look_ahead, double margin, const KinematicState& own,
                  const Vector3& own_position, const Vector3& own_velocity, const SafetyObstacle& obstacle,
                  BarrierRow* row, double* h) {
  if (!obstacle.nearest_point.allFinite() || !obstacle.normal.allFinite() || !obstacle.velocity.allFinite()) {
    return false;
  }
  const double normal_length = obstacle.normal.norm();
  if (normal_length < 1e-9) return false;
  row->normal = obstacle.normal / normal_length;
  if (row->normal.dot(own.position - obstacle.nearest_point) > p.range) return false;
  const Vector3 predicted_nearest = obstacle.nearest_point + obstacle.velocity * look_ahead;
  row->distance = row->normal.dot(own_position - predicted_nearest) - p.clearance - margin;
  const double rate = row->normal.dot(own_velocity - obstacle.velocity);
  const Barrier barrier = braking_barrier(row->distance, rate, own_braking_deceleration(p), p.gamma, p.law_period);
  row->bound = barrier.bound;
  if (h != nullptr) *h = barrier.h;
  return true;
}

// The braking a pair is credited with along its normal. Braking along their own velocities (the
// one manoeuvre that serves every row of a crowd at once) at a_b each, from the larger speed V,
// the pair's closing speed c falls at a_b c / V, not at the 2 a_b of braking along the normal: at
// a shallow angle (c much less than V, neighbours drifting together, a ring contracting) braking
// along the normal would need a sideways push that a neighbour on the other side forbids. The pair
// is credited a share of that, and never less than a floor (as c goes to 0 so does the stopping
// distance, and the floor keeps the row smooth there).
constexpr double kStopTogetherCredit = 0.8;
constexpr double kLeastPairBrakingShare = 0.2;

double pair_braking_along_normal(double rate, double own_speed, const Vector3& other_velocity, double pair_braking) {
  const double larger_speed = std::max(own_speed, other_velocity.head<2>().norm());
  if (rate >= 0.0 || larger_speed < 1e-6) return pair_braking;
  const double stop_together = kStopTogetherCredit * 0.5 * pair_braking * (-rate) / larger_speed;
  return std::clamp(stop_together, kLeastPairBrakingShare * pair_braking, pair_braking);
}

// The horizontal acceleration that stops the vehicle within a law period, at most a_max.
Vector2 braking_to_a_stop(const Vector3& velocity, double max_acceleration, double period) {
  const Vector2 horizontal = velocity.head<2>();
  const double speed = horizontal.norm();
  if (speed < 1e-9) return Vector2::Zero();
  return -horizontal / speed * std::min(max_acceleration, speed / period);
}

// How much a vehicle veers to the right of a neighbour whose row U violates, per m/s^2 of the
// violation, when U points straight at it (the share falls with the square of the cosine between
// them): every vehicle veers the same way, so a crowd turns about itself like a roundabout.
constexpr double kRotationalBias = 2.0;

// A blocked vehicle's U points within this angle of straight into the row's face.
constexpr double kBlockedWithin = 20.0 * 3.14159265358979323846 / 180.0;  // rad

bool points_straight_into(const Vector3& desired, const Vector3& normal) {
  const Vector2 horizontal = desired.head<2>();
  const Vector2 face = normal.head<2>();
  const double lengths = horizontal.norm() * face.norm();
  return lengths > 1e-9 && -horizontal.dot(face) >= std::cos(kBlockedWithin) * lengths;
}

Vector3 turned_to_the_right(const Vector3& desired) {
  const double c = std::cos(kBlockedWithin), s = std::sin(kBlockedWithin);
  return Vector3(c * desired.x() + s * desired.y(), -s * desired.x() + c * desired.y(), desired.z());
}

}  // namespace

struct SafetyFilter::Solver {
  QuadraticProgram program;
  RtMatrixX<kVariables, kVariables>::d hessian;
  RtVectorX<kVariables>::d gradient;
  RtMatrixX<0, kVariables>::d equality_matrix;
  RtVectorX<0>::d equality_vector;
  RtMatrixX<kRows, kVariables>::d rows;
  RtVectorX<kRows>::d offsets;
  RtVectorX<kVariables>::d solution;
  BarrierRow barrier[kBarrierRows];
};

std::string validate(const SafetyParameters& parameters) { return declared_problem(parameters); }

SafetyFilter::SafetyFilter(const SafetyParameters& parameters) : parameters_(parameters) {
  const std::string problem = validate(parameters);
  if (!problem.empty()) throw std::invalid_argument(problem);
  solver_ = std::make_unique<Solver>();
  solver_->program.setMaxIter(kMaxIterations);
  const double lag = parameters.tracking_lag;
  const double look = look_ahead();
  plant_decay_per_period_ = lag > 0.0 ? std::exp(-parameters.law_period / lag) : 0.0;
  free_response_velocity_gain_ = lag * (1.0 - (lag > 0.0 ? std::exp(-look / lag) : 0.0));
  free_response_position_gain_ = lag * (look - free_response_velocity_gain_);
}

SafetyFilter::~SafetyFilter() = default;
SafetyFilter::SafetyFilter(SafetyFilter&&) noexcept = default;
SafetyFilter& SafetyFilter::operator=(SafetyFilter&&) noexcept = default;

void SafetyFilter::reset() noexcept {
  statistics_ = SafetyStatistics();
  was_relaxed_ = false;
  plant_acceleration_ = Vector3::Zero();
}

void SafetyFilter::follow_with_the_plant(const Vector3& command) noexcept {
  plant_acceleration_ = command + (plant_acceleration_ - command) * plant_decay_per_period_;
}

double SafetyFilter::look_ahead() const { return parameters_.law_period + parameters_.tracking_lag; }

double SafetyFilter::margin_age(const SafetyNeighbour& neighbour) const {
  // Each report is lost with the measured chance q, independently: n reports in a row with q^n, so
  // the silence after the last one received exceeds n periods with the chance silence_risk when
  // n = ln(silence_risk) / ln(q).
  const double loss = std::clamp(neighbour.link_loss, 0.0, kMostLossCounted);
  const double silence = loss > 0.0
                             ? std::min(parameters_.law_period * std::log(parameters_.silence_risk) / std::log(loss),
                                        parameters_.silence_timeout)
                             : 0.0;
  return std::clamp(std::max(neighbour.age, neighbour.received_age + silence), 0.0, kMaxNeighbourAge);
}

bool SafetyFilter::shares_the_work(const SafetyNeighbour& neighbour) const {
  return neighbour.cooperative && neighbour.age - neighbour.received_age <= parameters_.silence_timeout;
}

double SafetyFilter::neighbour_margin(double margin_age) const {
  const double own = look_ahead();
  const double other = own + std::clamp(margin_age, 0.0, kMaxNeighbourAge);
  return 0.5 * parameters_.max_acceleration * (own * own + other * other);
}

double SafetyFilter::obstacle_margin() const {
  const double own = look_ahead();
  return 0.5 * parameters_.max_acceleration * own * own;
}

Vector3 SafetyFilter::rotational_bias(const Vector3& desired, int neighbour_count) const noexcept {
  Vector3 bias = Vector3::Zero();
  const double speed_asked = desired.head<2>().norm();
  if (speed_asked < 1e-9) return bias;
  for (int k = 0; k < neighbour_count; ++k) {
    const BarrierRow& row = solver_->barrier[k];
    const double violation = row.bound - row.normal.dot(desired);
    const double into = -row.normal.head<2>().dot(desired.head<2>()) / speed_asked;
    if (violation <= 0.0 || into <= 0.0) continue;
    bias += kRotationalBias * violation * into * into * Vector3(-row.normal.y(), row.normal.x(), 0.0);
  }
  return bias;
}

void SafetyFilter::predicted_state(const KinematicState& own, Vector3* position, Vector3* velocity) const noexcept {
  // The plant is still producing the acceleration of the commands before this one (a first-order
  // lag of tracking_lag behind them); its free response over the look-ahead moves the vehicle on.
  *position = own.position + own.velocity * look_ahead() + free_response_position_gain_ * plant_acceleration_;
  *velocity = own.velocity + free_response_velocity_gain_ * plant_acceleration_;
}

double SafetyFilter::obstacle_barrier(const KinematicState& own, const SafetyObstacle& obstacle) const noexcept {
  Vector3 position, velocity;
  predicted_state(own, &position, &velocity);
  BarrierRow row;
  double h = std::numeric_limits<double>::quiet_NaN();
  obstacle_row(parameters_, look_ahead(), obstacle_margin(), own, position, velocity, obstacle, &row, &h);
  return h;
}

SafetyOutput SafetyFilter::filter(const SafetyInputs& inputs) noexcept {
  SafetyOutput output;
  const Vector3& desired = inputs.desired_acceleration;
  ++statistics_.steps;
  if (!desired.allFinite() || !is_finite(inputs.own) || inputs.neighbour_count < 0 || inputs.obstacle_count < 0 ||
      (inputs.neighbour_count > 0 && inputs.neighbours == nullptr) ||
      (inputs.obstacle_count > 0 && inputs.obstacles == nullptr)) {
    output.input_rejected = true;
    output.acceleration = desired.allFinite() ? desired : Vector3::Zero();
    follow_with_the_plant(output.acceleration);
    return output;
  }
  output.acceleration = desired;

  const SafetyParameters& p = parameters_;
  const double look = look_ahead();
  Vector3 own_position, own_velocity;
  predicted_state(inputs.own, &own_position, &own_velocity);
  Solver& solver = *solver_;

  // Pairs: each vehicle takes half of the relative bound, the braking of both counted, unless the
  // neighbour does not filter (or no longer says so): then the whole bound, on its own braking.
  NearestRows neighbour_rows(solver.barrier, kMaxSafetyNeighbours);
  const double own_braking = own_braking_deceleration(p);
  const double own_speed = own_velocity.head<2>().norm();
  const double freshest_margin = neighbour_margin(0.0);
  for (int k = 0; k < inputs.neighbour_count; ++k) {
    const SafetyNeighbour& neighbour = inputs.neighbours[k];
    if (!neighbour.position.allFinite() || !neighbour.velocity.allFinite() || !std::isfinite(neighbour.age) ||
        !std::isfinite(neighbour.received_age) || !std::isfinite(neighbour.link_loss)) {
      continue;
    }
    const double age = std::clamp(neighbour.age, 0.0, kMaxNeighbourAge);
    const Vector3 now_position = neighbour.position + neighbour.velocity * age;
    if ((inputs.own.position - now_position).norm() > p.range) continue;
    // Horizontal: the formation flies at one altitude, and the horizontal distance is never more
    // than the distance, so keeping it keeps the separation without ever pushing a vehicle up or
    // down (in a crowd, vertical escapes drove vehicles into the ground).
    Vector3 offset = own_position - (now_position + neighbour.velocity * look);
    offset.z() = 0.0;
    const double distance = offset.norm();
    BarrierRow row;
    row.normal = distance > 1e-9 ? Vector3(offset / distance) : Vector3::UnitX();
    const double margin = neighbour_margin(margin_age(neighbour));
    row.distance = distance - p.separation - margin;
    // Least certain first: a row takes a share of the violation in proportion to its margin.
    row.weight = margin / freshest_margin;
    const double rate = row.normal.dot(own_velocity - neighbour.velocity);
    if (shares_the_work(neighbour)) {
      const double braking = pair_braking_along_normal(rate, own_speed, neighbour.velocity, 2.0 * own_braking);
      row.bound = 0.5 * barrier_bound(row.distance, rate, braking, p.gamma, p.law_period);
    } else {
      row.bound = barrier_bound(row.distance, rate, own_braking, p.gamma, p.law_period);
    }
    neighbour_rows.add(row);
  }
  NearestRows obstacle_rows(solver.barrier + kMaxSafetyNeighbours, kMaxSafetyObstacles);
  for (int k = 0; k < inputs.obstacle_count; ++k) {
    BarrierRow row;
    if (obstacle_row(p, look, obstacle_margin(), inputs.own, own_position, own_velocity, inputs.obstacles[k], &row,
                     nullptr)) {
      obstacle_rows.add(row);
    }
  }

  const int neighbour_count = neighbour_rows.count();
  const int obstacle_count = obstacle_rows.count();
  output.constraint_count = neighbour_count + obstacle_count;
  bool desired_is_safe = true;
  auto row_is_used = [&](int k) {
    return k < kMaxSafetyNeighbours ? k < neighbour_count : k - kMaxSafetyNeighbours < obstacle_count;
  };
  bool desired_is_blocked = false;
  for (int k = 0; k < kBarrierRows; ++k) {
    if (!row_is_used(k) || solver.barrier[k].normal.dot(desired) >= solver.barrier[k].bound) continue;
    desired_is_safe = false;
    if (points_straight_into(desired, solver.barrier[k].normal)) desired_is_blocked = true;
  }
  if (desired_is_safe) {
    was_relaxed_ = false;
    follow_with_the_plant(desired);
    return output;
  }

  // Neighbour rows n.u + w s - bound >= 0 (the slack shared, each row relaxed in proportion to its
  // weight); obstacle rows n.u - bound >= 0, hard; unused rows 0 >= -1.
  solver.rows.setZero();
  solver.offsets.setConstant(1.0);
  for (int k = 0; k < kBarrierRows; ++k) {
    if (!row_is_used(k)) continue;
    solver.rows.row(k) << solver.barrier[k].normal.transpose(),
        k < kMaxSafetyNeighbours ? solver.barrier[k].weight : 0.0;
    solver.offsets(k) = -solver.barrier[k].bound;
  }
  // The box |u.e| <= a_max in a frame turned with U's heading, so turning the scene about the
  // vertical turns the solution with it.
  Vector2 heading = desired.head<2>();
  if (heading.norm() < 1e-9) heading = inputs.own.velocity.head<2>();
  heading = heading.norm() < 1e-9 ? Vector2(1.0, 0.0) : Vector2(heading.normalized());
  const Vector3 axes[3] = {Vector3(heading.x(), heading.y(), 0.0), Vector3(-heading.y(), heading.x(), 0.0),
                           Vector3::UnitZ()};
  for (int axis = 0; axis < 3; ++axis) {
    solver.rows.row(kBarrierRows + 2 * axis) << axes[axis].transpose(), 0.0;
    solver.rows.row(kBarrierRows + 2 * axis + 1) << -axes[axis].transpose(), 0.0;
    solver.offsets(kBarrierRows + 2 * axis) = p.max_acceleration;
    solver.offsets(kBarrierRows + 2 * axis + 1) = p.max_acceleration;
  }
  solver.rows.row(kSlackRow) << 0.0, 0.0, 0.0, 1.0;
  solver.offsets(kSlackRow) = 0.0;

  // eiquadprog minimises x'Hx + 2 g'x: |u - U|^2 + s^2 + penalty s.
  solver.hessian.setIdentity();
  // Straight into a face, the closest safe acceleration has no sideways part and the vehicle would
  // wait there for ever (a deadlock of barrier filters): it is steered as if U were turned a little
  // to the right, the same rule for every vehicle, so two blocked head-on pass each other.
  Vector3 target = desired_is_blocked ? turned_to_the_right(desired) : desired;
  target += rotational_bias(desired, neighbour_count);
  auto solve = [&](const Vector3& aim) {
    solver.gradient << -aim, 0.5 * p.slack_penalty;
    return solver.program.solve_quadprog(solver.hessian, solver.gradient, solver.equality_matrix,
                                         solver.equality_vector, solver.rows, solver.offsets, solver.solution);
  };
  auto status = solve(target);
  // eiquadprog's real-time solver reports an infeasible problem as UNBOUNDED (its identity Hessian
  // makes an unbounded one impossible here); either name is taken as infeasible.
  if (status == eiquadprog::solvers::RT_EIQUADPROG_INFEASIBLE ||
      status == eiquadprog::solvers::RT_EIQUADPROG_UNBOUNDED) {
    // The obstacle rows cannot all be met inside the box: the vehicle is already inside a margin
    // farther than braking recovers from (docs/safety-filter.md, "Priorities"). Only then do they
    // take the slack too, with the neighbour rows so much cheaper to relax that the solution violates
    // the obstacle rows as little as the box allows.
    output.obstacle_relaxed = true;
    for (int k = 0; k < kBarrierRows; ++k) {
      if (!row_is_used(k)) continue;
      solver.rows(k, 3) = k < kMaxSafetyNeighbours ? kEmergencyNeighbourWeight * solver.barrier[k].weight : 1.0;
    }
    status = solve(target);
  }
  if (status == eiquadprog::solvers::RT_EIQUADPROG_OPTIMAL && solver.solution(3) > kRelaxedSlack) {
    // The rows cannot all be met: among the accelerations that violate them least, the one that
    // brakes hardest, not the one closest to U (which in a crowd steered vehicles into the rows the
    // shared slack had relaxed).
    const Vector2 braking = braking_to_a_stop(inputs.own.velocity, p.max_acceleration, p.law_period);
    status = solve(Vector3(braking.x(), braking.y(), desired.z()));
  }
  Vector3 filtered = solver.solution.head<3>();
  double slack = solver.solution(3);
  if (status != eiquadprog::solvers::RT_EIQUADPROG_OPTIMAL || !solver.solution.allFinite()) {
    // Not expected (the slack makes every problem feasible); brake as hard as the box allows.
    const Vector3& velocity = inputs.own.velocity;
    filtered = velocity.norm() > 1e-9 ? Vector3(-velocity.normalized() * p.max_acceleration) : Vector3::Zero();
    slack = std::numeric_limits<double>::infinity();
  } else {
    const auto& active = solver.program.getActiveSet();
    for (int k = 0; k < solver.program.getActiveSetSize(); ++k) {
      if (active(k) != kSlackRow) ++output.active_constraints;
    }
  }
  output.acceleration = filtered;
  output.slack = std::fmax(0.0, slack);
  output.relaxed = output.slack > kRelaxedSlack;
  output.correction = (filtered - desired).norm();
  output.acted = true;
  ++statistics_.acted_steps;
  statistics_.correction_sum += output.correction;
  if (output.relaxed) {
    ++statistics_.relaxed_steps;
    if (!was_relaxed_) ++statistics_.relaxed_episodes;
  }
  if (output.obstacle_relaxed) ++statistics_.obstacle_relaxed_steps;
  was_relaxed_ = output.relaxed;
  follow_with_the_plant(filtered);
  return output;
}

}  // namespace pigeon
