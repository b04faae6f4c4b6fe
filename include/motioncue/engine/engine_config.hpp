#pragma once
/// \file
/// One configuration for the whole pipeline: the engine TOML (config/motioncue.toml) names
/// the platform, cueing, vehicle and servo files by paths relative to itself and sets the
/// engine's own options. Configuration time only: throws ConfigError.

#include <filesystem>
#include <optional>
#include <string>

#include "motioncue/cueing/washout_params.hpp"
#include "motioncue/engine/workspace_guard.hpp"
#include "motioncue/hydraulics/hydraulic_params.hpp"
#include "motioncue/io/servo_config.hpp"
#include "motioncue/io/vehicle_config.hpp"
#include "motioncue/platform_model.hpp"

namespace motioncue {

struct EngineConfig {
  std::filesystem::path file;            ///< the engine TOML this came from (empty if built in code)
  std::filesystem::path platform_file, cueing_file, vehicle_file, servo_file;
  PlatformParams platform;
  HydraulicParams hydraulics;            ///< the actuators as the servo's model knows them
  /// The digital twin's actuators when they differ from `hydraulics` (the `[twin]` table:
  /// "what if the real valve is 10 % weaker?"); empty: the twin is the model. The servo's
  /// feedforward keeps using `hydraulics`.
  std::optional<HydraulicParams> twin_hydraulics;
  ServoConfig servo;                     ///< PID, feedforward and the plant's numerical settings
  WashoutParams washout;
  VehicleParams vehicle;
  GuardParams guard;
  double dt = 1e-3;                      ///< s, the tick (1 kHz)
  /// true: the hydraulic plant runs (a digital twin: actual lengths from the plant);
  /// false: commanded lengths and feedforward forces only (a real motion base).
  bool plant_enabled = true;

  /// The hydraulic parameters the plant integrates.
  const HydraulicParams& plant_hydraulics() const noexcept { return twin_hydraulics ? *twin_hydraulics : hydraulics; }
};

/// Reads the engine TOML and every file it names (relative paths resolve against the
/// engine file's folder). Any error names the file, line and key.
EngineConfig load_engine_config(const std::filesystem::path& file);

/// The shipped default: default_config_dir()/motioncue.toml.
std::filesystem::path default_engine_config_path();

}  // namespace motioncue
