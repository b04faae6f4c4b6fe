#pragma once
/// \file
/// motioncued's runtime: the engine at 1 kHz beside a driving simulator, over LCM.
///  - receive thread: its own socket for udpm:// (bound to the group, filtered by interface,
///    destination and sender; LCM fragments and non-LCM datagrams dropped unread), LCM's
///    handle loop for memq://; decodes, authenticates and checks vehicle states (finite,
///    sane magnitudes, one source, sessions and sequences), operator commands and the
///    actual leg lengths; hands the newest accepted sample to the loop through a lock-free
///    mailbox, commands through a queue;
///  - real-time thread: wakes on absolute CLOCK_MONOTONIC deadlines (clock_nanosleep),
///    runs the motion-base state machine and one engine tick, hands the actuator command
///    and (at status_rate) a status snapshot to the publisher through lock-free queues. It
///    never allocates, locks, logs or calls into LCM; it asks for SCHED_FIFO and mlockall;
///  - publisher thread: encodes into its own buffers, publishes, and writes the log lines
///    the loop queued (stderr).
/// docs/daemon.md describes the states, the watchdog, input checks and late ticks.

#include <cstdio>
#include <memory>

#include "motioncue/daemon/daemon_params.hpp"
#include "motioncue/daemon/latency_histogram.hpp"
#include "motioncue/daemon/motion_base_state_machine.hpp"
#include "motioncue/engine/engine_params.hpp"

typedef struct _lcm_t lcm_t;  // LCM's handle (lcm/lcm.h)

namespace motioncue {

/// The loop's timing over a run (µs), readable after run() returns.
struct DaemonTiming {
  LatencyHistogram wake;        ///< wake-up latency: woke − deadline
  LatencyHistogram compute;     ///< the tick's work
  LatencyHistogram input_to_command;  ///< sample receipt → command handed to the publisher
  std::int64_t deadline_misses = 0;
  long ticks = 0;
};

struct DaemonRunOptions {
  double duration = 0.0;      ///< s; > 0: request a stop after this long (tests, latency runs)
  bool quiet = false;         ///< no log lines
  bool realtime = true;       ///< ask for SCHED_FIFO and mlockall (DaemonParams::realtime_priority)
  std::FILE* log = nullptr;   ///< where the log lines go (null: stderr)
  double test_publisher_stall = 0.0;  ///< s of the loop's ticks; tests only: the publisher stops this long once, after its first status
};

class Daemon {
 public:
  /// Validates, builds the engine and opens LCM (throws ConfigError or std::runtime_error
  /// with what to fix, e.g. a missing multicast route).
  Daemon(const EngineParams& engine, const DaemonParams& params);
  ~Daemon();
  Daemon(const Daemon&) = delete;
  Daemon& operator=(const Daemon&) = delete;

  /// Runs until a stop is requested and the platform is parked; publishes a final status.
  /// Returns the process exit code (0 after an orderly park).
  int run(const DaemonRunOptions& options = {});
  /// Requests an orderly stop (park, final status, exit). Async-signal-safe.
  void request_stop() noexcept;

  /// Observations for tests (relaxed atomics, any thread).
  BaseState state() const noexcept;
  long ticks() const noexcept;
  /// After run(): the loop's timing.
  DaemonTiming timing() const;
  /// "0.1.0 <git describe>" of this build (also in platform_status_t.software_version).
  static const char* version() noexcept;
  /// The daemon's LCM handle: with memq:// an in-process client must publish and subscribe
  /// on it (subscribe before run(); the receive thread dispatches).
  lcm_t* lcm() const noexcept;

  /// The implementation (src/daemon/daemon_impl.hpp, not installed): only named here, for
  /// the library's own files and the fuzz harness of the receive path (tests/fuzz).
  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace motioncue
