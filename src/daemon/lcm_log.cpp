#include "motioncue/daemon/lcm_log.hpp"
#include "daemon/lcm_log_detail.hpp"

#include "motioncue/daemon/lcm_eventlog_reader.hpp"

#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <istream>
#include <limits>
#include <optional>
#include <stdexcept>

#include "motioncue/actuator_command_t.hpp"
#include "motioncue/actuator_feedback_t.hpp"
#include "motioncue/param_error.hpp"
#include "motioncue/vehicle/specific_force.hpp"
#include "motioncue/vehicle_state_t.hpp"
// lcm-gen 1.3.1's decode() reads its fingerprint into an uninitialised local that GCC 12
// cannot prove is written: a false positive in generated code.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "motioncue_v1/vehicle_state_t.hpp"
#pragma GCC diagnostic pop

namespace motioncue {

namespace detail {
// A logged vehicle state of today's type or of round 1's (motioncue_v1: the fingerprints of
// logs recorded before the round-2 schema change); nullopt when it is neither.
std::optional<VehicleState> decode_vehicle_state(const void* data, int size, double gravity, std::int64_t& seq) {
  VehicleState v;
  vehicle_state_t m{};
  if (m.decode(data, 0, size) == size) {
    v.time = 1e-6 * double(m.utime);
    const Vector3 f(m.specific_force_mps2[0], m.specific_force_mps2[1], m.specific_force_mps2[2]);
    const Vector3 a = m.accel_kind == vehicle_state_t::SPECIFIC_FORCE
                          ? acceleration_from_specific_force(f, m.roll_rad, m.pitch_rad, gravity)
                          : Vector3(m.accel_mps2[0], m.accel_mps2[1], m.accel_mps2[2]);
    for (int k = 0; k < 3; ++k) {
      v.a_IVo_V[k] = a[k];
      v.w_IV_V[k] = m.angular_velocity_radps[k];
      v.dw_IV_V[k] = m.has_angular_accel ? m.angular_accel_radps2[k] : 0.0;
    }
    v.has_angular_acceleration = m.has_angular_accel != 0;
    v.roll = m.roll_rad;
    v.pitch = m.pitch_rad;
    v.speed = m.speed_mps;
    seq = m.seq;
    return v;
  }
  motioncue_v1::vehicle_state_t o{};
  if (o.decode(data, 0, size) == size) {
    v.time = 1e-6 * double(o.utime);
    for (int k = 0; k < 3; ++k) {
      v.a_IVo_V[k] = o.accel_mps2[k];
      v.w_IV_V[k] = o.angular_velocity_radps[k];
      v.dw_IV_V[k] = o.has_angular_accel ? o.angular_accel_radps2[k] : 0.0;
    }
    v.has_angular_acceleration = o.has_angular_accel != 0;
    v.roll = o.roll_rad;
    v.pitch = o.pitch_rad;
    v.speed = o.speed_mps;
    seq = o.seq;
    return v;
  }
  return std::nullopt;
}

std::optional<LoggedCommand> decode_actuator_command(const void* data, int size) {
  actuator_command_t m{};
  if (m.decode(data, 0, size) != size) return std::nullopt;
  // A command the daemon could have sent: a known state and a gain in [0, 1] (a crafted or
  // corrupt event is undecodable, not replayed).
  const bool known_state = m.state >= std::int8_t(BaseState::Parked) && m.state <= std::int8_t(BaseState::Starting);
  if (!known_state || !std::isfinite(m.cue_gain) || m.cue_gain < 0.0 || m.cue_gain > 1.0) return std::nullopt;
  LoggedCommand c;
  c.tick = m.tick;
  c.input_seq = m.input_seq;
  c.state = BaseState(m.state);
  c.cue_gain = m.cue_gain;
  c.plant_on = m.plant_on != 0;
  for (int i = 0; i < int(kLegs); ++i) {
    c.length[i] = m.length_m[i];
    c.velocity[i] = m.velocity_mps[i];
    c.force[i] = m.force_N[i];
    c.actual_length[i] = m.actual_length_m[i];
    c.load_pressure[i] = m.load_pressure_Pa[i];
  }
  return c;
}

std::optional<LegVector> decode_feedback_lengths(const void* data, int size) {
  actuator_feedback_t m{};
  if (m.decode(data, 0, size) != size || !(m.valid & actuator_feedback_t::LENGTH_VALID)) return std::nullopt;
  LegVector L;
  for (int i = 0; i < int(kLegs); ++i) L[i] = m.length_m[i];
  return L;
}

void LogReplayStep::start(MotionCore& core, const LoggedCommand& first, const std::optional<LegVector>& start_lengths) {
  if (start_lengths && (first.state == BaseState::Parking || first.state == BaseState::Fault)) core.start_at(*start_lengths);
  first_tick = true;
}

void LogReplayStep::step(MotionCore& core, const LoggedCommand& c, const VehicleState* sample, LogReplayResult& r,
                         const std::function<void(const EngineOutput&, double)>& each) {
  // Ticks missing (or repeated, or going back) between consecutive commands: the distance
  // |tick - (prev + 1)| computed in unsigned arithmetic (a crafted log's ticks span the
  // whole int64 range), the count saturating.
  if (!first_tick) {
    const std::uint64_t next = std::uint64_t(prev_tick) + 1u, t = std::uint64_t(c.tick);
    const bool after = c.tick > prev_tick;  // then prev + 1 <= tick fits in int64
    const std::uint64_t d = after ? t - next : next - t;
    const auto room = std::uint64_t(std::numeric_limits<long>::max() - r.tick_gaps);
    r.tick_gaps = d >= room ? std::numeric_limits<long>::max() : r.tick_gaps + long(d);
  }
  first_tick = false;
  prev_tick = c.tick;
  if (c.input_seq >= 0) {
    if (!sample) {
      ++r.missing_samples;
    } else {
      held = *sample;
      have = true;
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  core.step(c.state, c.cue_gain, held, have);
  // MPC: the daemon's worker solved each request before its plan was due (else the log
  // shows a late plan and the replay differs); inline here gives the same plans.
  core.engine().solve_cueing();
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const EngineOutput& o = core.engine().output();
  r.max_length_diff = std::max(r.max_length_diff, (o.legs_command.length - c.length).cwiseAbs().maxCoeff());
  r.max_velocity_diff = std::max(r.max_velocity_diff, (o.legs_command.velocity - c.velocity).cwiseAbs().maxCoeff());
  r.max_force_diff = std::max(r.max_force_diff, (o.force - c.force).cwiseAbs().maxCoeff());
  if (c.plant_on) r.max_actual_diff = std::max(r.max_actual_diff, (o.plant.length - c.actual_length).cwiseAbs().maxCoeff());
  ++r.ticks;
  if (each) each(o, took);
}
}  // namespace detail
using detail::decode_vehicle_state;

LcmLog read_lcm_log(std::istream& in, const std::string& source, const DaemonParams& params, double gravity) {
  LcmEventlogReader reader(in, source);
  LcmLog out;
  LcmEventlogReader::Event e;
  const auto ours = [&](const std::string& c) {
    return c == params.vehicle_channel || c == params.actuator_channel ||
           (c == params.feedback_channel && out.commands.empty());
  };
  // Our messages are fixed-size and under 1 KiB: an event of our channels larger than 64 KiB
  // is not one of them (skipped unread, undecodable). Other channels are skipped unread.
  while (reader.next(e, ours, 64 * 1024)) {
    const bool vehicle = e.channel == params.vehicle_channel, actuator = e.channel == params.actuator_channel,
               feedback = e.channel == params.feedback_channel && out.commands.empty();
    if (!(vehicle || actuator || feedback)) continue;
    if (e.skipped) {
      ++out.decode_errors;
      continue;
    }
    const std::vector<unsigned char>& data = e.data;
    const int n = int(data.size());
    if (vehicle) {
      std::int64_t seq = 0;
      if (const auto v = decode_vehicle_state(data.data(), n, gravity, seq))
        out.samples.emplace(seq, *v);  // the first of duplicates, as the daemon accepted it
      else
        ++out.decode_errors;
    } else if (feedback) {
      // The actual lengths the daemon started from (startup "feedback"): the last before
      // its first command.
      if (const auto L = detail::decode_feedback_lengths(data.data(), n)) out.start_lengths = *L;
    } else {
      if (const auto c = detail::decode_actuator_command(data.data(), n))
        out.commands.push_back(*c);
      else
        ++out.decode_errors;
    }
  }
  if (reader.events() == 0) throw ConfigError(source, 0, "", "is empty: not an LCM log");
  return out;
}

LcmLog read_lcm_log(const std::filesystem::path& file, const DaemonParams& params, double gravity) {
  if (!std::filesystem::is_regular_file(file)) throw ConfigError(file.string(), 0, "", "no such LCM log file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError(file.string(), 0, "", "cannot open the LCM log");
  return read_lcm_log(in, file.string(), params, gravity);
}

LogReplayResult replay_lcm_log(MotionCore& core, const LcmLog& log,
                               const std::function<void(const EngineOutput&, double)>& each) {
  if (log.commands.empty()) throw std::runtime_error("the log holds no actuator commands");
  LogReplayResult r;
  detail::LogReplayStep replayer;
  replayer.start(core, log.commands.front(), log.start_lengths);
  for (const LoggedCommand& c : log.commands) {
    const auto it = c.input_seq >= 0 ? log.samples.find(c.input_seq) : log.samples.end();
    replayer.step(core, c, it == log.samples.end() ? nullptr : &it->second, r, each);
  }
  return r;
}

}  // namespace motioncue
