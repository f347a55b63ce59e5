// In-memory model of the vehicles' WLAN for the lockstep simulator: per-link latency, jitter,
// i.i.d. and burst (Gilbert-Elliott) loss, and a range limit. Seeded and deterministic; storage is
// preallocated at construction, so broadcast() and deliver() do not allocate, except when a
// receiver holds more messages in flight than its queue has ever held (see the constructor). The
// per-link tables' pages are mapped by the kernel when first written, so they cost the links used.
#pragma once

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "pigeon/math_types.hpp"
#include "pigeon/network_parameters.hpp"
#include "pigeon/range_index.hpp"
#include "pigeon/zeroed_array.hpp"

namespace pigeon {

struct NeighbourMessage {
  int sender = 0;
  std::uint64_t sequence = 0;
  double send_time = 0.0;  // s
  KinematicState state;
  bool safety_filtering = false;  // the sender runs the safety filter
  bool failsafe = false;          // the sender holds in a failsafe: it avoids no one
};

struct NetworkCounters {
  std::uint64_t sent = 0;  // message-link pairs offered
  std::uint64_t delivered = 0;
  std::uint64_t lost = 0;  // i.i.d. or burst loss
  std::uint64_t out_of_range = 0;
  std::uint64_t overflowed = 0;  // more in flight than preallocated
};

// How many messages one link must hold at once so that messages broadcast at broadcast_rate_hz
// are delayed, not dropped, by the parameters' latency and jitter (up to latency + 4 jitter): the
// default 8 when that is enough, at most 65535.
int in_flight_bound(const NetworkParameters& parameters, double broadcast_rate_hz) noexcept;

class NetworkModel {
 public:
  // max_in_flight_per_link bounds how many messages one link holds at once.
  // Preallocates per receiver a queue of min(vehicle_count - 1, 64) * max_in_flight_per_link slots
  // of 16 bytes, doubled (up to (vehicle_count - 1) * max_in_flight_per_link) the first time more
  // than that are in flight to it: a range-limited swarm keeps queues proportional to the senders
  // in range, a complete one reaches N^2 slots (1000 vehicles, 8 per link: 128 MB). Plus 3 bytes of
  // link state per ordered pair (touched only for links in range), 2 * (max_in_flight_per_link + 1)
  // message bodies per vehicle and the range index. Throws std::invalid_argument for invalid
  // parameters, vehicle_count < 1 or max_in_flight_per_link outside [1, 65535].
  NetworkModel(const NetworkParameters& parameters, int vehicle_count, std::uint64_t seed,
               int max_in_flight_per_link = 8);

  // Offers message to every other vehicle; sender_positions[k] is vehicle k's true position now
  // (used for the range limit; may be null when the range is infinite, else null means every link
  // is out of range). The delay is measured from now (not from message.send_time). Per link, in
  // this order: out of range -> counted; lost (the link's Gilbert-Elliott state moves first, then
  // the message is lost with loss_probability in the good state, burst_loss_probability in the
  // bad one) -> counted; link full or the body pool empty -> counted as overflowed; else it is queued.
  // A message whose sender is not in [0, vehicle_count), or a non-finite now, is ignored (nothing
  // counted).
  //
  // Determinism: every random draw of link (sender -> receiver) is a function of the seed, the link
  // and how many messages that sender broadcast before, so what arrives when does not depend on the
  // order in which different senders broadcast within a step. A link's burst state advances once
  // per in-range message on it.
  void broadcast(const NeighbourMessage& message, const Vector3* sender_positions, double now) noexcept;

  // The same for many broadcasts over the same positions: index them once (the array must stay
  // valid and unchanged until the next update_positions), then broadcast without them. The range
  // test then costs what the receivers near the sender cost, not vehicle_count; the counters count
  // the same (sent: vehicle_count - 1 per broadcast, out_of_range: those not near).
  void update_positions(const Vector3* true_positions) noexcept;
  void broadcast(const NeighbourMessage& message, double now) noexcept;

  // Calls on_delivery(receiver, message) for every message due at or before now, receiver by
  // receiver in increasing index, each receiver's in order of delivery time (equal times in the
  // order they were broadcast). Cost per delivered message-link: O(1) when messages reach a
  // receiver in delivery order (no jitter, non-decreasing broadcast times); otherwise each batch of
  // arrivals is sorted once (O(log batch)) and merged. The message reference is valid only during
  // the call; messages that the callback itself broadcasts wait for the next deliver().
  template <typename Callback>
  void deliver(double now, Callback&& on_delivery) noexcept;

  // The same broadcasts and deliveries, split so that a caller's threads can share them (the
  // lockstep simulator's): what is computed is the same as with broadcast() and deliver().
  // decide(message, now) makes the random draws of one broadcast over the indexed positions; calls
  // for different senders may run on different threads at once, each sender at most once before
  // commit_decided(), which then queues every decided broadcast in sender order, on one thread.
  void decide(const NeighbourMessage& message, double now) noexcept;
  void commit_decided() noexcept;
  // deliver() for receivers [begin, end) only: parts over disjoint receivers may run on different
  // threads at once, each with its own part, and nothing else of the model meanwhile;
  // finish_delivery(part) then, on one thread, adds what the part delivered to the counters.
  // delivery_part() makes a part with room to merge what the queues hold now.
  class DeliveryPart;
  DeliveryPart delivery_part() const;
  template <typename Callback>
  void deliver_part(double now, int begin, int end, DeliveryPart& part, Callback&& on_delivery) noexcept;
  void finish_delivery(DeliveryPart& part) noexcept;

  // With neither latency nor jitter and nothing in flight, what one round of broadcasts (one from
  // every vehicle, over the indexed positions) followed by deliver() delivers can be found receiver
  // by receiver, without queues: for receivers [begin, end), deliver_round_immediately() makes each
  // link's draws and calls on_delivery(receiver, message_of(sender)) for what arrives, senders in
  // increasing index, as deliver() would; parts over disjoint receivers may run on different
  // threads at once. finish_immediate_round() then counts the round's broadcasts and adds the
  // parts. The same draws, counters and deliveries as broadcast() for every sender, then deliver().
  bool immediate_round_possible() const noexcept;
  template <typename MessageOf, typename Callback>
  void deliver_round_immediately(int begin, int end, DeliveryPart& part, MessageOf&& message_of,
                                 Callback&& on_delivery) noexcept;
  void finish_immediate_round(DeliveryPart* parts, std::size_t part_count) noexcept;

  const NetworkCounters& counters() const { return counters_; }

 private:
  struct Pending {
    double delivery_time;
    std::uint32_t body;
    std::uint32_t order;  // per-receiver broadcast order, compared modulo 2^32
  };

 public:
  class DeliveryPart {
   private:
    friend class NetworkModel;
    std::vector<Pending> merge_scratch;  // as large as the largest queue it merged
    std::vector<int> senders;            // of one receiver, in an immediate round
    std::uint64_t delivered = 0;
    std::uint64_t lost = 0;
    std::uint64_t in_range = 0;
  };

 private:
  // One broadcast's draws, as decide() leaves them for commit_decided().
  struct Accepted {
    int receiver;
    double delivery_time;
  };
  struct Decision {
    bool pending = false;
    NeighbourMessage message;
    std::uint64_t lost = 0;
    std::uint64_t overflowed = 0;
    std::uint64_t out_of_range = 0;
    std::vector<Accepted> accepted;  // in the order the receivers were visited
  };
  struct Body {
    NeighbourMessage message;
    std::atomic<std::uint32_t> references{0};  // links still holding it
  };
  // A receiver's ring of entries.size() slots from head: `sorted` entries in delivery order, then
  // `arrivals` appended by broadcast() since, sorted and merged in only when one of them could be due
  // (or at once when they arrived in order, the case without jitter).
  struct Queue {
    std::uint32_t head = 0;
    std::uint32_t sorted = 0;
    std::uint32_t arrivals = 0;
    std::uint32_t next_order = 0;
    double earliest_arrival = 0.0;
    bool arrivals_in_order = true;
    std::vector<Pending> entries;
  };

  void merge_arrivals(int receiver, std::vector<Pending>& scratch) noexcept;
  void grow_queue(Queue& queue) noexcept;
  void decide_link(Decision& decision, int receiver, std::uint64_t draw_index, double now) noexcept;
  void commit(Decision& decision) noexcept;
  void enqueue(int receiver, double delivery_time, std::uint32_t body) noexcept;
  bool link_drops(std::size_t link, std::uint64_t draw_index) noexcept;
  double delay_normal(std::size_t link, std::uint64_t draw_index) const noexcept;

  NetworkParameters parameters_;
  int vehicle_count_;
  std::uint64_t seed_key_;
  int max_in_flight_per_link_;
  std::size_t largest_queue_capacity_;  // per receiver: (vehicle_count - 1) * per-link bound
  std::vector<Queue> queues_;
  std::vector<Decision> decisions_;  // per sender
  DeliveryPart serial_part_;         // deliver()'s
  RangeIndex range_index_;           // used only when the range is finite
  // Dense per ordered pair, but only the links in range are ever written (docs/lockstep-scaling.md).
  ZeroedArray<std::uint16_t> link_in_flight_;   // [sender * vehicle_count + receiver]
  ZeroedArray<unsigned char> link_is_bad_;      // Gilbert-Elliott state, same indexing
  std::vector<std::uint64_t> broadcast_count_;  // per sender
  std::unique_ptr<Body[]> bodies_;
  std::vector<std::uint32_t> free_bodies_;
  std::atomic<std::size_t> free_body_count_{0};  // deliveries on several threads return bodies at once
  NetworkCounters counters_;
};

template <typename Callback>
void NetworkModel::deliver(double now, Callback&& on_delivery) noexcept {
  deliver_part(now, 0, vehicle_count_, serial_part_, on_delivery);
  finish_delivery(serial_part_);
}

template <typename Callback>
void NetworkModel::deliver_part(double now, int begin, int end, DeliveryPart& part, Callback&& on_delivery) noexcept {
  for (int receiver = begin; receiver < end; ++receiver) {
    Queue& queue = queues_[receiver];
    if (queue.arrivals != 0 && (queue.arrivals_in_order || queue.earliest_arrival <= now)) {
      merge_arrivals(receiver, part.merge_scratch);
    }
    const Pending* entries = queue.entries.data();
    const std::size_t capacity = queue.entries.size();
    while (queue.sorted != 0) {
      const Pending due = entries[queue.head];
      if (!(due.delivery_time <= now)) break;
      if (++queue.head == capacity) queue.head = 0;
      --queue.sorted;
      const Body& body = bodies_[due.body];
      --link_in_flight_[static_cast<std::size_t>(body.message.sender) * vehicle_count_ + receiver];
      ++part.delivered;
      on_delivery(receiver, static_cast<const NeighbourMessage&>(body.message));
      if (bodies_[due.body].references.fetch_sub(1, std::memory_order_relaxed) == 1) {
        free_bodies_[free_body_count_.fetch_add(1, std::memory_order_relaxed)] = due.body;
      }
    }
  }
}

template <typename MessageOf, typename Callback>
void NetworkModel::deliver_round_immediately(int begin, int end, DeliveryPart& part, MessageOf&& message_of,
                                             Callback&& on_delivery) noexcept {
  const bool range_limited = std::isfinite(parameters_.range);
  const std::size_t vehicles = static_cast<std::size_t>(vehicle_count_);
  std::vector<int>& senders = part.senders;
  for (int receiver = begin; receiver < end; ++receiver) {
    senders.clear();  // room reserved; grows with the senders in range
    if (range_limited) {
      // Within range is symmetric: the senders near the receiver are those it is near.
      range_index_.for_each_within(receiver, [&senders](int sender) { senders.push_back(sender); });
      std::sort(senders.begin(), senders.end());
      part.in_range += senders.size();
    } else {
      for (int sender = 0; sender < vehicle_count_; ++sender) {
        if (sender != receiver) senders.push_back(sender);
      }
    }
    for (const int sender : senders) {
      const std::size_t link = static_cast<std::size_t>(sender) * vehicles + static_cast<std::size_t>(receiver);
      if (link_drops(link, broadcast_count_[static_cast<std::size_t>(sender)])) {
        ++part.lost;
        continue;
      }
      ++part.delivered;
      on_delivery(receiver, static_cast<const NeighbourMessage&>(message_of(sender)));
    }
  }
}

}  // namespace pigeon
