#pragma once
/// \file
/// Loading a platform description (config/platforms/*.toml, keys in docs/config.md).
/// Configuration time only: throws ConfigError naming file, line, key, value and range.

#include <filesystem>

#include "motioncue/param_error.hpp"
#include "motioncue/platform_model.hpp"

namespace motioncue {

/// Reads and validates the geometry, limits, inertia and friction of a platform file.
/// A file that fails any check never yields parameters.
PlatformParams load_platform_params(const std::filesystem::path& file);

/// load_platform_params followed by the PlatformModel checks (neutral pose inside the
/// limits, legs not crossing, non-singular), each reported with its key's line.
PlatformModel load_platform(const std::filesystem::path& file);

}  // namespace motioncue
