#pragma once
/// \file
/// systemd's service notification (Type=notify, WatchdogSec; docs/daemon.md, "Running under
/// systemd"), used by the daemon's publisher thread only: never by the real-time thread.

#include <cstdint>

namespace motioncue {

/// The watchdog's rule, apart from the socket so that it can be tested: ping at most every
/// half watchdog interval, and only if the real-time loop's tick count advanced since the
/// last ping (a stalled loop is left to systemd, which kills and restarts the daemon).
class WatchdogFeeder {
 public:
  /// interval_s: systemd's WatchdogSec (0: no watchdog, never pings).
  explicit WatchdogFeeder(double interval_s) noexcept : interval_s_(interval_s) {}
  /// now_s: a monotonic clock; ticks: the loop's tick count. True: send WATCHDOG=1 now.
  bool should_ping(double now_s, std::int64_t ticks) noexcept;
  double interval_s() const noexcept { return interval_s_; }

 private:
  double interval_s_;
  double last_ping_s_ = -1e300;
  std::int64_t last_ticks_ = -1;
};

/// READY=1, STATUS=..., WATCHDOG=1 and STOPPING=1 through libsystemd's sd_notify when
/// $NOTIFY_SOCKET is set (under systemd with Type=notify); does nothing otherwise.
class ServiceNotifier {
 public:
  ServiceNotifier() noexcept;
  bool enabled() const noexcept { return enabled_; }
  double watchdog_interval_s() const noexcept { return feeder_.interval_s(); }
  /// Called by the publisher thread on every pass: READY=1 once the loop has ticked, the
  /// state as STATUS= when it changes, WATCHDOG=1 by the feeder's rule, STOPPING=1 once a
  /// stop is requested.
  void update(double now_s, std::int64_t ticks, int state, const char* state_name, bool stopping) noexcept;

 private:
  bool enabled_ = false;
  bool ready_sent_ = false;
  bool stopping_sent_ = false;
  int last_state_ = -1;
  WatchdogFeeder feeder_{0.0};
};

}  // namespace motioncue
