#pragma once
// Sub-commands of the motioncue tool. Each registers itself on the CLI11 app.

#include <CLI/CLI.hpp>

#include <string>

#include "motioncue/engine/engine_config.hpp"

namespace motioncue::app {

void add_platform_commands(CLI::App& app);
/// `exit_code` receives the command's exit status.
void add_replay_command(CLI::App& app, int& exit_code);
/// The Objective Motion Cueing Test (omct_command.cpp).
void add_omct_command(CLI::App& app, int& exit_code);

/// Resolves --config (empty: the shipped default engine configuration).
std::string engine_config_path(const std::string& given);

/// The engine options that replay and omct share: --config and the plant overrides
/// --plant, --integrator, --load-model (engine_options.cpp). Empty: as configured.
struct EngineOptions {
  std::string config, plant, integrator, load_model;
};
void add_engine_options(CLI::App& command, EngineOptions& options);
/// Loads the configuration (throws ConfigError) and applies the overrides.
EngineConfig load_engine_config(const EngineOptions& options);

/// Resolves --platform (empty: the shipped default).
std::string platform_path(const std::string& given);

}  // namespace motioncue::app
