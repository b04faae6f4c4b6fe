// The publisher thread: the actuator commands and statuses the real-time thread queued,
// encoded and published; the log lines (rate-limited) and the audit log. It may allocate
// and block; it is not real-time.
#include "daemon_impl.hpp"

#include "motioncue/daemon/service_notify.hpp"

#include <cstdarg>
#include <cstdio>
#include <ctime>
#include <string>
#include <thread>
#include <vector>

namespace motioncue {

namespace {
// At most this many lines of one burst per second; the rest are counted and summarised.
constexpr int kLogLinesPerSecond = 20;
bool rate_limited(LogKind k) {
  // Lines an outsider can cause by sending packets; state changes and faults always print.
  return k == LogKind::CommandAccepted || k == LogKind::CommandRejected || k == LogKind::SessionRestart ||
         k == LogKind::SeqRelock || k == LogKind::NewSource || k == LogKind::SessionConflict;
}
std::string hex(std::int64_t v) {
  char b[32];
  std::snprintf(b, sizeof b, "%016llx", (unsigned long long)v);
  return b;
}
}  // namespace

void Daemon::Impl::log(const char* fmt, ...) {
  if (quiet) return;
  va_list ap;
  va_start(ap, fmt);
  std::fputs("motioncued: ", log_out);
  std::vfprintf(log_out, fmt, ap);
  std::fputc('\n', log_out);
  std::fflush(log_out);
  va_end(ap);
}

bool Daemon::Impl::log_allowed(LogKind k) {
  if (!rate_limited(k)) return true;
  const double now = mono_now();
  if (now - log_window_start >= 1.0) {
    if (log_window_suppressed > 0)
      log("%lld log lines suppressed in the last %.1f s (rate limit %d/s; the counters and the audit log have everything)",
          (long long)log_window_suppressed, now - log_window_start, kLogLinesPerSecond);
    log_window_start = now;
    log_window_lines = 0;
    log_window_suppressed = 0;
  }
  if (log_window_lines < kLogLinesPerSecond) {
    ++log_window_lines;
    return true;
  }
  ++log_window_suppressed;
  log_suppressed.fetch_add(1, std::memory_order_relaxed);
  return false;
}

void Daemon::Impl::print(const LogEvent& e) {
  if (!log_allowed(e.kind)) return;
  switch (e.kind) {
    case LogKind::RtSetup:
      log("real-time thread: %s; memory %s; tick %.3f ms", e.a > 0 ? ("SCHED_FIFO priority " + std::to_string(e.a) + " granted").c_str()
                                                                : (e.a == 0 ? "SCHED_FIFO not asked for" : "SCHED_FIFO denied (EPERM: run as root or grant CAP_SYS_NICE / rtprio)"),
          e.b == 2 ? "locked (mlockall, MCL_ONFAULT)" : e.b == 1 ? "locked (mlockall)" : (e.a == 0 ? "locking not asked for" : "not locked (mlockall denied)"),
          ec.dt * 1e3);
      break;
    case LogKind::State: log("tick %lld: %s -> %s", (long long)e.tick, to_string(BaseState(e.a)), to_string(BaseState(e.b))); break;
    case LogKind::Fault: log("tick %lld: FAULT latched: %s", (long long)e.tick, fault_names(e.a).c_str()); break;
    case LogKind::CommandAccepted:
    case LogKind::CommandRejected:
      log("tick %lld: command %s (%d) id %s from %s: %s in state %s", (long long)e.tick, command_name(e.a), e.a,
          hex(e.x).c_str(), ipv4_text(std::uint32_t(e.y >> 8)).c_str(), result_name(std::int8_t(e.y & 0xff)),
          to_string(BaseState(e.b)));
      break;
    case LogKind::DeadlineMisses: log("tick %lld: %d deadlines missed in a row", (long long)e.tick, e.a); break;
    case LogKind::QueueFull: log("tick %lld: publisher queue full, %d commands dropped so far", (long long)e.tick, e.a); break;
    case LogKind::SessionRestart:
      log("vehicle source %lld: new session %s (a sender restart): the cue fades out and in", (long long)e.x, hex(e.y).c_str());
      break;
    case LogKind::SeqRelock: log("vehicle source %lld: seq re-locked at %lld", (long long)e.x, (long long)e.y); break;
    case LogKind::NewSource: log("vehicle source %lld (session %s) taken", (long long)e.x, hex(e.y).c_str()); break;
    case LogKind::SessionConflict:
      log("vehicle source %lld: two sessions at once (two senders with one source_id?); refusing the older; "
          "while cueing this faults (input_invalid)",
          (long long)e.x);
      break;
    case LogKind::Receiving: break;
  }
}

void Daemon::Impl::audit(const AuditRecord& r) {
  if (!audit_file) return;
  const std::time_t t = std::time_t(r.utime / 1000000);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char when[32];
  std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%S", &tm);
  std::fprintf(audit_file, "%s.%06lldZ tick=%lld from=%s id=%s command=%s(%d) result=%s state=%s->%s\n", when,
               (long long)(r.utime % 1000000), (long long)r.tick, ipv4_text(r.sender).c_str(), hex(r.id).c_str(),
               command_name(r.command), r.command, result_name(r.result), to_string(BaseState(r.before)),
               to_string(BaseState(r.after)));
}

void Daemon::Impl::publish_loop() {
  std::vector<std::uint8_t> abuf(std::size_t(actuator_command_t{}.getEncodedSize())),
      sbuf(std::size_t(platform_status_t{}.getEncodedSize()));
  std::int64_t audit_dropped_seen = 0;
  // systemd (Type=notify): READY, STATUS, STOPPING and the watchdog fed from the loop's tick
  // count, here and never in the real-time thread.
  ServiceNotifier notifier;
  for (;;) {
    const bool done = rt_done.load(std::memory_order_acquire);
    if (notifier.enabled()) {
      const BaseState st = BaseState(state_obs.load(std::memory_order_relaxed));
      notifier.update(mono_now(), ticks_obs.load(std::memory_order_relaxed), int(st), to_string(st),
                      stop.load(std::memory_order_relaxed) || done);
    }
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
      if (publisher_stall > 0.0) {  // tests only: a publisher that cannot keep up
        // On the loop's clock (its ticks), not the wall's: on a loaded host the loop runs
        // fewer ticks a second, and the stall must still outlast the queue. The wall cap
        // keeps a stopped loop from holding the publisher for ever.
        const long until_tick = ticks_obs.load(std::memory_order_relaxed) + long(publisher_stall / ec.dt);
        const double wall_cap = mono_now() + 20.0 * publisher_stall;
        while (ticks_obs.load(std::memory_order_relaxed) < until_tick && mono_now() < wall_cap && !stop.load(std::memory_order_relaxed))
          std::this_thread::sleep_for(std::chrono::milliseconds(5));
        publisher_stall = 0.0;
      }
      if (sm_msg.shutting_down)
        log("%s; final status published after %lld ticks (%lld deadlines missed, wake-up p99 %.0f us, compute p99 %.0f us)",
            sm_msg.state == platform_status_t::STARTING ? "nothing was commanded" : "parked", (long long)sm_msg.tick,
            (long long)sm_msg.deadline_misses, sm_msg.wake_latency_p99_us, sm_msg.compute_p99_us);
    }
    AuditRecord ar;
    bool audited = false;
    while (audits.pop(ar)) {
      any = audited = true;
      audit(ar);
    }
    const std::int64_t ad = audit_dropped.load(std::memory_order_relaxed);
    if (audit_file && ad != audit_dropped_seen) {
      std::fprintf(audit_file, "# %lld commands not written: the audit queue was full\n", (long long)(ad - audit_dropped_seen));
      audit_dropped_seen = ad;
      audited = true;
    }
    if (audited && audit_file) std::fflush(audit_file);
    LogEvent e;
    while (logs.pop(e)) {
      any = true;
      print(e);
    }
    while (rx_logs.pop(e)) {
      any = true;
      print(e);
    }
    if (done && actuators.empty() && statuses.empty() && logs.empty() && audits.empty()) break;
    if (!any) std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  // The last window's suppressed lines.
  if (log_window_suppressed > 0) log("%lld log lines suppressed (rate limit)", (long long)log_window_suppressed);
}

}  // namespace motioncue
