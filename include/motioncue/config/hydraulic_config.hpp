#pragma once
/// \file
/// Loading the actuators' hydraulic parameters: the `[hydraulics]` table of a platform
/// file (config/platforms/*.toml, keys in docs/config.md), beside the geometry; the end
/// stops come from the same file's `[limits]` stroke. Configuration time only: throws
/// ConfigError naming file, line, key, value and range.

#include <filesystem>
#include <optional>

#include "motioncue/hydraulics/hydraulic_params.hpp"
#include "motioncue/param_error.hpp"

namespace motioncue {

/// Reads and validates `[hydraulics]` (the rest of the file is validated by
/// load_platform_params first). A file that fails any check never yields parameters.
HydraulicParams load_hydraulic_params(const std::filesystem::path& platform_file);

/// The same when the file has a `[hydraulics]` table, else nothing (a platform described
/// for its kinematics and dynamics only). Either way the whole file is validated.
std::optional<HydraulicParams> load_hydraulic_params_if_present(const std::filesystem::path& platform_file);

}  // namespace motioncue
