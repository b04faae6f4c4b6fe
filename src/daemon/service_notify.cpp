// systemd's notification protocol through libsystemd (sd_notify, sd_watchdog_enabled).
#include "motioncue/daemon/service_notify.hpp"

#include <systemd/sd-daemon.h>

#include <cstdio>
#include <cstdlib>

namespace motioncue {

bool WatchdogFeeder::should_ping(double now_s, std::int64_t ticks) noexcept {
  if (!(interval_s_ > 0.0)) return false;
  if (now_s - last_ping_s_ < 0.5 * interval_s_) return false;
  if (ticks <= last_ticks_) return false;  // the loop has not ticked since the last ping
  last_ping_s_ = now_s;
  last_ticks_ = ticks;
  return true;
}

ServiceNotifier::ServiceNotifier() noexcept {
  const char* socket = std::getenv("NOTIFY_SOCKET");
  enabled_ = socket && *socket;
  std::uint64_t usec = 0;
  if (enabled_ && sd_watchdog_enabled(0, &usec) > 0) feeder_ = WatchdogFeeder(double(usec) * 1e-6);
}

void ServiceNotifier::update(double now_s, std::int64_t ticks, int state, const char* state_name, bool stopping) noexcept {
  if (!enabled_) return;
  if (!ready_sent_ && ticks > 0) {
    sd_notify(0, "READY=1\nSTATUS=real-time loop running");
    ready_sent_ = true;
  }
  if (ready_sent_ && state != last_state_) {
    char status[64];
    std::snprintf(status, sizeof status, "STATUS=%s", state_name);
    sd_notify(0, status);
    last_state_ = state;
  }
  if (stopping && !stopping_sent_) {
    sd_notify(0, "STOPPING=1\nSTATUS=parking, then exiting");
    stopping_sent_ = true;
  }
  // The watchdog only once READY is out: nothing before the loop runs.
  if (ready_sent_ && feeder_.should_ping(now_s, ticks)) sd_notify(0, "WATCHDOG=1");
}

}  // namespace motioncue
