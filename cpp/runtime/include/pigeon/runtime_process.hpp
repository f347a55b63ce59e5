// What the runtime's executables share around the runtimes: a small command-line parser with
// messages naming the option, SIGTERM/SIGINT turned into a stop flag, and the LCM receive thread.
#pragma once

#include <atomic>
#include <string>
#include <thread>
#include <vector>

#include "pigeon/lcm_transport.hpp"
#include "pigeon/message_authentication.hpp"
#include "pigeon/realtime_options.hpp"

namespace pigeon {

// --name value options and --flag switches. Throws std::invalid_argument naming the option.
class CommandLine {
 public:
  // value_options take a value, flags do not; anything else is an error. An option may repeat
  // (values() returns each).
  CommandLine(int argc, char** argv, const std::vector<std::string>& value_options,
              const std::vector<std::string>& flags);
  bool has(const std::string& name) const;
  std::string value(const std::string& name, const std::string& fallback = "") const;
  std::vector<std::string> values(const std::string& name) const;
  // The value as an integer in [lowest, highest].
  int integer(const std::string& name, int fallback, int lowest, int highest) const;
  std::string require(const std::string& name) const;

 private:
  std::vector<std::pair<std::string, std::string>> options_;
};

// --realtime, --sched-fifo PRIO, --mlockall, --cpu N, --cpu-dma-latency US into options: --realtime
// alone means SCHED_FIFO kDefaultRealtimePriority, mlockall and a CPU latency request of 0 us.
RealtimeOptions realtime_options_from(const CommandLine& command_line);

// --key-dir DIR (swarm.key and station.pub, docs/security.md) or --no-auth. Neither: unauthenticated,
// and a warning on stderr says so. Throws std::invalid_argument naming the option or the key file.
AuthenticationKeys authentication_keys_from(const CommandLine& command_line, const char* process_name);

// Sets *stop on SIGTERM and SIGINT (async-signal-safe: a lock-free atomic store).
void install_stop_signal_handlers(std::atomic<bool>* stop);

// PIGEON_LCM_RECEIVE_THREAD=1: receive through LCM's own thread even on udpm:// URLs (to compare
// the costs of the two receive paths, docs/launch.md).
bool lcm_receive_thread_asked();

// Runs an LcmReceiveLoop over the instances in its own thread; stops and joins on destruction.
class ReceiveThread {
 public:
  explicit ReceiveThread(std::vector<lcm_t*> instances);
  ~ReceiveThread();
  ReceiveThread(const ReceiveThread&) = delete;
  ReceiveThread& operator=(const ReceiveThread&) = delete;
  bool failed() const { return failed_.load(); }

 private:
  LcmReceiveLoop loop_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> failed_{false};
  std::thread thread_;
};

}  // namespace pigeon
