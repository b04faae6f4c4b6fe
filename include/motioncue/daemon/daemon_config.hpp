#pragma once
/// \file
/// The daemon's configuration: the engine TOML (config/motioncue.toml) with its `[daemon]`
/// table, read with the configuration layer's reader, the engine file parsed once for both.
/// Configuration time only: throws ConfigError naming file, line, key, value and range.

#include <filesystem>

#include "motioncue/config/engine_config.hpp"
#include "motioncue/daemon/daemon_params.hpp"

namespace motioncue {

struct DaemonConfig {
  EngineConfig engine;
  DaemonParams daemon;
};

/// Reads the engine file, every file it names, and its [daemon] table (all keys optional;
/// the defaults of DaemonParams), and checks the daemon's settings against the engine's.
DaemonConfig load_daemon_config(const std::filesystem::path& engine_file);

}  // namespace motioncue
