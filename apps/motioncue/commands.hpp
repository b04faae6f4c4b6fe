#pragma once
// Sub-commands of the motioncue tool. Each registers itself on the CLI11 app.

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "motioncue/config/engine_config.hpp"

namespace motioncue::app {

void add_platform_commands(CLI::App& app);
/// `exit_code` receives the command's exit status.
void add_replay_command(CLI::App& app, int& exit_code);
/// The Objective Motion Cueing Test (omct_command.cpp).
void add_omct_command(CLI::App& app, int& exit_code);
/// Loads configurations and builds their engines, reporting every error (check_command.cpp).
void add_check_command(CLI::App& app, int& exit_code);

/// Resolves --config (empty: the shipped default engine configuration).
std::string engine_config_path(const std::string& given);

/// The engine options that replay and omct share: --config and the plant overrides
/// --plant, --integrator, --load-model (engine_options.cpp). Empty: as configured.
struct EngineOptions {
  std::vector<std::string> configs;  ///< --config; several only where `several` was allowed
  std::string plant, integrator, load_model;
  const std::string& config() const { static const std::string none; return configs.empty() ? none : configs.front(); }
};
/// `several`: --config may be repeated (a comparison of configurations).
void add_engine_options(CLI::App& command, EngineOptions& options, bool several = false);
/// Loads --config number `index` (throws ConfigError) and applies the overrides.
EngineConfig load_engine_config(const EngineOptions& options, std::size_t index = 0);

/// Resolves --platform (empty: the shipped default).
std::string platform_path(const std::string& given);

}  // namespace motioncue::app
