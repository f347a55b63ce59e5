// pigeon-logger: writes every message heard on every given LCM URL to one LCM event log (the
// standard lcm_eventlog_t format, readable by lcm-logplayer and the lcm Python package). Flushes
// once a second and closes the log cleanly on SIGTERM/SIGINT. udpm:// URLs, each its own, are read
// by the logger's thread (UdpmReceiver, kernel receive times); others, or all with
// PIGEON_LCM_RECEIVE_THREAD=1, through LCM's receive threads.
#include <lcm/eventlog.h>
#include <lcm/lcm.h>

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "pigeon/lcm_transport.hpp"
#include "pigeon/periodic_loop.hpp"
#include "pigeon/runtime_process.hpp"
#include "pigeon/udpm_receiver_set.hpp"

namespace {

const char* kUsage = "usage: pigeon-logger --output FILE.lcmlog --url URL [--url URL ...]\n";

constexpr int kMaxDatagramsPerSocket = 256;
constexpr std::int64_t kReceiveBudgetPerSocketNs = 5000000;
constexpr int kWaitMs = 50;
// Larger than any message of the runtime (LOOP_TIMING, about 24 kB, is the largest); the buffers
// are touched only as far as a message fills them.
constexpr int kMaxMessageBytes = 1 << 20;

struct Log {
  lcm_eventlog_t* eventlog = nullptr;
  std::map<std::string, long long, std::less<>> counts;
  long long write_failures = 0;
};

void write_event(Log* log, const char* channel, const unsigned char* data, int size, std::int64_t receive_utime) {
  lcm_eventlog_event_t event{};
  event.timestamp = receive_utime;
  event.channellen = static_cast<int32_t>(std::strlen(channel));
  event.datalen = size;
  event.channel = const_cast<char*>(channel);
  event.data = const_cast<unsigned char*>(data);
  if (lcm_eventlog_write_event(log->eventlog, &event) != 0) ++log->write_failures;
  const auto counted = log->counts.find(channel);
  if (counted != log->counts.end()) {
    ++counted->second;
  } else {
    log->counts.emplace(channel, 1);
  }
}

void on_any_datagram(const char* channel, const unsigned char* data, int size, std::int64_t receive_utime, void* user) {
  write_event(static_cast<Log*>(user), channel, data, size, receive_utime);
}

void on_any_message(const lcm_recv_buf_t* buffer, const char* channel, void* user) {
  on_any_datagram(channel, static_cast<const unsigned char*>(buffer->data), static_cast<int>(buffer->data_size),
                  buffer->recv_utime, user);
}

// Flushes the log once a second while the receive step returns true and no stop is asked.
template <typename ReceiveStep>
int receive_until_stopped(Log* log, const std::atomic<bool>& stop, ReceiveStep&& receive_step) {
  std::int64_t next_flush = pigeon::monotonic_now_ns() + 1000000000LL;
  while (!stop.load()) {
    if (!receive_step()) return 1;
    if (pigeon::monotonic_now_ns() >= next_flush) {
      std::fflush(log->eventlog->f);
      next_flush += 1000000000LL;
    }
  }
  return 0;
}

// udpm:// URLs, each its own: the logger's thread reads the sockets (UdpmReceiver), as the vehicles
// do, instead of one LCM receive thread per URL handing every message over through a pipe.
int log_from_sockets(const std::vector<std::string>& urls, Log* log, const std::atomic<bool>& stop) {
  pigeon::UdpmReceiverSet receivers;
  try {
    for (const std::string& url : urls)
      receivers.add(url, kMaxMessageBytes).subscribe_every_channel(on_any_datagram, log);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "pigeon-logger: %s\n", error.what());
    return 1;
  }
  std::fprintf(stderr, "pigeon-logger: writing from %zu URL(s), read by the logger's thread (recvmmsg)\n", urls.size());
  const int status = receive_until_stopped(log, stop, [&] {
    if (receivers.drain(kWaitMs, kMaxDatagramsPerSocket, kReceiveBudgetPerSocketNs)) return true;
    std::fprintf(stderr, "pigeon-logger: reading a socket failed\n");
    return false;
  });
  for (std::size_t k = 0; k < urls.size(); ++k) {
    const pigeon::UdpmReceiveCounters& counters = receivers.receivers()[k]->counters();
    if (counters.malformed + counters.oversized > 0) {
      std::fprintf(stderr, "pigeon-logger: %s: %llu malformed and %llu oversized datagrams dropped\n", urls[k].c_str(),
                   static_cast<unsigned long long>(counters.malformed),
                   static_cast<unsigned long long>(counters.oversized));
    }
  }
  return status;
}

int log_through_lcm(const std::vector<std::string>& urls, Log* log, const std::atomic<bool>& stop) {
  std::vector<lcm_t*> instances;
  int status = 0;
  for (const std::string& url : urls) {
    lcm_t* instance = lcm_create(url.c_str());
    if (instance == nullptr) {
      std::fprintf(stderr, "pigeon-logger: LCM URL %s: cannot be opened\n", url.c_str());
      status = 1;
      break;
    }
    lcm_subscribe(instance, ".*", on_any_message, log);
    instances.push_back(instance);
  }
  if (status == 0) {
    std::fprintf(stderr, "pigeon-logger: writing from %zu URL(s), read by LCM's threads\n", urls.size());
    // One thread does it all: the handler writes to the log, so nothing is shared.
    pigeon::LcmReceiveLoop loop;
    for (lcm_t* instance : instances) loop.add(instance);
    status = receive_until_stopped(log, stop, [&] {
      if (loop.poll_once(kWaitMs)) return true;
      std::fprintf(stderr, "pigeon-logger: polling LCM failed\n");
      return false;
    });
  }
  for (lcm_t* instance : instances) lcm_destroy(instance);
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace pigeon;
  std::string output;
  std::vector<std::string> urls;
  try {
    const CommandLine command_line(argc, argv, {"output", "url"}, {"help"});
    if (command_line.has("help")) {
      std::fputs(kUsage, stdout);
      return 0;
    }
    output = command_line.require("output");
    urls = command_line.values("url");
    if (urls.empty()) throw std::invalid_argument("--url: required (at least one)");
  } catch (const std::exception& error) {
    std::fprintf(stderr, "pigeon-logger: %s\n%s", error.what(), kUsage);
    return 2;
  }

  std::atomic<bool> stop{false};
  install_stop_signal_handlers(&stop);
  Log log;
  log.eventlog = lcm_eventlog_create(output.c_str(), "w");
  if (log.eventlog == nullptr) {
    std::fprintf(stderr, "pigeon-logger: %s: cannot be opened for writing: %s\n", output.c_str(), std::strerror(errno));
    return 1;
  }
  std::fprintf(stderr, "pigeon-logger: writing %s\n", output.c_str());
  const int status = !lcm_receive_thread_asked() && distinct_udpm_urls(urls) ? log_from_sockets(urls, &log, stop)
                                                                             : log_through_lcm(urls, &log, stop);
  long long total = 0;
  for (const auto& entry : log.counts) total += entry.second;
  lcm_eventlog_destroy(log.eventlog);
  std::fprintf(stderr, "pigeon-logger: %lld events on %zu channels written to %s%s\n", total, log.counts.size(),
               output.c_str(), log.write_failures > 0 ? " (some writes failed)" : "");
  for (const auto& entry : log.counts)
    std::fprintf(stderr, "pigeon-logger:   %-20s %lld\n", entry.first.c_str(), entry.second);
  return log.write_failures > 0 ? 1 : status;
}
