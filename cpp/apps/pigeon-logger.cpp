// pigeon-logger: writes every message heard on every given LCM URL to one LCM event log (the
// standard lcm_eventlog_t format, readable by lcm-logplayer and the lcm Python package). Flushes
// once a second and closes the log cleanly on SIGTERM/SIGINT.
#include <lcm/eventlog.h>
#include <lcm/lcm.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "pigeon/lcm_transport.hpp"
#include "pigeon/periodic_loop.hpp"
#include "pigeon/runtime_process.hpp"

namespace {

const char* kUsage = "usage: pigeon-logger --output FILE.lcmlog --url URL [--url URL ...]\n";

struct Log {
  lcm_eventlog_t* eventlog = nullptr;
  std::map<std::string, long long> counts;
  long long write_failures = 0;
};

void on_any_message(const lcm_recv_buf_t* buffer, const char* channel, void* user) {
  Log* log = static_cast<Log*>(user);
  lcm_eventlog_event_t event{};
  event.timestamp = buffer->recv_utime;
  event.channellen = static_cast<int32_t>(std::strlen(channel));
  event.datalen = static_cast<int32_t>(buffer->data_size);
  event.channel = const_cast<char*>(channel);
  event.data = buffer->data;
  if (lcm_eventlog_write_event(log->eventlog, &event) != 0) ++log->write_failures;
  ++log->counts[channel];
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
  int status = 0;
  {
    std::vector<lcm_t*> instances;
    for (const std::string& url : urls) {
      lcm_t* instance = lcm_create(url.c_str());
      if (instance == nullptr) {
        std::fprintf(stderr, "pigeon-logger: LCM URL %s: cannot be opened\n", url.c_str());
        status = 1;
        break;
      }
      lcm_subscribe(instance, ".*", on_any_message, &log);
      instances.push_back(instance);
    }
    if (status == 0) {
      std::fprintf(stderr, "pigeon-logger: writing %s from %zu URL(s)\n", output.c_str(), urls.size());
      // One thread does it all: the handler writes to the log, so nothing is shared.
      LcmReceiveLoop loop;
      for (lcm_t* instance : instances) loop.add(instance);
      std::int64_t next_flush = monotonic_now_ns() + 1000000000LL;
      while (!stop.load()) {
        if (!loop.poll_once(50)) {
          std::fprintf(stderr, "pigeon-logger: polling LCM failed\n");
          status = 1;
          break;
        }
        if (monotonic_now_ns() >= next_flush) {
          std::fflush(log.eventlog->f);
          next_flush += 1000000000LL;
        }
      }
    }
    for (lcm_t* instance : instances) lcm_destroy(instance);
  }
  long long total = 0;
  for (const auto& entry : log.counts) total += entry.second;
  lcm_eventlog_destroy(log.eventlog);
  std::fprintf(stderr, "pigeon-logger: %lld events on %zu channels written to %s%s\n", total, log.counts.size(),
               output.c_str(), log.write_failures > 0 ? " (some writes failed)" : "");
  for (const auto& entry : log.counts)
    std::fprintf(stderr, "pigeon-logger:   %-20s %lld\n", entry.first.c_str(), entry.second);
  return log.write_failures > 0 ? 1 : status;
}
