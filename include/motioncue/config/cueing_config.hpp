#pragma once
/// \file
/// Loading a washout tuning (config/cueing/*.toml; keys in docs/config.md).
/// Configuration time only: throws ConfigError naming file, line, key, value and range.

#include <filesystem>

#include "motioncue/cueing/washout_params.hpp"
#include "motioncue/param_error.hpp"

namespace motioncue {

WashoutParams load_washout_params(const std::filesystem::path& file);

}  // namespace motioncue
