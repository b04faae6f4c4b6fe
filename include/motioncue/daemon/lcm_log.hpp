#pragma once
/// \file
/// Reading an lcm-logger file of the daemon's traffic and replaying it: every logged
/// actuator command names the vehicle sample held that tick (input_seq), its motion-base
/// state and cue gain, so the daemon's MotionCore, run again on the same samples, must
/// reproduce the logged commands. Offline; throws on bad files.

#include <filesystem>
#include <functional>
#include <istream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "motioncue/daemon/input_conditioner.hpp"
#include "motioncue/daemon/motion_core.hpp"

namespace motioncue {

struct LoggedCommand {
  std::int64_t tick = 0, input_seq = -1;
  BaseState state = BaseState::Parked;
  double cue_gain = 0.0;
  LegVector length = LegVector::Zero(), velocity = LegVector::Zero(), force = LegVector::Zero();
  bool plant_on = false;
  LegVector actual_length = LegVector::Zero(), load_pressure = LegVector::Zero();
};

struct LcmLog {
  std::map<std::int64_t, VehicleState> samples;  ///< vehicle_state_t by seq (time = utime in s)
  std::vector<LoggedCommand> commands;           ///< actuator_command_t in log order
  /// The last actuator_feedback_t lengths before the first command (a start from feedback).
  std::optional<LegVector> start_lengths;
  long decode_errors = 0;
};

/// Reads the vehicle states and actuator commands of a log (channels as in `params`). Vehicle
/// states of today's vehicle_state_t and of round 1's (package motioncue_v1, the fingerprint
/// before the round-2 schema change) are both read; a specific force is turned into the
/// acceleration with `gravity` (m/s²).
/// The file is read with our own reader of lcm-logger's format (not LCM's, which allocates
/// what a header claims): every event header is checked against the bytes left before
/// anything is read, events of other channels are skipped unread, and a truncated or corrupt
/// log is a ConfigError naming the byte offset. Commands with an unknown motion-base state
/// or a cue gain outside [0, 1] are undecodable (counted in decode_errors).
LcmLog read_lcm_log(const std::filesystem::path& file, const DaemonParams& params, double gravity = 9.81);
/// The same from a stream (seekable); `source` names it in messages.
LcmLog read_lcm_log(std::istream& in, const std::string& source, const DaemonParams& params, double gravity = 9.81);

struct LogReplayResult {
  long ticks = 0;            ///< commands replayed
  long tick_gaps = 0;        ///< ticks missing between consecutive logged commands
  long missing_samples = 0;  ///< commands whose input_seq is not in the log
  double max_length_diff = 0.0, max_velocity_diff = 0.0, max_force_diff = 0.0, max_actual_diff = 0.0;
};

/// Runs `core` (fresh: parked; or where the logged feedback put the legs when the log starts
/// parking from there) tick by tick on the logged states, gains
/// and samples and compares with the logged commands; `each` sees every tick's engine
/// output and the wall time its tick took (s).
LogReplayResult replay_lcm_log(MotionCore& core, const LcmLog& log,
                               const std::function<void(const EngineOutput&, double)>& each = {});

}  // namespace motioncue
