#pragma once
// Private: the pieces the whole-log reader (lcm_log.cpp) and the streaming replay
// (lcm_log_stream.cpp) share: decoding the logged messages, and one replayed command.

#include <optional>

#include "motioncue/daemon/lcm_log.hpp"

namespace motioncue::detail {

std::optional<VehicleState> decode_vehicle_state(const void* data, int size, double gravity, std::int64_t& seq);
std::optional<LoggedCommand> decode_actuator_command(const void* data, int size);
/// The lengths of an actuator_feedback_t whose lengths are valid.
std::optional<LegVector> decode_feedback_lengths(const void* data, int size);

/// Replays logged commands one at a time, holding the last vehicle sample as the daemon does.
struct LogReplayStep {
  VehicleState held;
  bool have = false;
  std::int64_t prev_tick = 0;
  bool first_tick = true;
  /// Before the first command: where the legs start (the logged feedback when the log starts parking).
  void start(MotionCore& core, const LoggedCommand& first, const std::optional<LegVector>& start_lengths);
  /// One command; `sample` is its input_seq's vehicle state (null: not in the log).
  void step(MotionCore& core, const LoggedCommand& c, const VehicleState* sample, LogReplayResult& r,
            const std::function<void(const EngineOutput&, double)>& each);
};

}  // namespace motioncue::detail
