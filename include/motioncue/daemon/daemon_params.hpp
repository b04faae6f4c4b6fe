#pragma once
/// \file
/// The daemon's own settings: transport, motion-base timing and input checks. The
/// `[daemon]` table of the engine TOML (config/motioncue.toml; keys in docs/config.md).

#include <optional>
#include <string>

#include "motioncue/engine/engine_params.hpp"
#include "motioncue/param_error.hpp"

namespace motioncue {

struct DaemonParams {
  std::string lcm_url = "udpm://239.255.76.67:7667?ttl=0";
  std::string vehicle_channel = "MOTIONCUE_VEHICLE_STATE";
  std::string actuator_channel = "MOTIONCUE_ACTUATORS";
  std::string status_channel = "MOTIONCUE_STATUS";
  std::string command_channel = "MOTIONCUE_COMMAND";
  double status_rate = 50.0;         ///< Hz
  double engage_time = 3.0;          ///< s, park position → neutral (minimum-jerk ramp)
  double park_time = 3.0;            ///< s, current position → park position
  double park_length = 0.0;          ///< m, every leg at park (0: L_min + guard margin + 5 mm)
  double input_fade_after = 0.1;     ///< s without a sane sample: the cue washes to neutral
  double input_fade_time = 1.0;      ///< s, duration of a fade out or in
  double input_park_after = 1.0;     ///< s without a sane sample: FAULT (parks, latches)
  int deadline_misses_to_fault = 20; ///< missed deadlines in a row that park the platform
  int engine_errors_to_fault = 10;   ///< engine error ticks in a row that park the platform
  double max_accel = 50.0;           ///< m/s², a sample beyond is rejected (not clamped)
  double max_angular_rate = 10.0;    ///< rad/s
  double max_angular_accel = 200.0;  ///< rad/s²
  double max_speed = 150.0;          ///< m/s
  int realtime_priority = 80;        ///< SCHED_FIFO priority asked for (0: do not ask)

  /// Checks everything against the engine's parameters (the guard's usable stroke, the leg
  /// limits, the tick); the field names the member. (Loaded and checked with the engine
  /// file by motioncue/config/daemon_config.hpp.)
  static std::optional<ParamError> validate(const DaemonParams& d, const EngineParams& e);
  /// The default park length for `e`: 5 mm above the bottom of the usable stroke.
  static double default_park_length(const EngineParams& e) noexcept {
    return e.guard.usable_stroke_min(e.platform.limits) + 0.005;
  }
};

}  // namespace motioncue
