// The receive thread: LCM callbacks for vehicle states and commands, sanity and order
// checks, and the hand-off of the newest sample to the real-time thread (a mailbox).
#include "daemon_impl.hpp"

#include <cmath>

namespace motioncue {

void Daemon::Impl::on_vehicle(const lcm_recv_buf_t* rbuf, const char*, void* user) {
  static_cast<Impl*>(user)->handle_vehicle(rbuf);
}

void Daemon::Impl::on_command(const lcm_recv_buf_t* rbuf, const char*, void* user) {
  Impl* d = static_cast<Impl*>(user);
  engine_command_t m{};
  if (m.decode(rbuf->data, 0, int(rbuf->data_size)) != int(rbuf->data_size)) {
    d->decode_errors.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  if (!d->commands.push(m.command)) d->command_drops.fetch_add(1, std::memory_order_relaxed);
}

void Daemon::Impl::handle_vehicle(const lcm_recv_buf_t* rbuf) {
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

void Daemon::Impl::receive_loop() {
  while (!stop_receiving.load(std::memory_order_acquire)) lcm_handle_timeout(lcm, 20);
  // Deliver what is still queued (with memq:// the final status reaches in-process
  // subscribers only through this thread), for at most 50 ms: a client may keep publishing.
  const double until = mono_now() + 0.05;
  while (mono_now() < until && lcm_handle_timeout(lcm, 10) > 0) {
  }
}

}  // namespace motioncue
