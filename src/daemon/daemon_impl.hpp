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
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "motioncue/actuator_command_t.hpp"
#include "motioncue/actuator_feedback_t.hpp"
#include "motioncue/daemon/input_conditioner.hpp"
#include "motioncue/daemon/input_gate.hpp"
#include "motioncue/daemon/latency_histogram.hpp"
#include "motioncue/daemon/lockfree.hpp"
#include "motioncue/daemon/message_auth.hpp"
#include "motioncue/daemon/motion_core.hpp"
#include "motioncue/engine_command_t.hpp"
#include "motioncue/platform_status_t.hpp"
#include "motioncue/vehicle_state_t.hpp"
#include "udp_receiver.hpp"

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

enum class LogKind : std::uint8_t {
  RtSetup, State, Fault, CommandAccepted, CommandRejected, DeadlineMisses, QueueFull,
  // from the receive thread
  SessionRestart, SeqRelock, NewSource, SessionConflict, Receiving,
};
struct LogEvent {
  LogKind kind;
  std::int64_t tick;
  std::int32_t a, b;
  std::int64_t x = 0, y = 0;
};

/// An operator command on its way to the loop; `preresult` set when the receive thread
/// already rejected it (authentication, sender): the loop only acknowledges it.
struct CommandMsg {
  std::int64_t id = 0;
  std::int32_t command = 0;
  std::int8_t preresult = platform_status_t::COMMAND_NONE;
  std::uint32_t sender = 0;  // IPv4, host order; 0: in-process (memq://)
};
/// One line of the audit log.
struct AuditRecord {
  std::int64_t utime = 0, tick = 0, id = 0;
  std::int32_t command = 0;
  std::int8_t result = 0, before = 0, after = 0;
  std::uint32_t sender = 0;
};
/// The actual leg lengths, as the receive thread hands them over.
struct FeedbackSample {
  LegVector length = LegVector::Zero(), velocity = LegVector::Zero();
  bool has_velocity = false;
  double receive_time = 0.0;
};

inline const char* command_name(std::int32_t c) {
  switch (c) {
    case 1: return "ENGAGE";
    case 2: return "PARK";
    case 3: return "RESET";
  }
  return "unknown";
}
inline const char* result_name(std::int8_t r) {
  switch (r) {
    case platform_status_t::ACCEPTED: return "ACCEPTED";
    case platform_status_t::REJECTED_STATE: return "REJECTED_STATE";
    case platform_status_t::REJECTED_UNKNOWN: return "REJECTED_UNKNOWN";
    case platform_status_t::REJECTED_AUTH: return "REJECTED_AUTH";
    case platform_status_t::REJECTED_SOURCE: return "REJECTED_SOURCE";
  }
  return "NONE";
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

std::string ipv4_text(std::uint32_t host_order);

}  // namespace daemon_detail

using namespace daemon_detail;

struct Daemon::Impl {
  Impl(const EngineParams& e, const DaemonParams& d);
  ~Impl();

  // ---- receive thread --------------------------------------------------------------
  // The one handler of both paths (udpm: our socket; memq: LCM's callbacks).
  void dispatch(const char* channel, const std::uint8_t* data, std::size_t size, std::uint32_t sender, bool sender_allowed);
  void handle_vehicle(const std::uint8_t* data, std::size_t size, double now);
  void handle_command(const std::uint8_t* data, std::size_t size, std::uint32_t sender, bool sender_allowed);
  void handle_feedback(const std::uint8_t* data, std::size_t size, double now);
  void handle_datagram(const Datagram& d);
  void note_invalid(std::int64_t source, double now) noexcept;
  void rx_log(LogKind k, std::int32_t a = 0, std::int32_t b = 0, std::int64_t x = 0, std::int64_t y = 0) noexcept;
  static void on_lcm(const lcm_recv_buf_t* rbuf, const char* channel, void* user);
  void receive_loop();

  // ---- publisher thread --------------------------------------------------------------
  void log(const char* fmt, ...) __attribute__((format(printf, 2, 3)));
  bool log_allowed(LogKind k);
  void print(const LogEvent& e);
  void audit(const AuditRecord& r);
  void publish_loop();

  // ---- real-time thread --------------------------------------------------------------
  void post(LogKind k, std::int32_t a = 0, std::int32_t b = 0) noexcept { logs.push(LogEvent{k, tick, a, b}); }
  void fill_status(platform_status_t& s, bool final) noexcept;
  void realtime_setup(bool realtime) noexcept;
  void realtime_loop(bool realtime) noexcept;
  void take_commands(BaseConditions& c) noexcept;

  EngineParams ec;
  DaemonParams dp;
  lcm_t* lcm = nullptr;
  std::unique_ptr<UdpReceiver> udp;  // udpm://: our receive path; null for memq://
  std::uint32_t group = 0;           // its multicast group (host order)
  std::vector<Ipv4Network> allowed_senders;
  MessageAuth auth;
  MotionCore core;
  MotionBaseStateMachine sm;
  InputConditioner cond;
  bool quiet = false;
  std::FILE* log_out = stderr;
  double publisher_stall = 0.0;
  char version[32] = {};
  FILE* audit_file = nullptr;

  // Hand-offs.
  LatestValue<ReceivedSample> mailbox;
  LatestValue<FeedbackSample> feedback_box;
  SpscQueue<CommandMsg, 256> commands;
  SpscQueue<actuator_command_t, 4096> actuators;
  SpscQueue<platform_status_t, 64> statuses;
  SpscQueue<LogEvent, 256> logs;        // real-time thread → publisher
  SpscQueue<LogEvent, 256> rx_logs;     // receive thread → publisher
  SpscQueue<AuditRecord, 1024> audits;  // real-time thread → publisher
  std::atomic<bool> stop{false}, rt_done{false}, stop_receiving{false};
  std::atomic<std::int8_t> state_obs{std::int8_t(BaseState::Starting)};
  std::atomic<long> ticks_obs{0};
  // The source the loop cues while ENGAGING/ENGAGED (written by the real-time thread).
  std::atomic<bool> pinned{false};
  std::atomic<std::int64_t> pinned_source{0};

  // Counters (receive thread writes, the loop reads for the status).
  std::atomic<std::int64_t> accepted{0}, rejected{0}, out_of_order{0}, foreign{0}, source_not_allowed{0},
      unauthenticated{0}, stale_session{0}, session_restarts{0}, relocks{0}, resets_seen{0}, decode_errors{0},
      datagrams{0}, fragments{0}, non_lcm{0}, wrong_interface{0}, wrong_destination{0}, sender_not_allowed{0},
      other_channels{0}, kernel_drops{0}, commands_received{0}, commands_repeated{0}, commands_dropped{0},
      feedback_received{0}, feedback_rejected{0}, conflicts{0}, current_source{0}, current_session{0},
      log_suppressed{0}, audit_dropped{0};
  std::atomic<double> last_invalid{-1e9};  // monotonic time of the last invalid sample of the cued source

  // receive thread only
  InputGate gate;
  std::int32_t last_reset = 0;
  bool have_reset = false;
  std::array<std::int64_t, 64> recent_ids{};
  std::size_t recent_next = 0;
  std::uint64_t recent_count = 0;

  // real-time thread only
  long tick = 0;
  LatencyHistogram wake, compute, in2out;
  std::int64_t deadline_misses = 0, queue_drops = 0, pre_rejected = 0, last_conflicts = 0;
  std::int64_t last_command_id = 0;
  std::int32_t last_command = 0;
  std::int8_t last_result = platform_status_t::COMMAND_NONE;
  double feedback_time = -1e9, feedback_error = 0.0;
  FeedbackSample feedback;
  bool have_feedback = false;

  // publisher thread only
  double log_window_start = 0.0;
  int log_window_lines = 0;
  std::int64_t log_window_suppressed = 0;
};

}  // namespace motioncue
