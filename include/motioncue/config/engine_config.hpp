#pragma once
/// \file
/// One configuration for the whole pipeline: the engine TOML (config/motioncue.toml) names
/// the platform, cueing, vehicle and servo files by paths relative to itself and sets the
/// engine's own options. Configuration time only: throws ConfigError.

#include <filesystem>

#include "motioncue/engine/engine_params.hpp"
#include "motioncue/param_error.hpp"

namespace motioncue {

/// The Engine's parameters and the files they were read from.
struct EngineConfig : EngineParams {
  std::filesystem::path file;            ///< the engine TOML this came from (empty if built in code)
  std::filesystem::path platform_file, cueing_file, vehicle_file, servo_file;
};

/// Reads the engine TOML and every file it names (relative paths resolve against the
/// engine file's folder), each parsed once. Any error names the file, line and key.
EngineConfig load_engine_config(const std::filesystem::path& file);

/// The shipped default: default_config_dir()/motioncue.toml (config_paths.hpp says where
/// that is looked for).
std::filesystem::path default_engine_config_path();

}  // namespace motioncue
