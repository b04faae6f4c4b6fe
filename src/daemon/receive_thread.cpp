// The receive thread: every datagram through the access filters (udpm://: our own socket),
// then one handler per channel for both transports — vehicle states (authentication,
// sanity, source, session and sequence), operator commands (authentication, repeats,
// hand-off for acknowledgement) and the actual leg lengths. The newest accepted sample goes
// to the real-time thread through a mailbox.
#include "daemon_impl.hpp"

#include <algorithm>
#include <cmath>

#include "motioncue/daemon/lcm_datagram.hpp"
#include "motioncue/vehicle/specific_force.hpp"

namespace motioncue {

namespace {
template <class Msg>
bool decode_exact(Msg& m, const std::uint8_t* data, std::size_t size) noexcept {
  // Our messages are fixed-size: anything but the exact size is not one of them.
  return size == std::size_t(Msg{}.getEncodedSize()) && m.decode(data, 0, int(size)) == int(size);
}
}  // namespace

void Daemon::Impl::rx_log(LogKind k, std::int32_t a, std::int32_t b, std::int64_t x, std::int64_t y) noexcept {
  LogEvent e{k, 0, a, b, x, y};
  rx_logs.push(e);  // full: the line is lost (the counters are not)
}

void Daemon::Impl::on_lcm(const lcm_recv_buf_t* rbuf, const char* channel, void* user) {
  // memq:// (in-process): the client shares the process, there is no sender address.
  static_cast<Impl*>(user)->dispatch(channel, static_cast<const std::uint8_t*>(rbuf->data), rbuf->data_size, 0, true);
}

void Daemon::Impl::handle_datagram(const Datagram& d) {
  datagrams.fetch_add(1, std::memory_order_relaxed);
  if (d.ifindex != udp->ifindex()) {
    wrong_interface.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  if (d.destination != group) {
    wrong_destination.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  const LcmDatagram m = parse_lcm_datagram(d.data, d.size);
  if (m.kind == DatagramKind::Fragment) {  // never ours: dropped before anything reads on
    fragments.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  if (m.kind != DatagramKind::Short || d.truncated) {
    non_lcm.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  bool allowed = allowed_senders.empty();
  for (const Ipv4Network& n : allowed_senders) allowed = allowed || n.contains(d.sender);
  dispatch(m.channel, m.payload, m.payload_size, d.sender, allowed);
}

void Daemon::Impl::dispatch(const char* channel, const std::uint8_t* data, std::size_t size, std::uint32_t sender,
                            bool sender_allowed) {
  const double now = mono_now();
  const bool command = dp.command_channel == channel, vehicle = dp.vehicle_channel == channel,
             lengths = dp.feedback_channel == channel;
  if (!sender_allowed && (command || vehicle || lengths)) sender_not_allowed.fetch_add(1, std::memory_order_relaxed);
  if (command) {
    handle_command(data, size, sender, sender_allowed);  // audited and acknowledged even when refused
  } else if (!sender_allowed) {
    if (!vehicle && !lengths) other_channels.fetch_add(1, std::memory_order_relaxed);
    return;
  } else if (vehicle) {
    handle_vehicle(data, size, now);
  } else if (lengths) {
    handle_feedback(data, size, now);
  } else {
    other_channels.fetch_add(1, std::memory_order_relaxed);  // our own output looped back, others' traffic
  }
}

void Daemon::Impl::note_invalid(std::int64_t source, double now) noexcept {
  const bool cued = pinned.load(std::memory_order_acquire) ? source == pinned_source.load(std::memory_order_relaxed)
                                                           : (!gate.have_source() || source == gate.source());
  if (cued) last_invalid.store(now, std::memory_order_relaxed);
}

void Daemon::Impl::handle_vehicle(const std::uint8_t* data, std::size_t size, double now) {
  vehicle_state_t m{};
  if (!decode_exact(m, data, size)) {
    decode_errors.fetch_add(1, std::memory_order_relaxed);  // garbage, truncated or wrong fingerprint
    return;
  }
  if (!auth.verify(dp.vehicle_channel.c_str(), data, size)) {
    unauthenticated.fetch_add(1, std::memory_order_relaxed);
    note_invalid(m.source_id, now);
    return;
  }
  // Sanity: every field finite (whatever the flags say), the flags known, the magnitudes
  // not absurd. An absurd sample is not a measurement: dropped, never clamped.
  bool ok = std::isfinite(m.roll_rad) && std::isfinite(m.pitch_rad) && std::isfinite(m.speed_mps) &&
            std::abs(m.roll_rad) < M_PI / 2 && std::abs(m.pitch_rad) < M_PI / 2 && std::abs(m.speed_mps) <= dp.max_speed &&
            (m.accel_kind == vehicle_state_t::ACCELERATION || m.accel_kind == vehicle_state_t::SPECIFIC_FORCE) &&
            (m.has_angular_accel == 0 || m.has_angular_accel == 1);
  for (int k = 0; k < 3; ++k)
    ok = ok && std::isfinite(m.accel_mps2[k]) && std::isfinite(m.specific_force_mps2[k]) &&
         std::isfinite(m.angular_velocity_radps[k]) && std::isfinite(m.angular_accel_radps2[k]);
  Vector3 a(m.accel_mps2[0], m.accel_mps2[1], m.accel_mps2[2]);
  if (ok && m.accel_kind == vehicle_state_t::SPECIFIC_FORCE)
    a = acceleration_from_specific_force(Vector3(m.specific_force_mps2[0], m.specific_force_mps2[1], m.specific_force_mps2[2]),
                                         m.roll_rad, m.pitch_rad, ec.platform.gravity);
  for (int k = 0; k < 3; ++k) {
    ok = ok && std::abs(a[k]) <= dp.max_accel && std::abs(m.angular_velocity_radps[k]) <= dp.max_angular_rate;
    if (m.has_angular_accel) ok = ok && std::abs(m.angular_accel_radps2[k]) <= dp.max_angular_accel;
  }
  if (!ok) {
    rejected.fetch_add(1, std::memory_order_relaxed);
    note_invalid(m.source_id, now);
    return;
  }
  const bool is_pinned = pinned.load(std::memory_order_acquire);
  const std::int64_t pin = pinned_source.load(std::memory_order_relaxed);
  const GateResult g = gate.admit(m.source_id, m.session_id, m.seq, now, is_pinned, pin);
  switch (g) {
    case GateResult::Foreign: foreign.fetch_add(1, std::memory_order_relaxed); return;
    case GateResult::SourceNotAllowed: source_not_allowed.fetch_add(1, std::memory_order_relaxed); return;
    case GateResult::OutOfOrder:
      out_of_order.fetch_add(1, std::memory_order_relaxed);  // backwards, repeated or too far ahead
      note_invalid(m.source_id, now);
      return;
    case GateResult::StaleSession:
      stale_session.fetch_add(1, std::memory_order_relaxed);
      note_invalid(m.source_id, now);
      if (gate.conflict()) {
        if (conflicts.fetch_add(1, std::memory_order_relaxed) == 0 || is_pinned)
          rx_log(LogKind::SessionConflict, 0, 0, m.source_id, m.session_id);
      }
      return;
    case GateResult::Restart:
      session_restarts.fetch_add(1, std::memory_order_relaxed);
      rx_log(LogKind::SessionRestart, 0, 0, m.source_id, m.session_id);
      if (gate.conflict()) {  // sessions taking turns: two senders
        conflicts.fetch_add(1, std::memory_order_relaxed);
        rx_log(LogKind::SessionConflict, 0, 0, m.source_id, m.session_id);
      }
      break;
    case GateResult::Relocked:
      relocks.fetch_add(1, std::memory_order_relaxed);
      rx_log(LogKind::SeqRelock, 0, 0, m.source_id, m.seq);
      break;
    case GateResult::NewSource:
      rx_log(LogKind::NewSource, 0, 0, m.source_id, m.session_id);
      have_reset = false;
      break;
    case GateResult::Accepted: break;
  }
  if (have_reset && m.reset_count != last_reset) resets_seen.fetch_add(1, std::memory_order_relaxed);
  last_reset = m.reset_count;
  have_reset = true;
  current_source.store(m.source_id, std::memory_order_relaxed);
  current_session.store(m.session_id, std::memory_order_relaxed);
  ReceivedSample s;
  s.state.time = 1e-6 * double(m.utime);
  for (int k = 0; k < 3; ++k) {
    s.state.a_IVo_V[k] = a[k];
    s.state.w_IV_V[k] = m.angular_velocity_radps[k];
    s.state.dw_IV_V[k] = m.has_angular_accel ? m.angular_accel_radps2[k] : 0.0;
  }
  s.state.has_angular_acceleration = m.has_angular_accel != 0;
  s.state.roll = m.roll_rad;
  s.state.pitch = m.pitch_rad;
  s.state.speed = m.speed_mps;
  s.seq = m.seq;
  s.reset_count = m.reset_count;
  s.source_id = m.source_id;
  s.session_id = m.session_id;
  s.receive_time = now;
  mailbox.write(s);
  accepted.fetch_add(1, std::memory_order_relaxed);
}

void Daemon::Impl::handle_command(const std::uint8_t* data, std::size_t size, std::uint32_t sender, bool sender_allowed) {
  commands_received.fetch_add(1, std::memory_order_relaxed);
  engine_command_t m{};
  if (!decode_exact(m, data, size)) {
    decode_errors.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  CommandMsg c;
  c.id = m.command_id;
  c.command = m.command;
  c.sender = sender;
  if (!sender_allowed) {
    c.preresult = platform_status_t::REJECTED_SOURCE;
  } else if (auth.enabled() && (!auth.verify(dp.command_channel.c_str(), data, size) ||
                                !(std::abs(double(m.utime) - double(wall_utime())) <= dp.command_max_age * 1e6))) {
    // A wrong tag, or an old command replayed (the age in double: utime is the sender's,
    // any int64, and the difference of two may overflow).
    c.preresult = platform_status_t::REJECTED_AUTH;
  } else {
    // A client resends a command until it sees the acknowledgement: a recent id is not
    // executed again (its acknowledgement is already in the status).
    const std::size_t n = std::size_t(std::min<std::uint64_t>(recent_count, recent_ids.size()));
    if (std::find(recent_ids.begin(), recent_ids.begin() + std::ptrdiff_t(n), m.command_id) != recent_ids.begin() + std::ptrdiff_t(n)) {
      commands_repeated.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    recent_ids[recent_next] = m.command_id;
    recent_next = (recent_next + 1) % recent_ids.size();
    ++recent_count;
  }
  if (!commands.push(c)) commands_dropped.fetch_add(1, std::memory_order_relaxed);
}

void Daemon::Impl::handle_feedback(const std::uint8_t* data, std::size_t size, double now) {
  actuator_feedback_t m{};
  if (!decode_exact(m, data, size)) {
    decode_errors.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  feedback_received.fetch_add(1, std::memory_order_relaxed);
  // A length outside the physical stroke (1 mm of tolerance) is a broken sensor, not a leg.
  const auto& lim = ec.platform.limits;
  bool ok = (m.valid & actuator_feedback_t::LENGTH_VALID) != 0;
  FeedbackSample f;
  f.has_velocity = (m.valid & actuator_feedback_t::VELOCITY_VALID) != 0;
  for (int i = 0; i < int(kLegs); ++i) {
    ok = ok && std::isfinite(m.length_m[i]) && m.length_m[i] >= lim.leg_length_min - 1e-3 &&
         m.length_m[i] <= lim.leg_length_max + 1e-3;
    if (f.has_velocity) ok = ok && std::isfinite(m.velocity_mps[i]) && std::abs(m.velocity_mps[i]) <= 10.0 * lim.leg_velocity_max;
    f.length[i] = m.length_m[i];
    f.velocity[i] = f.has_velocity ? m.velocity_mps[i] : 0.0;
  }
  if (!ok) {
    feedback_rejected.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  f.receive_time = now;
  feedback_box.write(f);
}

void Daemon::Impl::receive_loop() {
  if (udp) {
    while (!stop_receiving.load(std::memory_order_acquire)) {
      udp->receive(20, 64, [&](const Datagram& d) { handle_datagram(d); });
      kernel_drops.store(std::int64_t(udp->kernel_drops()), std::memory_order_relaxed);
    }
    return;
  }
  while (!stop_receiving.load(std::memory_order_acquire)) lcm_handle_timeout(lcm, 20);
  // Deliver what is still queued (with memq:// the final status reaches in-process
  // subscribers only through this thread), for at most 50 ms: a client may keep publishing.
  const double until = mono_now() + 0.05;
  while (mono_now() < until && lcm_handle_timeout(lcm, 10) > 0) {
  }
}

}  // namespace motioncue
