// The publisher thread: the log lines, and the actuator commands and statuses the
// real-time thread queued, encoded and published (it may allocate and block; not real-time).
#include "daemon_impl.hpp"

#include <cstdarg>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

namespace motioncue {

void Daemon::Impl::log(const char* fmt, ...) {
  if (quiet) return;
  va_list ap;
  va_start(ap, fmt);
  std::fputs("motioncued: ", stderr);
  std::vfprintf(stderr, fmt, ap);
  std::fputc('\n', stderr);
  va_end(ap);
}

void Daemon::Impl::print(const LogEvent& e) {
  switch (e.kind) {
    case LogKind::RtSetup:
      log("real-time thread: %s; memory %s; tick %.3f ms", e.a > 0 ? ("SCHED_FIFO priority " + std::to_string(e.a) + " granted").c_str()
                                                                : (e.a == 0 ? "SCHED_FIFO not asked for" : "SCHED_FIFO denied (EPERM: run as root or grant CAP_SYS_NICE / rtprio)"),
          e.b ? "locked (mlockall)" : (e.a == 0 ? "locking not asked for" : "not locked (mlockall denied)"), ec.dt * 1e3);
      break;
    case LogKind::State: log("tick %lld: %s -> %s", (long long)e.tick, to_string(BaseState(e.a)), to_string(BaseState(e.b))); break;
    case LogKind::Fault: log("tick %lld: FAULT latched: %s", (long long)e.tick, fault_names(e.a).c_str()); break;
    case LogKind::CommandAccepted: log("tick %lld: command %s accepted", (long long)e.tick, command_name(e.a)); break;
    case LogKind::CommandRejected:
      log("tick %lld: command %s (%d) rejected in state %s", (long long)e.tick, command_name(e.a), e.a, to_string(BaseState(e.b)));
      break;
    case LogKind::DeadlineMisses: log("tick %lld: %d deadlines missed in a row", (long long)e.tick, e.a); break;
    case LogKind::QueueFull: log("tick %lld: publisher queue full, %d commands dropped so far", (long long)e.tick, e.a); break;
  }
}

void Daemon::Impl::publish_loop() {
  std::vector<std::uint8_t> abuf(std::size_t(actuator_command_t{}.getEncodedSize())),
      sbuf(std::size_t(platform_status_t{}.getEncodedSize()));
  for (;;) {
    const bool done = rt_done.load(std::memory_order_acquire);
    bool any = false;
    actuator_command_t am;
    while (actuators.pop(am)) {
      any = true;
      const int n = am.encode(abuf.data(), 0, int(abuf.size()));
      if (n > 0) lcm_publish(lcm, dp.actuator_channel.c_str(), abuf.data(), unsigned(n));
    }
    platform_status_t sm_msg;
    while (statuses.pop(sm_msg)) {
      any = true;
      const int n = sm_msg.encode(sbuf.data(), 0, int(sbuf.size()));
      if (n > 0) lcm_publish(lcm, dp.status_channel.c_str(), sbuf.data(), unsigned(n));
      if (sm_msg.shutting_down)
        log("parked; final status published after %lld ticks (%lld deadlines missed, wake-up p99 %.0f us, compute p99 %.0f us)",
            (long long)sm_msg.tick, (long long)sm_msg.deadline_misses, sm_msg.wake_latency_p99_us, sm_msg.compute_p99_us);
    }
    LogEvent e;
    while (logs.pop(e)) {
      any = true;
      print(e);
    }
    if (done && actuators.empty() && statuses.empty() && logs.empty()) break;
    if (!any) std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
}

}  // namespace motioncue
