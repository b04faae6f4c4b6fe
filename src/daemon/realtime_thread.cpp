// The real-time thread: the 1 kHz loop on absolute deadlines. No allocation, no lock,
// no I/O, no logging: it only reads the mailboxes and pushes to lock-free queues.
#include "daemon_impl.hpp"

#include <cerrno>
#include <cmath>

namespace motioncue {

namespace {
template <std::size_t N>
void copy_ascii(std::int8_t (&to)[N], const char* from) noexcept {
  std::size_t i = 0;
  for (; i + 1 < N && from[i]; ++i) to[i] = std::int8_t(from[i]);
  for (; i < N; ++i) to[i] = 0;
}
constexpr double kFeedbackFresh = 0.2;        // s: feedback older than this does not start the daemon
constexpr double kFeedbackRestVelocity = 0.005;  // m/s: a base moving faster is not at rest yet
}  // namespace

void Daemon::Impl::fill_status(platform_status_t& s, bool final) noexcept {
  const EngineOutput& o = core.engine().output();
  const auto load = [](const std::atomic<std::int64_t>& a) { return a.load(std::memory_order_relaxed); };
  s.utime = wall_utime();
  s.tick = tick;
  s.state = std::int8_t(sm.state());
  s.shutting_down = final ? 1 : 0;
  s.faults = sm.faults();
  s.engine_flags = std::int32_t(o.status.flags);
  s.input_age_s = std::min(cond.age(), 1e9);
  s.cue_gain = cond.gain();
  const Vector6 qc = o.command.pose.xyzrpy(), qa = o.actual.pose.xyzrpy();
  for (int k = 0; k < 3; ++k) {
    s.position_cmd_m[k] = qc[k];
    s.attitude_cmd_rad[k] = qc[k + 3];
    s.position_act_m[k] = qa[k];
    s.attitude_act_rad[k] = qa[k + 3];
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
  s.inputs_accepted = load(accepted);
  s.inputs_rejected = load(rejected);
  s.inputs_out_of_order = load(out_of_order);
  s.inputs_foreign = load(foreign);
  s.inputs_source_not_allowed = load(source_not_allowed);
  s.inputs_unauthenticated = load(unauthenticated);
  s.inputs_stale_session = load(stale_session);
  s.session_restarts = load(session_restarts);
  s.seq_relocks = load(relocks);
  s.vehicle_resets = load(resets_seen);
  s.decode_errors = load(decode_errors);
  const bool is_pinned = pinned.load(std::memory_order_relaxed);
  s.engaged_source_id = is_pinned ? pinned_source.load(std::memory_order_relaxed) : load(current_source);
  s.engaged_session_id = cond.have_sample() ? cond.sample().session_id : load(current_session);
  s.datagrams_received = load(datagrams);
  s.lcm_fragments_dropped = load(fragments);
  s.non_lcm_datagrams = load(non_lcm);
  s.wrong_interface = load(wrong_interface);
  s.wrong_destination = load(wrong_destination);
  s.sender_not_allowed = load(sender_not_allowed);
  s.other_channels = load(other_channels);
  s.kernel_drops = load(kernel_drops);
  s.commands_received = load(commands_received);
  s.commands_rejected = sm.rejected_commands() + pre_rejected;
  s.commands_repeated = load(commands_repeated);
  s.commands_dropped = load(commands_dropped);
  s.last_command_id = last_command_id;
  s.last_command = last_command;
  s.last_command_result = last_result;
  s.feedback_received = load(feedback_received);
  s.feedback_rejected = load(feedback_rejected);
  s.feedback_age_s = have_feedback ? std::min(mono_now() - feedback_time, 1e9) : 1e9;
  s.feedback_length_error_m = feedback_error;
  s.publish_queue_drops = queue_drops;
  s.log_lines_suppressed = load(log_suppressed);
  s.guard_active_ticks = core.engine().guard_active_ticks();
  s.auth_required = auth.enabled() ? 1 : 0;
  copy_ascii(s.software_version, version);
}

void Daemon::Impl::realtime_setup(bool realtime) noexcept {
  std::int32_t prio = 0, locked = 0;
  if (realtime && dp.realtime_priority > 0) {
    sched_param sp{};
    sp.sched_priority = dp.realtime_priority;
    prio = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) == 0 ? dp.realtime_priority : -1;
    // Everything mapped now and later stays in memory once touched (MCL_ONFAULT: a mapping
    // is locked page by page as it is used, never faulted in whole at mmap time).
#ifdef MCL_ONFAULT
    locked = mlockall(MCL_CURRENT | MCL_FUTURE | MCL_ONFAULT) == 0 ? 2 : 0;
#endif
    if (!locked) locked = mlockall(MCL_CURRENT | MCL_FUTURE) == 0 ? 1 : 0;
  }
  // Touch the stack the loop will use, so that no page fault happens in the loop.
  volatile char stack[64 * 1024];
  for (std::size_t i = 0; i < sizeof stack; i += 4096) stack[i] = 0;
  post(LogKind::RtSetup, prio, locked);
}

void Daemon::Impl::take_commands(BaseConditions& c) noexcept {
  CommandMsg m;
  for (int n = 0; n < 256 && commands.pop(m); ++n) {
    const BaseState s0 = sm.state();
    std::int8_t result;
    if (m.preresult != platform_status_t::COMMAND_NONE) {
      result = m.preresult;
      ++pre_rejected;
    } else {
      const bool ok = sm.command(BaseCommand(m.command), c);  // unknown values are rejected too
      result = ok ? std::int8_t(platform_status_t::ACCEPTED)
                  : std::int8_t(m.command >= 1 && m.command <= 3 ? std::int8_t(platform_status_t::REJECTED_STATE)
                                                                 : std::int8_t(platform_status_t::REJECTED_UNKNOWN));
    }
    last_command_id = m.id;
    last_command = m.command;
    last_result = result;
    LogEvent e{result == platform_status_t::ACCEPTED ? LogKind::CommandAccepted : LogKind::CommandRejected, tick, m.command,
               std::int32_t(s0), m.id, std::int64_t(m.sender) << 8 | std::uint8_t(result)};
    if (!logs.push(e)) log_suppressed.fetch_add(1, std::memory_order_relaxed);
    AuditRecord r;
    r.utime = wall_utime();
    r.tick = tick;
    r.id = m.id;
    r.command = m.command;
    r.result = result;
    r.before = std::int8_t(s0);
    r.after = std::int8_t(sm.state());
    r.sender = m.sender;
    if (!audits.push(r)) audit_dropped.fetch_add(1, std::memory_order_relaxed);
  }
}

void Daemon::Impl::realtime_loop(bool realtime) noexcept {
  realtime_setup(realtime);
  const long period_ns = std::lround(ec.dt * 1e9);
  const long status_every = std::max(1L, std::lround(1.0 / (dp.status_rate * ec.dt)));
  timespec next;
  clock_gettime(CLOCK_MONOTONIC, &next);
  int misses_in_row = 0, errors_in_row = 0;
  std::int32_t pending_faults = 0, faults_before = 0;
  std::int64_t last_used_seq = -1, last_used_session = 0;
  for (;;) {
    add_ns(next, period_ns);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr) == EINTR) {
    }
    const double deadline = seconds(next);
    const double woke = mono_now();
    wake.record((woke - deadline) * 1e6);
    ++tick;

    // Input: only the pinned source while ENGAGING/ENGAGED (the receive thread filters
    // already; this closes the window of a switch racing the pin).
    const bool is_pinned = pinned.load(std::memory_order_relaxed);
    ReceivedSample rs;
    if (mailbox.read(rs) && (!is_pinned || rs.source_id == pinned_source.load(std::memory_order_relaxed))) cond.receive(rs);
    cond.tick(woke);
    FeedbackSample fb;
    if (feedback_box.read(fb)) {
      feedback = fb;
      have_feedback = true;
      feedback_time = fb.receive_time;
      if (sm.state() != BaseState::Starting)
        feedback_error = (core.engine().output().legs_command.length - fb.length).cwiseAbs().maxCoeff();
    }
    BaseConditions c;
    c.input_fresh = cond.fresh();
    c.input_timed_out = cond.age() > dp.input_park_after;
    c.ramp_done = core.ramp_done();
    c.at_park = core.at_park();
    c.stop_requested = stop.load(std::memory_order_acquire);
    const BaseState before = sm.state();
    const bool cueing_state = before == BaseState::Engaging || before == BaseState::Engaged;
    // FAULT_INPUT_INVALID: two senders claim the cued source (a session conflict), or the
    // input timed out while the cued source kept sending samples that were all refused.
    const std::int64_t conflicts_now = conflicts.load(std::memory_order_relaxed);
    if (cueing_state && conflicts_now != last_conflicts) pending_faults |= kFaultInputInvalid;
    last_conflicts = conflicts_now;
    if (cueing_state && c.input_timed_out && last_invalid.load(std::memory_order_relaxed) > woke - cond.age())
      pending_faults |= kFaultInputInvalid;
    c.new_faults = pending_faults;
    pending_faults = 0;
    take_commands(c);
    // Start-up "feedback": the actual lengths, fresh and at rest, are where parking starts.
    if (sm.state() == BaseState::Starting && dp.startup == Startup::Feedback && have_feedback &&
        woke - feedback_time < kFeedbackFresh &&
        (!feedback.has_velocity || feedback.velocity.cwiseAbs().maxCoeff() <= kFeedbackRestVelocity)) {
      core.start_at(feedback.length);
      sm.legs_known();
      feedback_error = 0.0;
    }
    sm.update(c);
    const BaseState state = sm.state();
    if (state != before) post(LogKind::State, std::int32_t(before), std::int32_t(state));
    if (sm.faults() & ~faults_before) post(LogKind::Fault, sm.faults() & ~faults_before);
    faults_before = sm.faults();
    state_obs.store(std::int8_t(state), std::memory_order_relaxed);
    // The source is fixed at ENGAGE until the platform leaves ENGAGING/ENGAGED.
    if (state == BaseState::Engaging || state == BaseState::Engaged) {
      if (!is_pinned) {
        pinned_source.store(cond.sample().source_id, std::memory_order_relaxed);
        pinned.store(true, std::memory_order_release);
      }
    } else if (is_pinned) {
      pinned.store(false, std::memory_order_release);
    }

    // One engine tick in this state; nothing at all before the legs are known.
    if (state != BaseState::Starting) {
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
      if (cueing && (used.seq != last_used_seq || used.session_id != last_used_session)) {  // first command from this sample
        in2out.record((mono_now() - used.receive_time) * 1e6);
        last_used_seq = used.seq;
        last_used_session = used.session_id;
      }
    }

    // Exit once parked after a stop request (or before anything moved): final status, leave.
    const bool leaving = sm.may_exit(BaseConditions{c.input_fresh, c.input_timed_out, core.ramp_done(), core.at_park(), 0,
                                                    c.stop_requested});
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
