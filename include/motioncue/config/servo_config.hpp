#pragma once
/// \file
/// Loading a servo file (config/servo/*.toml, keys in docs/config.md): the PID gains and
/// feedforward switches of the leg servo, and the numerical settings of the hydraulic
/// plant that the servo loop runs against. Configuration time only: throws ConfigError
/// naming file, line, key, value and range.

#include <filesystem>

#include "motioncue/param_error.hpp"
#include "motioncue/servo/servo_config.hpp"

namespace motioncue {

/// Reads and validates a servo file. A file that fails any check never yields a config.
ServoConfig load_servo_config(const std::filesystem::path& file);

}  // namespace motioncue
