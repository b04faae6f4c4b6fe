// The real-time thread: the 1 kHz loop on absolute deadlines. No allocation, no lock,
// no I/O, no logging: it only reads the mailbox and pushes to lock-free queues.
#include "daemon_impl.hpp"

#include <cerrno>
#include <cmath>

namespace motioncue {

void Daemon::Impl::fill_status(platform_status_t& s, bool final) noexcept {
  const EngineOutput& o = core.engine().output();
  s.utime = wall_utime();
  s.tick = tick;
  s.state = std::int8_t(sm.state());
  s.shutting_down = final ? 1 : 0;
  s.faults = sm.faults();
  s.engine_flags = std::int32_t(o.status.flags);
  s.input_age_s = std::min(cond.age(), 1e9);
  s.cue_gain = cond.gain();
  const Vector6 qc = o.command.pose.xyzrpy(), qa = o.actual.pose.xyzrpy();
  for (int k = 0; k < kPoseAxes; ++k) {
    s.pose_cmd[k] = qc[k];
    s.pose_act[k] = qa[k];
  }
  s.stroke_margin_m = o.stroke_margin;
  s.wake_latency_last_us = wake.last();
  s.wake_latency_max_us = wake.max();
  s.wake_latency_p99_us = wake.percentile(0.99);
  s.compute_last_us = compute.last();
  s.compute_max_us = compute.max();
  s.compute_p99_us = compute.percentile(0.99);
  s.input_to_command_p99_us = in2out.percentile(0.99);
  s.deadline_misses = deadline_misses;
  s.inputs_accepted = accepted.load(std::memory_order_relaxed);
  s.inputs_rejected = rejected.load(std::memory_order_relaxed);
  s.inputs_out_of_order = out_of_order.load(std::memory_order_relaxed);
  s.inputs_foreign = foreign.load(std::memory_order_relaxed);
  s.decode_errors = decode_errors.load(std::memory_order_relaxed);
  s.vehicle_resets = resets_seen.load(std::memory_order_relaxed);
  s.commands_rejected = sm.rejected_commands();
  s.guard_active_ticks = core.engine().guard_active_ticks();
}

void Daemon::Impl::realtime_setup(bool realtime) noexcept {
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

void Daemon::Impl::realtime_loop(bool realtime) noexcept {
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
    actuator_command_t r{};
    r.utime = wall_utime();
    r.tick = tick;
    // The held sample and the gain this tick gave the core (it cues from them in ENGAGED and
    // tracks the vehicle's angular acceleration in every state): a log replay needs both.
    const bool cueing = state == BaseState::Engaged && cond.have_sample();
    r.input_seq = cond.have_sample() ? used.seq : -1;
    r.state = std::int8_t(state);
    r.cue_gain = cond.gain();
    r.plant_on = ec.plant_enabled ? 1 : 0;
    for (int i = 0; i < int(kLegs); ++i) {
      r.length_m[i] = o.legs_command.length[i];
      r.velocity_mps[i] = o.legs_command.velocity[i];
      r.force_N[i] = o.force[i];
      r.actual_length_m[i] = o.plant.length[i];
      r.load_pressure_Pa[i] = o.plant.pressure[i];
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
      platform_status_t s{};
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

}  // namespace motioncue
