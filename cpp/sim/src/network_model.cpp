// The in-memory WLAN of the lockstep simulator: per-link range check, Gilbert-Elliott and i.i.d.
// loss, jittered delay, and per-receiver delivery queues in preallocated storage.
#include "pigeon/network_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pigeon {
namespace {

// Streams of the counter-based generator, one per kind of draw.
constexpr std::uint64_t kBurstTransitionStream = 1;
constexpr std::uint64_t kLossStream = 2;
constexpr std::uint64_t kDelayStream = 3;

// splitmix64's finaliser: a bijective mix with good avalanche.
std::uint64_t mix(std::uint64_t value) noexcept {
  value ^= value >> 30;
  value *= 0xbf58476d1ce4e5b9ULL;
  value ^= value >> 27;
  value *= 0x94d049bb133111ebULL;
  value ^= value >> 31;
  return value;
}

std::uint64_t random_bits(std::uint64_t seed_key, std::uint64_t stream, std::uint64_t item,
                          std::uint64_t draw_index) noexcept {
  std::uint64_t value = mix(seed_key + stream * 0x9e3779b97f4a7c15ULL);
  value = mix(value ^ (item + 0x632be59bd9b4e019ULL));
  return mix(value ^ (draw_index + 0x85157af5ULL));
}

// In [0, 1).
double unit_interval(std::uint64_t bits) noexcept { return static_cast<double>(bits >> 11) * 0x1.0p-53; }

// Acklam's rational approximation of the inverse normal CDF (relative error below 1.2e-9): one
// uniform per draw, with a logarithm only in the tails, several times cheaper than Box-Muller.
double standard_normal(std::uint64_t bits) noexcept {
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,  -2.759285104469687e+02,
                                 1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                                 6.680131188771972e+01, -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                                 -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                                 3.754408661907416e+00};
  constexpr double tail = 0.02425;
  const double p = (static_cast<double>(bits >> 11) + 0.5) * 0x1.0p-53;  // in (0, 1)
  if (p < tail || p > 1.0 - tail) {
    const double q = std::sqrt(-2.0 * std::log(p < tail ? p : 1.0 - p));
    const double x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
                     ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
    return p < tail ? x : -x;
  }
  const double q = p - 0.5;
  const double r = q * q;
  return (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
         (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
}

// RangeIndex wants a positive finite range; with an infinite one (or an invalid one, which the
// constructor rejects next) it is never queried.
double indexed_range(const NetworkParameters& parameters) noexcept {
  return parameters.range > 0.0 && std::isfinite(parameters.range) ? parameters.range : 1.0;
}

constexpr std::size_t kInitialSendersPerReceiver = 64;

bool earlier(double time_a, std::uint32_t order_a, double time_b, std::uint32_t order_b) noexcept {
  if (time_a != time_b) return time_a < time_b;
  return static_cast<std::int32_t>(order_a - order_b) < 0;
}

}  // namespace

int in_flight_bound(const NetworkParameters& parameters, double broadcast_rate_hz) noexcept {
  constexpr int kDefaultBound = 8, kLargestBound = 65535;
  const double longest_delay = parameters.latency + 4.0 * parameters.jitter;
  if (!(longest_delay > 0.0) || !(broadcast_rate_hz > 0.0)) return kDefaultBound;
  const double needed = std::ceil(longest_delay * broadcast_rate_hz) + 2.0;
  if (!(needed < kLargestBound)) return kLargestBound;
  return std::max(kDefaultBound, static_cast<int>(needed));
}

NetworkModel::NetworkModel(const NetworkParameters& parameters, int vehicle_count, std::uint64_t seed,
                           int max_in_flight_per_link)
    : parameters_(parameters),
      vehicle_count_(vehicle_count),
      seed_key_(mix(seed)),
      max_in_flight_per_link_(max_in_flight_per_link),
      largest_queue_capacity_(0),
      range_index_(std::max(1, vehicle_count), indexed_range(parameters)) {
  const std::string problem = validate(parameters);
  if (!problem.empty()) throw std::invalid_argument(problem);
  if (vehicle_count < 1) {
    throw std::invalid_argument("vehicle_count: " + std::to_string(vehicle_count) + ": expected at least 1");
  }
  if (max_in_flight_per_link < 1 || max_in_flight_per_link > 65535) {
    throw std::invalid_argument("max_in_flight_per_link: " + std::to_string(max_in_flight_per_link) +
                                ": expected an integer in [1, 65535]");
  }
  const auto vehicles = static_cast<std::size_t>(vehicle_count);
  largest_queue_capacity_ = (vehicles - 1) * static_cast<std::size_t>(max_in_flight_per_link);
  if (largest_queue_capacity_ >= 0xffffffffu || vehicles * vehicles > (std::size_t{1} << 34)) {
    throw std::invalid_argument("vehicle_count: " + std::to_string(vehicle_count) +
                                ": expected vehicle_count^2 below 2^34 and (vehicle_count - 1) * "
                                "max_in_flight_per_link below 2^32 (" +
                                std::to_string(max_in_flight_per_link) + " per link)");
  }
  const std::size_t initial_capacity = std::max<std::size_t>(
      1, std::min(vehicles - 1, kInitialSendersPerReceiver) * static_cast<std::size_t>(max_in_flight_per_link));
  queues_.assign(vehicles, Queue());
  for (Queue& queue : queues_) queue.entries.resize(initial_capacity);
  serial_part_.merge_scratch.resize(initial_capacity);
  decisions_.resize(vehicles);
  for (Decision& decision : decisions_) decision.accepted.reserve(std::min(vehicles - 1, kInitialSendersPerReceiver));
  link_in_flight_ = ZeroedArray<std::uint16_t>(vehicles * vehicles);
  link_is_bad_ = ZeroedArray<unsigned char>(vehicles * vehicles);
  broadcast_count_.assign(vehicles, 0);
  // A body is shared by every link that carries it; twice the per-link bound per sender leaves room
  // for the spread of jittered delays across receivers.
  const std::size_t body_count = vehicles * 2 * (static_cast<std::size_t>(max_in_flight_per_link) + 1);
  bodies_ = std::make_unique<Body[]>(body_count);
  free_bodies_.resize(body_count);
  for (std::size_t k = 0; k < body_count; ++k) free_bodies_[k] = static_cast<std::uint32_t>(body_count - 1 - k);
  free_body_count_ = body_count;
}

bool NetworkModel::link_drops(std::size_t link, std::uint64_t draw_index) noexcept {
  bool bad = link_is_bad_[link] != 0;
  if (bad || parameters_.burst_enter_probability > 0.0) {
    const double draw = unit_interval(random_bits(seed_key_, kBurstTransitionStream, link, draw_index));
    bad = bad ? !(draw < parameters_.burst_exit_probability) : draw < parameters_.burst_enter_probability;
    link_is_bad_[link] = bad ? 1 : 0;
  }
  const double probability = bad ? parameters_.burst_loss_probability : parameters_.loss_probability;
  if (probability <= 0.0) return false;
  if (probability >= 1.0) return true;
  return unit_interval(random_bits(seed_key_, kLossStream, link, draw_index)) < probability;
}

double NetworkModel::delay_normal(std::size_t link, std::uint64_t draw_index) const noexcept {
  return standard_normal(random_bits(seed_key_, kDelayStream, link, draw_index));
}

// Doubles a full queue (up to the largest it can need), unrolled from its head: allocates, but only
// the first time a receiver has this many messages in flight.
void NetworkModel::grow_queue(Queue& queue) noexcept {
  const std::size_t capacity = queue.entries.size();
  const std::size_t grown = std::min(largest_queue_capacity_, 2 * capacity);
  std::vector<Pending> entries(grown);
  for (std::size_t k = 0; k < capacity; ++k) {
    const std::size_t index = queue.head + k;
    entries[k] = queue.entries[index >= capacity ? index - capacity : index];
  }
  queue.entries.swap(entries);
  queue.head = 0;
}

void NetworkModel::enqueue(int receiver, double delivery_time, std::uint32_t body) noexcept {
  Queue& queue = queues_[receiver];
  const std::size_t held = queue.sorted + queue.arrivals;
  if (held == queue.entries.size()) grow_queue(queue);  // never beyond the link bounds' total
  Pending* entries = queue.entries.data();
  const std::size_t capacity = queue.entries.size();
  std::size_t slot = queue.head + held;
  if (slot >= capacity) slot -= capacity;
  if (held != 0) {
    const std::size_t previous = slot == 0 ? capacity - 1 : slot - 1;
    if (delivery_time < entries[previous].delivery_time) queue.arrivals_in_order = false;
  }
  if (queue.arrivals == 0 || delivery_time < queue.earliest_arrival) queue.earliest_arrival = delivery_time;
  entries[slot] = Pending{delivery_time, body, queue.next_order++};
  ++queue.arrivals;
}

// Sorts the arrivals (in the scratch buffer) and merges them, from the back, behind the sorted part.
void NetworkModel::merge_arrivals(int receiver, std::vector<Pending>& merge_scratch) noexcept {
  Queue& queue = queues_[receiver];
  Pending* entries = queue.entries.data();
  const std::size_t capacity = queue.entries.size();
  const auto physical = [&queue, capacity](std::size_t logical) {
    const std::size_t index = queue.head + logical;
    return index >= capacity ? index - capacity : index;
  };
  if (!queue.arrivals_in_order) {
    if (merge_scratch.size() < queue.arrivals) merge_scratch.resize(capacity);  // only when its queue grew
    Pending* scratch = merge_scratch.data();
    for (std::size_t k = 0; k < queue.arrivals; ++k) scratch[k] = entries[physical(queue.sorted + k)];
    const auto earlier_entry = [](const Pending& a, const Pending& b) {
      return earlier(a.delivery_time, a.order, b.delivery_time, b.order);
    };
    std::sort(scratch, scratch + queue.arrivals, earlier_entry);
    std::ptrdiff_t from_sorted = static_cast<std::ptrdiff_t>(queue.sorted) - 1;
    std::ptrdiff_t from_arrivals = static_cast<std::ptrdiff_t>(queue.arrivals) - 1;
    std::size_t destination = queue.sorted + queue.arrivals;
    while (from_arrivals >= 0) {
      --destination;
      if (from_sorted >= 0 && earlier_entry(scratch[from_arrivals], entries[physical(from_sorted)])) {
        entries[physical(destination)] = entries[physical(from_sorted--)];
      } else {
        entries[physical(destination)] = scratch[from_arrivals--];
      }
    }
  }
  queue.sorted += queue.arrivals;
  queue.arrivals = 0;
  queue.arrivals_in_order = true;
}

// One link of a broadcast found in range: loss, then the link's bound; what passes both is accepted
// with its delivery time (the body pool is asked in commit()).
void NetworkModel::decide_link(Decision& decision, int receiver, std::uint64_t draw_index, double now) noexcept {
  const std::size_t link =
      static_cast<std::size_t>(decision.message.sender) * static_cast<std::size_t>(vehicle_count_) +
      static_cast<std::size_t>(receiver);
  if (link_drops(link, draw_index)) {
    ++decision.lost;
    return;
  }
  if (link_in_flight_[link] >= max_in_flight_per_link_) {
    ++decision.overflowed;
    return;
  }
  double delay = parameters_.latency;
  if (parameters_.jitter > 0.0) delay = std::max(0.0, delay + parameters_.jitter * delay_normal(link, draw_index));
  decision.accepted.push_back(Accepted{receiver, now + delay});  // room reserved; grows with the receivers in range
}

// Queues one decided broadcast: one body from the pool for all its links (none left: every link
// overflows), then each accepted link.
void NetworkModel::commit(Decision& decision) noexcept {
  decision.pending = false;
  counters_.sent += static_cast<std::uint64_t>(vehicle_count_ - 1);
  counters_.lost += decision.lost;
  counters_.overflowed += decision.overflowed;
  counters_.out_of_range += decision.out_of_range;
  if (decision.accepted.empty()) return;
  if (free_body_count_.load(std::memory_order_relaxed) == 0) {
    counters_.overflowed += decision.accepted.size();
    return;
  }
  const std::uint32_t body = free_bodies_[free_body_count_.fetch_sub(1, std::memory_order_relaxed) - 1];
  bodies_[body].message = decision.message;
  bodies_[body].references.store(static_cast<std::uint32_t>(decision.accepted.size()), std::memory_order_relaxed);
  const std::size_t sender_links = static_cast<std::size_t>(decision.message.sender) * vehicle_count_;
  for (const Accepted& accepted : decision.accepted) {
    ++link_in_flight_[sender_links + static_cast<std::size_t>(accepted.receiver)];
    enqueue(accepted.receiver, accepted.delivery_time, body);
  }
}

void NetworkModel::commit_decided() noexcept {
  for (Decision& decision : decisions_) {
    if (decision.pending) commit(decision);
  }
}

NetworkModel::DeliveryPart NetworkModel::delivery_part() const {
  DeliveryPart part;
  part.merge_scratch.resize(serial_part_.merge_scratch.size());
  part.senders.reserve(std::min(queues_.size() - 1, kInitialSendersPerReceiver));
  return part;
}

bool NetworkModel::immediate_round_possible() const noexcept {
  if (parameters_.latency != 0.0 || parameters_.jitter != 0.0) return false;
  for (const Queue& queue : queues_) {
    if (queue.sorted != 0 || queue.arrivals != 0) return false;
  }
  return true;
}

// What commit() and deliver() would have counted: every sender's N - 1 links sent, those not in
// range, and the parts' losses and deliveries (with nothing in flight, no link is full and no body
// missing).
void NetworkModel::finish_immediate_round(DeliveryPart* parts, std::size_t part_count) noexcept {
  const std::uint64_t vehicles = static_cast<std::uint64_t>(vehicle_count_);
  std::uint64_t in_range = 0;
  for (std::size_t k = 0; k < part_count; ++k) {
    DeliveryPart& part = parts[k];
    counters_.lost += part.lost;
    counters_.delivered += part.delivered;
    in_range += part.in_range;
    part.lost = part.delivered = part.in_range = 0;
  }
  counters_.sent += vehicles * (vehicles - 1);
  if (std::isfinite(parameters_.range)) counters_.out_of_range += vehicles * (vehicles - 1) - in_range;
  for (std::uint64_t& count : broadcast_count_) ++count;
}

void NetworkModel::finish_delivery(DeliveryPart& part) noexcept {
  counters_.delivered += part.delivered;
  part.delivered = 0;
}

void NetworkModel::update_positions(const Vector3* true_positions) noexcept {
  if (std::isfinite(parameters_.range)) range_index_.index(true_positions);
}

// Every draw of a link depends only on the link and the sender's broadcast count, and a receiver
// gets at most one entry per broadcast, so the order in which the receivers are offered the
// message changes nothing: the range index may visit them in any order.
void NetworkModel::decide(const NeighbourMessage& message, double now) noexcept {
  const int sender = message.sender;
  if (sender < 0 || sender >= vehicle_count_ || !std::isfinite(now)) return;
  Decision& decision = decisions_[static_cast<std::size_t>(sender)];
  decision.pending = true;
  decision.message = message;
  decision.lost = decision.overflowed = decision.out_of_range = 0;
  decision.accepted.clear();
  const std::uint64_t draw_index = broadcast_count_[static_cast<std::size_t>(sender)]++;
  if (!std::isfinite(parameters_.range)) {
    for (int receiver = 0; receiver < vehicle_count_; ++receiver) {
      if (receiver != sender) decide_link(decision, receiver, draw_index, now);
    }
    return;
  }
  std::uint64_t in_range = 0;
  range_index_.for_each_within(sender, [&](int receiver) {
    ++in_range;
    decide_link(decision, receiver, draw_index, now);
  });
  decision.out_of_range = static_cast<std::uint64_t>(vehicle_count_ - 1) - in_range;
}

void NetworkModel::broadcast(const NeighbourMessage& message, double now) noexcept {
  decide(message, now);
  const int sender = message.sender;
  if (sender >= 0 && sender < vehicle_count_ && decisions_[static_cast<std::size_t>(sender)].pending) {
    commit(decisions_[static_cast<std::size_t>(sender)]);
  }
}

void NetworkModel::broadcast(const NeighbourMessage& message, const Vector3* sender_positions, double now) noexcept {
  update_positions(sender_positions);
  broadcast(message, now);
  update_positions(nullptr);  // the caller's array need not outlive the call
}

}  // namespace pigeon
