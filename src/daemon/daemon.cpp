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

namespace {

double mono_now() noexcept {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}
std::int64_t wall_utime() noexcept {
  timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return std::int64_t(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}
void add_ns(timespec& t, long ns) noexcept {
  t.tv_nsec += ns;
  while (t.tv_nsec >= 1000000000L) {
    t.tv_nsec -= 1000000000L;
    ++t.tv_sec;
  }
}
double seconds(const timespec& t) noexcept { return double(t.tv_sec) + 1e-9 * double(t.tv_nsec); }

// What the loop hands to the publisher (plain data, no allocation).
struct ActuatorRecord {
  std::int64_t utime, tick, input_seq;
  std::int8_t state, plant_on;
  double gain;
  double length[6], velocity[6], force[6], actual[6], pressure[6];
};

struct StatusRecord {
  std::int64_t utime, tick;
  std::int8_t state, shutting_down;
  std::int32_t faults, engine_flags;
  double input_age, gain, pose_cmd[6], pose_act[6], stroke_margin;
  double wake_last, wake_max, wake_p99, compute_last, compute_max, compute_p99, in2out_p99;
  std::int64_t deadline_misses, accepted, rejected, out_of_order, foreign, decode_errors, resets, commands_rejected,
      guard_ticks;
};

enum class LogKind : std::uint8_t { RtSetup, State, Fault, CommandAccepted, CommandRejected, DeadlineMisses, QueueFull };
struct LogEvent {
  LogKind kind;
  std::int64_t tick;
  std::int32_t a, b;
};

const char* command_name(std::int32_t c) {
  switch (c) {
    case 1: return "ENGAGE";
    case 2: return "PARK";
    case 3: return "RESET";
  }
  return "unknown";
}

std::string fault_names(std::int32_t f) {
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

}  // namespace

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
  static void on_vehicle(const lcm_recv_buf_t* rbuf, const char*, void* user) {
    static_cast<Impl*>(user)->handle_vehicle(rbuf);
  }
  static void on_command(const lcm_recv_buf_t* rbuf, const char*, void* user) {
    Impl* d = static_cast<Impl*>(user);
    engine_command_t m{};
    if (m.decode(rbuf->data, 0, int(rbuf->data_size)) != int(rbuf->data_size)) {
      d->decode_errors.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    if (!d->commands.push(m.command)) d->command_drops.fetch_add(1, std::memory_order_relaxed);
  }
  void handle_vehicle(const lcm_recv_buf_t* rbuf) {
    const double now = mono_now();
    vehicle_state_t m{};
    if (m.decode(rbuf->data, 0, int(rbuf->data_size)) != int(rbuf->data_size)) {
      decode_errors.fetch_add(1, std::memory_order_relaxed);  // garbage, truncated or wrong fingerprint
      return;
    }
    // Sanity: finite and not absurd.
    bool ok = std::isfinite(m.roll_rad) && std::isfinite(m.pitch_rad) && std::isfinite(m.speed_mps) &&
              std::abs(m.roll_rad) < M_PI / 2 && std::abs(m.pitch_rad) < M_PI / 2 && std::abs(m.speed_mps) <= dp.max_speed;
    for (int k = 0; k < 3; ++k) {
      ok = ok && std::isfinite(m.accel_mps2[k]) && std::abs(m.accel_mps2[k]) <= dp.max_accel;
      ok = ok && std::isfinite(m.angular_velocity_radps[k]) && std::abs(m.angular_velocity_radps[k]) <= dp.max_angular_rate;
      if (m.has_angular_accel)
        ok = ok && std::isfinite(m.angular_accel_radps2[k]) && std::abs(m.angular_accel_radps2[k]) <= dp.max_angular_accel;
    }
    if (!ok) {
      rejected.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    // One source: lock onto the first; a second one is counted and ignored (unless the
    // first has been silent for input_park_after).
    if (!source_locked || (m.source_id != source && now - last_accept > dp.input_park_after)) {
      source_locked = true;
      source = m.source_id;
      last_seq = m.seq - 1;
      last_reset = m.reset_count;
    } else if (m.source_id != source) {
      foreign.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    // Order: seq must increase (a vehicle reset may restart it).
    if (m.reset_count != last_reset) {
      resets_seen.fetch_add(1, std::memory_order_relaxed);
    } else if (m.seq <= last_seq) {
      out_of_order.fetch_add(1, std::memory_order_relaxed);  // backwards or duplicate
      return;
    }
    last_seq = m.seq;
    last_reset = m.reset_count;
    last_accept = now;
    ReceivedSample s;
    s.state.time = 1e-6 * double(m.utime);
    for (int k = 0; k < 3; ++k) {
      s.state.a_IVo_V[k] = m.accel_mps2[k];
      s.state.w_IV_V[k] = m.angular_velocity_radps[k];
      s.state.dw_IV_V[k] = m.has_angular_accel ? m.angular_accel_radps2[k] : 0.0;
    }
    s.state.has_angular_acceleration = m.has_angular_accel != 0;
    s.state.roll = m.roll_rad;
    s.state.pitch = m.pitch_rad;
    s.state.speed = m.speed_mps;
    s.seq = m.seq;
    s.reset_count = m.reset_count;
    s.receive_time = now;
    mailbox.write(s);
    accepted.fetch_add(1, std::memory_order_relaxed);
  }
  void receive_loop() {
    while (!stop_receiving.load(std::memory_order_acquire)) lcm_handle_timeout(lcm, 20);
    // Deliver what is still queued (with memq:// the final status reaches in-process
    // subscribers only through this thread), for at most 50 ms: a client may keep publishing.
    const double until = mono_now() + 0.05;
    while (mono_now() < until && lcm_handle_timeout(lcm, 10) > 0) {
    }
  }

  // ---- publisher thread --------------------------------------------------------------
  void log(const char* fmt, ...) __attribute__((format(printf, 2, 3))) {
    if (quiet) return;
    va_list ap;
    va_start(ap, fmt);
    std::fputs("motioncued: ", stderr);
    std::vfprintf(stderr, fmt, ap);
    std::fputc('\n', stderr);
    va_end(ap);
  }
  void print(const LogEvent& e) {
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
  void publish_loop() {
    actuator_command_t am{};
    platform_status_t sm_msg{};
    std::vector<std::uint8_t> abuf(std::size_t(am.getEncodedSize())), sbuf(std::size_t(sm_msg.getEncodedSize()));
    for (;;) {
      const bool done = rt_done.load(std::memory_order_acquire);
      bool any = false;
      ActuatorRecord r;
      while (actuators.pop(r)) {
        any = true;
        am.utime = r.utime;
        am.tick = r.tick;
        am.input_seq = r.input_seq;
        am.state = r.state;
        am.cue_gain = r.gain;
        am.plant_on = r.plant_on;
        for (int i = 0; i < 6; ++i) {
          am.length_m[i] = r.length[i];
          am.velocity_mps[i] = r.velocity[i];
          am.force_N[i] = r.force[i];
          am.actual_length_m[i] = r.actual[i];
          am.load_pressure_Pa[i] = r.pressure[i];
        }
        const int n = am.encode(abuf.data(), 0, int(abuf.size()));
        if (n > 0) lcm_publish(lcm, dp.actuator_channel.c_str(), abuf.data(), unsigned(n));
      }
      StatusRecord s;
      while (statuses.pop(s)) {
        any = true;
        sm_msg.utime = s.utime;
        sm_msg.tick = s.tick;
        sm_msg.state = s.state;
        sm_msg.faults = s.faults;
        sm_msg.engine_flags = s.engine_flags;
        sm_msg.input_age_s = s.input_age;
        sm_msg.cue_gain = s.gain;
        for (int k = 0; k < 6; ++k) {
          sm_msg.pose_cmd[k] = s.pose_cmd[k];
          sm_msg.pose_act[k] = s.pose_act[k];
        }
        sm_msg.stroke_margin_m = s.stroke_margin;
        sm_msg.wake_latency_last_us = s.wake_last;
        sm_msg.wake_latency_max_us = s.wake_max;
        sm_msg.wake_latency_p99_us = s.wake_p99;
        sm_msg.compute_last_us = s.compute_last;
        sm_msg.compute_max_us = s.compute_max;
        sm_msg.compute_p99_us = s.compute_p99;
        sm_msg.input_to_command_p99_us = s.in2out_p99;
        sm_msg.deadline_misses = s.deadline_misses;
        sm_msg.inputs_accepted = s.accepted;
        sm_msg.inputs_rejected = s.rejected;
        sm_msg.inputs_out_of_order = s.out_of_order;
        sm_msg.inputs_foreign = s.foreign;
        sm_msg.decode_errors = s.decode_errors;
        sm_msg.vehicle_resets = s.resets;
        sm_msg.commands_rejected = s.commands_rejected;
        sm_msg.guard_active_ticks = s.guard_ticks;
        sm_msg.shutting_down = s.shutting_down;
        const int n = sm_msg.encode(sbuf.data(), 0, int(sbuf.size()));
        if (n > 0) lcm_publish(lcm, dp.status_channel.c_str(), sbuf.data(), unsigned(n));
        if (s.shutting_down)
          log("parked; final status published after %lld ticks (%lld deadlines missed, wake-up p99 %.0f us, compute p99 %.0f us)",
              (long long)s.tick, (long long)s.deadline_misses, s.wake_p99, s.compute_p99);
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

  // ---- real-time thread --------------------------------------------------------------
  void post(LogKind k, std::int32_t a = 0, std::int32_t b = 0) noexcept { logs.push(LogEvent{k, tick, a, b}); }

  void fill_status(StatusRecord& s, bool final) noexcept {
    const EngineOutput& o = core.engine().output();
    s.utime = wall_utime();
    s.tick = tick;
    s.state = std::int8_t(sm.state());
    s.shutting_down = final ? 1 : 0;
    s.faults = sm.faults();
    s.engine_flags = std::int32_t(o.status.flags);
    s.input_age = std::min(cond.age(), 1e9);
    s.gain = cond.gain();
    const Vector6 qc = o.command.pose.xyzrpy(), qa = o.actual.pose.xyzrpy();
    for (int k = 0; k < 6; ++k) {
      s.pose_cmd[k] = qc[k];
      s.pose_act[k] = qa[k];
    }
    s.stroke_margin = o.stroke_margin;
    s.wake_last = wake.last();
    s.wake_max = wake.max();
    s.wake_p99 = wake.percentile(0.99);
    s.compute_last = compute.last();
    s.compute_max = compute.max();
    s.compute_p99 = compute.percentile(0.99);
    s.in2out_p99 = in2out.percentile(0.99);
    s.deadline_misses = deadline_misses;
    s.accepted = accepted.load(std::memory_order_relaxed);
    s.rejected = rejected.load(std::memory_order_relaxed);
    s.out_of_order = out_of_order.load(std::memory_order_relaxed);
    s.foreign = foreign.load(std::memory_order_relaxed);
    s.decode_errors = decode_errors.load(std::memory_order_relaxed);
    s.resets = resets_seen.load(std::memory_order_relaxed);
    s.commands_rejected = sm.rejected_commands();
    s.guard_ticks = core.engine().guard_active_ticks();
  }

  void realtime_setup(bool realtime) noexcept {
    std::int32_t prio = 0, locked = 0;
    if (realtime && dp.realtime_priority > 0) {
      sched_param sp{};
      sp.sched_priority = dp.realtime_priority;
      prio = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) == 0 ? dp.realtime_priority : -1;
      locked = mlockall(MCL_CURRENT | MCL_FUTURE) == 0 ? 1 : 0;
    }
    // Touch the stack the loop will use, so that no page fault happens in the loop.
    volatile char stack[64 * 1024];
    for (std::size_t i = 0; i < sizeof stack; i += 4096) stack[i] = 0;
    post(LogKind::RtSetup, prio, locked);
  }

  void realtime_loop(bool realtime) noexcept {
    realtime_setup(realtime);
    const long period_ns = std::lround(ec.dt * 1e9);
    const long status_every = std::max(1L, std::lround(1.0 / (dp.status_rate * ec.dt)));
    timespec next;
    clock_gettime(CLOCK_MONOTONIC, &next);
    int misses_in_row = 0, errors_in_row = 0;
    std::int32_t pending_faults = 0, faults_before = 0;
    std::int64_t last_used_seq = -1;
    for (;;) {
      add_ns(next, period_ns);
      while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr) == EINTR) {
      }
      const double deadline = seconds(next);
      const double woke = mono_now();
      wake.record((woke - deadline) * 1e6);
      ++tick;

      // Input and commands.
      ReceivedSample rs;
      if (mailbox.read(rs)) cond.receive(rs);
      cond.tick(woke);
      BaseConditions c;
      c.input_fresh = cond.fresh();
      c.input_timed_out = cond.age() > dp.input_park_after;
      c.ramp_done = core.ramp_done();
      c.at_park = core.at_park();
      c.stop_requested = stop.load(std::memory_order_acquire);
      c.new_faults = pending_faults;
      pending_faults = 0;
      const BaseState before = sm.state();
      std::int32_t cmd;
      while (commands.pop(cmd)) {
        const BaseState s0 = sm.state();
        const bool ok = sm.command(BaseCommand(cmd), c);  // unknown values are rejected too
        post(ok ? LogKind::CommandAccepted : LogKind::CommandRejected, cmd, std::int32_t(s0));
      }
      sm.update(c);
      const BaseState state = sm.state();
      if (state != before) post(LogKind::State, std::int32_t(before), std::int32_t(state));
      if (sm.faults() & ~faults_before) post(LogKind::Fault, sm.faults() & ~faults_before);
      faults_before = sm.faults();
      state_obs.store(std::int8_t(state), std::memory_order_relaxed);

      // One engine tick in this state.
      const ReceivedSample& used = cond.sample();
      const EngineStatus es = core.step(state, cond.gain(), used.state, cond.have_sample());
      if (es.code == EngineCode::PlantFailed) pending_faults |= kFaultPlant;
      errors_in_row = es.error() ? errors_in_row + 1 : 0;
      if (errors_in_row >= dp.engine_errors_to_fault) {
        pending_faults |= kFaultEngine;
        errors_in_row = 0;
      }

      // Hand the command to the publisher.
      const EngineOutput& o = core.engine().output();
      ActuatorRecord r;
      r.utime = wall_utime();
      r.tick = tick;
      // The held sample and the gain this tick gave the core (it cues from them in ENGAGED and
      // tracks the vehicle's angular acceleration in every state): a log replay needs both.
      const bool cueing = state == BaseState::Engaged && cond.have_sample();
      r.input_seq = cond.have_sample() ? used.seq : -1;
      r.state = std::int8_t(state);
      r.gain = cond.gain();
      r.plant_on = ec.plant_enabled ? 1 : 0;
      for (int i = 0; i < 6; ++i) {
        r.length[i] = o.legs_command.length[i];
        r.velocity[i] = o.legs_command.velocity[i];
        r.force[i] = o.force[i];
        r.actual[i] = o.plant.length[i];
        r.pressure[i] = o.plant.pressure[i];
      }
      if (!actuators.push(r) && (++queue_drops % 1000) == 1) post(LogKind::QueueFull, std::int32_t(queue_drops));
      if (cueing && used.seq != last_used_seq) {  // first command computed from this sample
        in2out.record((mono_now() - used.receive_time) * 1e6);
        last_used_seq = used.seq;
      }

      // Exit once parked after a stop request: final status, then leave.
      const bool leaving = sm.may_exit(BaseConditions{c.input_fresh, c.input_timed_out, core.ramp_done(),
                                                       core.at_park(), 0, c.stop_requested});
      if (leaving || tick % status_every == 0) {
        StatusRecord s;
        fill_status(s, leaving);
        statuses.push(s);
      }
      ticks_obs.store(tick, std::memory_order_relaxed);
      if (leaving) break;

      // Timing: compute time; a tick that ends after the next deadline misses it. A late
      // tick still advances the engine by exactly one period (nothing jumps); the missed
      // deadlines are skipped, not caught up.
      const double end = mono_now();
      compute.record((end - woke) * 1e6);
      const double next_deadline = deadline + ec.dt;
      if (end > next_deadline) {
        const long skipped = long((end - deadline) / ec.dt);
        deadline_misses += skipped;
        misses_in_row += int(skipped);
        add_ns(next, skipped * period_ns);  // the next sleep targets the first deadline after `end`
        if (misses_in_row >= dp.deadline_misses_to_fault) {
          pending_faults |= kFaultDeadlineMisses;
          post(LogKind::DeadlineMisses, misses_in_row);
          misses_in_row = 0;
        }
      } else {
        misses_in_row = 0;
      }
    }
    rt_done.store(true, std::memory_order_release);
  }

  EngineParams ec;
  DaemonParams dp;
  lcm_t* lcm = nullptr;
  MotionCore core;
  MotionBaseStateMachine sm;
  InputConditioner cond;
  bool quiet = false;
  LatestValue<ReceivedSample> mailbox;
  SpscQueue<std::int32_t, 64> commands;
  SpscQueue<ActuatorRecord, 4096> actuators;
  SpscQueue<StatusRecord, 64> statuses;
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

Daemon::Daemon(const EngineParams& engine, const DaemonParams& params) : impl_(std::make_unique<Impl>(engine, params)) {}
Daemon::~Daemon() = default;

void Daemon::request_stop() noexcept { impl_->stop.store(true, std::memory_order_release); }
BaseState Daemon::state() const noexcept { return BaseState(impl_->state_obs.load(std::memory_order_relaxed)); }
long Daemon::ticks() const noexcept { return impl_->ticks_obs.load(std::memory_order_relaxed); }
lcm_t* Daemon::lcm() const noexcept { return impl_->lcm; }
DaemonTiming Daemon::timing() const {
  DaemonTiming t;
  t.wake = impl_->wake;
  t.compute = impl_->compute;
  t.input_to_command = impl_->in2out;
  t.deadline_misses = impl_->deadline_misses;
  t.ticks = impl_->tick;
  return t;
}

int Daemon::run(const DaemonRunOptions& options) {
  Impl& d = *impl_;
  d.quiet = options.quiet;
  d.log("engine tick %.3f ms, plant %s; LCM %s; channels in %s, %s; out %s, %s", d.ec.dt * 1e3,
        d.ec.plant_enabled ? "on (digital twin)" : "off", d.dp.lcm_url.c_str(), d.dp.vehicle_channel.c_str(),
        d.dp.command_channel.c_str(), d.dp.actuator_channel.c_str(), d.dp.status_channel.c_str());
  // Named threads: top -H and the allocation test can tell them apart.
  std::thread publisher([&] {
    pthread_setname_np(pthread_self(), "mc-publish");
    d.publish_loop();
  });
  std::thread receiver([&] {
    pthread_setname_np(pthread_self(), "mc-receive");
    d.receive_loop();
  });
  std::thread rt([&, realtime = options.realtime] {
    pthread_setname_np(pthread_self(), "mc-rt");
    d.realtime_loop(realtime);
  });
  if (options.duration > 0.0) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(options.duration);
    while (!d.rt_done.load() && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    request_stop();
  }
  rt.join();
  publisher.join();
  d.stop_receiving.store(true, std::memory_order_release);
  receiver.join();
  return 0;
}

}  // namespace motioncue
