#pragma once
// Private: the daemon's state, shared by its three threads (one .cpp each:
// receive_thread.cpp, realtime_thread.cpp, publish_thread.cpp) and daemon.cpp (the API).

#include "motioncue/daemon/daemon.hpp"

#include <lcm/lcm.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <atomic>
#include <cerrno>
#include <cstdarg>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <thread>
#include <type_traits>
#include <vector>

#include "motioncue/actuator_command_t.hpp"
#include "motioncue/daemon/input_conditioner.hpp"
#include "motioncue/daemon/latency_histogram.hpp"
#include "motioncue/daemon/lockfree.hpp"
#include "motioncue/daemon/motion_core.hpp"
#include "motioncue/engine_command_t.hpp"
#include "motioncue/platform_status_t.hpp"
#include "motioncue/vehicle_state_t.hpp"

namespace motioncue {

namespace daemon_detail {

inline double mono_now() noexcept {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}
inline std::int64_t wall_utime() noexcept {
  timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return std::int64_t(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}
inline void add_ns(timespec& t, long ns) noexcept {
  t.tv_nsec += ns;
  while (t.tv_nsec >= 1000000000L) {
    t.tv_nsec -= 1000000000L;
    ++t.tv_sec;
  }
}
inline double seconds(const timespec& t) noexcept { return double(t.tv_sec) + 1e-9 * double(t.tv_nsec); }

// What the loop hands to the publisher: the LCM messages themselves (plain data: integers,
// doubles and fixed arrays, so copying one into a queue slot allocates nothing).
static_assert(std::is_trivially_copyable_v<actuator_command_t>);
static_assert(std::is_trivially_copyable_v<platform_status_t>);

enum class LogKind : std::uint8_t { RtSetup, State, Fault, CommandAccepted, CommandRejected, DeadlineMisses, QueueFull };
struct LogEvent {
  LogKind kind;
  std::int64_t tick;
  std::int32_t a, b;
};

inline const char* command_name(std::int32_t c) {
  switch (c) {
    case 1: return "ENGAGE";
    case 2: return "PARK";
    case 3: return "RESET";
  }
  return "unknown";
}

inline std::string fault_names(std::int32_t f) {
  std::string s;
  const std::pair<std::int32_t, const char*> names[] = {{kFaultInputTimeout, "input_timeout"},
                                                         {kFaultDeadlineMisses, "deadline_misses"},
                                                         {kFaultEngine, "engine"},
                                                         {kFaultPlant, "plant"},
                                                         {kFaultInputInvalid, "input_invalid"}};
  for (const auto& [bit, name] : names)
    if (f & bit) s += (s.empty() ? "" : ",") + std::string(name);
  return s.empty() ? "none" : s;
}

}  // namespace daemon_detail

using namespace daemon_detail;

struct Daemon::Impl {
  Impl(const EngineParams& e, const DaemonParams& d)
      : ec(e), dp(d), core(e, d), cond(d.input_fade_after, d.input_fade_time, e.dt) {
    lcm = lcm_create(d.lcm_url.c_str());
    if (!lcm) {
      std::string advice;
      if (d.lcm_url.rfind("udpm://", 0) == 0)
        advice = "; for multicast on this host only, the loopback needs a route: ip route add 224.0.0.0/4 dev lo";
      throw std::runtime_error("cannot open LCM at \"" + d.lcm_url + "\"" + advice);
    }
    lcm_subscribe(lcm, d.vehicle_channel.c_str(), &Impl::on_vehicle, this);
    lcm_subscribe(lcm, d.command_channel.c_str(), &Impl::on_command, this);
  }
  ~Impl() {
    if (lcm) lcm_destroy(lcm);
  }

  // ---- receive thread --------------------------------------------------------------
  static void on_vehicle(const lcm_recv_buf_t* rbuf, const char*, void* user);
  static void on_command(const lcm_recv_buf_t* rbuf, const char*, void* user);
  void handle_vehicle(const lcm_recv_buf_t* rbuf);
  void receive_loop();

  // ---- publisher thread --------------------------------------------------------------
  void log(const char* fmt, ...) __attribute__((format(printf, 2, 3)));
  void print(const LogEvent& e);
  void publish_loop();

  // ---- real-time thread --------------------------------------------------------------
  void post(LogKind k, std::int32_t a = 0, std::int32_t b = 0) noexcept { logs.push(LogEvent{k, tick, a, b}); }

  void fill_status(platform_status_t& s, bool final) noexcept;

  void realtime_setup(bool realtime) noexcept;

  void realtime_loop(bool realtime) noexcept;

  EngineParams ec;
  DaemonParams dp;
  lcm_t* lcm = nullptr;
  MotionCore core;
  MotionBaseStateMachine sm;
  InputConditioner cond;
  bool quiet = false;
  LatestValue<ReceivedSample> mailbox;
  SpscQueue<std::int32_t, 64> commands;
  SpscQueue<actuator_command_t, 4096> actuators;
  SpscQueue<platform_status_t, 64> statuses;
  SpscQueue<LogEvent, 256> logs;
  std::atomic<bool> stop{false}, rt_done{false}, stop_receiving{false};
  std::atomic<std::int8_t> state_obs{0};
  std::atomic<long> ticks_obs{0};
  std::atomic<std::int64_t> accepted{0}, rejected{0}, out_of_order{0}, foreign{0}, decode_errors{0}, resets_seen{0},
      command_drops{0};
  // receive thread only
  bool source_locked = false;
  std::int64_t source = 0, last_seq = -1;
  std::int32_t last_reset = 0;
  double last_accept = 0.0;
  // real-time thread only
  long tick = 0;
  LatencyHistogram wake, compute, in2out;
  std::int64_t deadline_misses = 0, queue_drops = 0;
};

}  // namespace motioncue
