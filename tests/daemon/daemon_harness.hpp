#pragma once
// An in-process motioncued over memq:// with a test client on the same LCM handle: the
// client publishes vehicle states and commands and records every actuator command and
// status the daemon publishes. Timing-dependent tests assert behaviour, never rates.

#include <lcm/lcm.h>

#include <atomic>
#include <cstdlib>
#include <chrono>
#include <functional>
#include <mutex>
#include <optional>
#include <type_traits>
#include <thread>
#include <vector>

#include "motioncue/actuator_command_t.hpp"
#include "motioncue/actuator_feedback_t.hpp"
#include "motioncue/daemon/message_auth.hpp"
#include "motioncue/daemon/daemon.hpp"
#include "motioncue/daemon/daemon_config.hpp"
#include "motioncue/engine_command_t.hpp"
#include "motioncue/platform_status_t.hpp"
#include "motioncue/vehicle_state_t.hpp"
#include "support/test_support.hpp"

namespace motioncue::test {

/// How a harness starts the daemon.
struct HarnessOptions {
  bool plant = true;
  /// The harness plays the motion base: it publishes the actual lengths (the park position
  /// unless `base_lengths` is set) at 100 Hz from the start, so the daemon (startup
  /// "feedback") parks at once and is PARKED.
  bool base_feedback = true;
  std::optional<LegVector> base_lengths;
  Startup startup = Startup::Feedback;
  std::string auth_key;                 ///< raw key bytes (empty: no authentication)
  std::string audit_log;
  std::FILE* log = nullptr;             ///< the daemon's log lines (null: quiet unless MOTIONCUE_DAEMON_LOG)
  double publisher_stall = 0.0;
  std::function<void(DaemonParams&)> edit;
};

class DaemonHarness {
 public:
  explicit DaemonHarness(bool plant = true) : DaemonHarness([&] { HarnessOptions o; o.plant = plant; return o; }()) {}
  explicit DaemonHarness(const HarnessOptions& opt) : client_auth(opt.auth_key) {
    const DaemonConfig dc = load_daemon_config(config_dir() / "motioncue.toml");
    ec = dc.engine;
    ec.plant_enabled = opt.plant;
    dp = dc.daemon;
    dp.lcm_url = "memq://";
    dp.engage_time = 1.0;
    dp.park_time = 2.0;
    dp.input_fade_after = 0.1;
    dp.input_fade_time = 0.3;
    dp.input_park_after = 0.6;
    // Shared CI machines are loaded: the scheduler can keep this (not real-time) daemon off
    // the CPU for tens of milliseconds, and a deadline-miss fault would then park it in the
    // middle of a test about something else. The tests assert the safe outcome (states,
    // limits, continuity), never timing; the deadline-miss fault has its own test over UDP
    // (udp_integration.sh, run 2). The timing seen is printed when the harness ends.
    dp.deadline_misses_to_fault = 1000000;
    dp.startup = opt.startup;
    dp.auth_key = opt.auth_key;
    dp.auth_key_file = opt.auth_key.empty() ? "" : "(test)";
    dp.audit_log = opt.audit_log;
    if (opt.edit) opt.edit(dp);
    daemon = std::make_unique<Daemon>(ec, dp);
    lcm_subscribe(daemon->lcm(), dp.actuator_channel.c_str(), &DaemonHarness::on_actuator, this);
    lcm_subscribe(daemon->lcm(), dp.status_channel.c_str(), &DaemonHarness::on_status, this);
    runner = std::thread([this, opt] {
      DaemonRunOptions o;
      o.quiet = opt.log == nullptr && std::getenv("MOTIONCUE_DAEMON_LOG") == nullptr;
      o.log = opt.log;
      o.realtime = false;
      o.test_publisher_stall = opt.publisher_stall;
      exit_code = daemon->run(o);
      finished = true;
    });
    if (opt.base_feedback) {
      LegVector L = opt.base_lengths.value_or(LegVector::Constant(dp.park_length));
      start_base(L);
    }
  }
  ~DaemonHarness() {
    stop_base();
    stop_feeding();
    daemon->request_stop();
    if (runner.joinable()) runner.join();
    const DaemonTiming t = daemon->timing();
    std::printf("daemon harness: %ld ticks, %lld deadlines missed, wake-up p99 %.0f us, compute p99 %.0f us\n", t.ticks,
                (long long)t.deadline_misses, t.wake.percentile(0.99), t.compute.percentile(0.99));
  }

  // ---- the client ----
  /// Publishes `m`; vehicle states and commands signed with the harness's key (if any).
  template <class Msg>
  void publish(const std::string& channel, const Msg& m, bool sign = true) {
    std::vector<std::uint8_t> buf(std::size_t(m.getEncodedSize()));
    m.encode(buf.data(), 0, int(buf.size()));
    if (sign && (std::is_same_v<Msg, vehicle_state_t> || std::is_same_v<Msg, engine_command_t>)) {
      std::lock_guard<std::mutex> g(auth_mutex);
      client_auth.sign(channel.c_str(), buf.data(), buf.size());
    }
    lcm_publish(daemon->lcm(), channel.c_str(), buf.data(), unsigned(buf.size()));
  }
  /// The motion base: publishes `lengths` as the actual ones at 100 Hz until stop_base().
  void start_base(const LegVector& lengths) {
    stop_base();
    base_running = true;
    base = std::thread([this, lengths] {
      actuator_feedback_t f{};
      f.valid = actuator_feedback_t::LENGTH_VALID;
      for (int i = 0; i < 6; ++i) f.length_m[i] = lengths[i];
      while (base_running) {
        ++f.seq;
        publish(dp.feedback_channel, f);
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    });
  }
  void stop_base() {
    base_running = false;
    if (base.joinable()) base.join();
  }
  void publish_raw(const std::string& channel, const std::vector<std::uint8_t>& bytes) {
    lcm_publish(daemon->lcm(), channel.c_str(), bytes.data(), unsigned(bytes.size()));
  }
  /// Sends an operator command; returns its command_id.
  std::int64_t command(std::int32_t c, bool sign = true) {
    engine_command_t m{};
    m.command = c;
    m.command_id = next_command_id++;
    m.session_id = 77;
    m.seq = m.command_id;
    m.utime = std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
    publish(dp.command_channel, m, sign);
    return m.command_id;
  }
  /// Waits for the acknowledgement of command `id`; returns its result (-1: none in time).
  int wait_ack(std::int64_t id, double timeout = 5.0) {
    int result = -1;
    wait_status([&](const platform_status_t& s) {
      if (s.last_command_id == id) result = s.last_command_result;
      return s.last_command_id == id;
    }, timeout);
    return result;
  }
  /// A vehicle state; `t` seconds on the sender's clock.
  static vehicle_state_t sample(std::int64_t seq, double t, double ax = 0.0, double ay = 0.0, double wz = 0.0) {
    vehicle_state_t v{};
    v.utime = std::int64_t(t * 1e6);
    v.seq = seq;
    v.source_id = 7;
    v.session_id = 1001;
    v.accel_mps2[0] = ax;
    v.accel_mps2[1] = ay;
    v.angular_velocity_radps[2] = wz;
    v.speed_mps = 20.0;
    return v;
  }
  /// Publishes `make(seq, t)` at 100 Hz from a thread until stop_feeding().
  void feed(std::function<vehicle_state_t(std::int64_t, double)> make) {
    stop_feeding();
    feeding = true;
    feeder = std::thread([this, make] {
      const auto t0 = std::chrono::steady_clock::now();
      for (std::int64_t i = 0; feeding; ++i) {
        publish(dp.vehicle_channel, make(next_seq++, 0.01 * double(i)));
        std::this_thread::sleep_until(t0 + std::chrono::milliseconds(10 * (i + 1)));
      }
    });
  }
  void stop_feeding() {
    feeding = false;
    if (feeder.joinable()) feeder.join();
  }
  /// Waits until `pred` holds for a status received since the call (or the last one before
  /// it): every status is looked at, so a short-lived state is not missed when this thread
  /// is slow to run. `timeout` (s) is on the loop's clock as well as the wall's: the wait
  /// gives up only when `timeout * kLoadAllowance` s of wall have passed *and* the loop has
  /// run `timeout / dt` ticks since the call. On a loaded machine the loop skips deadlines
  /// and runs fewer ticks a second (CI saw 8 647 ticks in 15 s), so what takes the daemon
  /// 3 s of its own time can take 6 s of wall; a test must not fail for that. A loop that
  /// stopped ticking is given up on after kHardCap times the wall allowance.
  static constexpr double kLoadAllowance = 3.0, kHardCap = 10.0;
  bool wait_status(const std::function<bool(const platform_status_t&)>& pred, double timeout = 10.0) {
    return wait_for(statuses, pred, timeout);
  }
  /// Waits, like wait_status(), until `pred` holds for an actuator command received since the call.
  bool wait_command(const std::function<bool(const actuator_command_t&)>& pred, double timeout = 10.0) {
    return wait_for(actuators, pred, timeout);
  }
  template <class Message>
  bool wait_for(const std::vector<Message>& received, const std::function<bool(const Message&)>& pred, double timeout) {
    const auto start = std::chrono::steady_clock::now();
    const auto wall = start + std::chrono::duration<double>(timeout * kLoadAllowance);
    const auto hard = start + std::chrono::duration<double>(timeout * kLoadAllowance * kHardCap);
    const long ticks_needed = long(timeout / ec.dt);
    const long tick0 = daemon ? daemon->ticks() : 0;
    std::size_t next = 0;
    {
      std::lock_guard<std::mutex> g(mutex);
      next = received.empty() ? 0 : received.size() - 1;
    }
    for (;;) {
      {
        std::lock_guard<std::mutex> g(mutex);
        for (; next < received.size(); ++next)
          if (pred(received[next])) return true;
      }
      const auto now = std::chrono::steady_clock::now();
      const bool loop_had_its_time = !daemon || daemon->ticks() - tick0 >= ticks_needed;
      if (now >= hard || (now >= wall && loop_had_its_time)) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  bool wait_state(BaseState s, double timeout = 10.0) {
    return wait_status([s](const platform_status_t& m) { return m.state == std::int8_t(s); }, timeout);
  }
  /// The last status's counters, for failure messages.
  std::string describe() {
    const platform_status_t s = last_status();
    char b[256];
    std::snprintf(b, sizeof b,
                  "state %d faults %d accepted %lld rejected %lld out_of_order %lld foreign %lld decode_errors %lld "
                  "resets %lld commands_rejected %lld gain %.2f",
                  int(s.state), int(s.faults), (long long)s.inputs_accepted, (long long)s.inputs_rejected,
                  (long long)s.inputs_out_of_order, (long long)s.inputs_foreign, (long long)s.decode_errors,
                  (long long)s.vehicle_resets, (long long)s.commands_rejected, s.cue_gain);
    return b;
  }
  platform_status_t last_status() {
    std::lock_guard<std::mutex> g(mutex);
    return statuses.empty() ? platform_status_t{} : statuses.back();
  }
  std::vector<actuator_command_t> commands() {
    std::lock_guard<std::mutex> g(mutex);
    return actuators;
  }
  /// Every recorded command within the limits and continuous, ticks without gaps.
  void check_commands() {
    const auto cmds = commands();
    REQUIRE(cmds.size() > 10);
    const auto& lim = daemon_limits();
    for (std::size_t i = 0; i < cmds.size(); ++i) {
      const auto& c = cmds[i];
      for (int k = 0; k < 6; ++k) {
        REQUIRE(std::isfinite(c.length_m[k]));
        REQUIRE(std::isfinite(c.force_N[k]));
        REQUIRE(c.length_m[k] >= lim.leg_length_min + ec.guard.stroke_margin - 1e-12);
        REQUIRE(c.length_m[k] <= lim.leg_length_max - ec.guard.stroke_margin + 1e-12);
        REQUIRE(std::abs(c.velocity_mps[k]) <= lim.leg_velocity_max * (1 + 1e-12));
      }
      if (i > 0) {
        REQUIRE(c.tick == cmds[i - 1].tick + 1);  // no gaps
        for (int k = 0; k < 6; ++k)
          REQUIRE(std::abs(c.velocity_mps[k] - cmds[i - 1].velocity_mps[k]) <= lim.leg_acceleration_max * ec.dt * (1 + 1e-9));
      }
    }
  }
  const PlatformLimits& daemon_limits() const { return ec.platform.limits; }

  EngineConfig ec;
  DaemonParams dp;
  std::unique_ptr<Daemon> daemon;
  std::atomic<int> exit_code{-1};
  std::atomic<bool> finished{false};

 private:
  static void on_actuator(const lcm_recv_buf_t* r, const char*, void* u) {
    auto* h = static_cast<DaemonHarness*>(u);
    actuator_command_t m{};
    if (m.decode(r->data, 0, int(r->data_size)) < 0) return;
    std::lock_guard<std::mutex> g(h->mutex);
    h->actuators.push_back(m);
  }
  static void on_status(const lcm_recv_buf_t* r, const char*, void* u) {
    auto* h = static_cast<DaemonHarness*>(u);
    platform_status_t m{};
    if (m.decode(r->data, 0, int(r->data_size)) < 0) return;
    std::lock_guard<std::mutex> g(h->mutex);
    h->statuses.push_back(m);
  }
  MessageAuth client_auth;
  std::mutex auth_mutex;
  std::thread runner, feeder, base;
  std::atomic<bool> feeding{false}, base_running{false};
  std::atomic<std::int64_t> next_command_id{1};
  std::atomic<std::int64_t> next_seq{0};
  std::mutex mutex;
  std::vector<actuator_command_t> actuators;
  std::vector<platform_status_t> statuses;
};

}  // namespace motioncue::test
