// Several UdpmReceivers read by one thread: epoll says which sockets have datagrams, and only those
// are drained. The plant's physics loop polls its set without waiting; the logger waits on its own.
#pragma once

#include <sys/epoll.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "pigeon/udpm_receiver.hpp"

namespace pigeon {

// True when every URL is udpm:// and no two are the same: each gets a socket of its own.
bool distinct_udpm_urls(const std::vector<std::string>& urls);

class UdpmReceiverSet {
 public:
  UdpmReceiverSet();  // throws std::runtime_error when epoll cannot be set up
  ~UdpmReceiverSet();
  UdpmReceiverSet(const UdpmReceiverSet&) = delete;
  UdpmReceiverSet& operator=(const UdpmReceiverSet&) = delete;

  // Throws std::runtime_error naming the URL (see UdpmReceiver).
  UdpmReceiver& add(const std::string& url, int max_message_bytes = LcmDatagramAssembler::kMaxMessageBytes);
  // Waits up to timeout_ms (0: not at all) for a socket to have datagrams, then drains every socket
  // that has (UdpmReceiver::drain with the given limits). False when a socket or epoll failed. No
  // allocation.
  bool drain(int timeout_ms, int max_datagrams_per_socket, std::int64_t budget_ns_per_socket) noexcept;
  const std::vector<std::unique_ptr<UdpmReceiver>>& receivers() const noexcept { return receivers_; }

 private:
  int epoll_ = -1;
  std::vector<std::unique_ptr<UdpmReceiver>> receivers_;
  std::vector<epoll_event> events_;  // room for every receiver's
};

}  // namespace pigeon
