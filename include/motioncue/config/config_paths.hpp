#pragma once
/// \file
/// Where the shipped configuration lives, so that the tools work from any folder.

#include <filesystem>

namespace motioncue {

/// The shipped config folder: $MOTIONCUE_CONFIG_DIR if set, else <exe>/../share/motioncue/config
/// (the install prefix, and the build tree, which mirrors it). Throws ConfigError when
/// none exists.
std::filesystem::path default_config_dir();

/// default_config_dir() / relative, checked to exist.
std::filesystem::path default_config_file(const std::filesystem::path& relative);

}  // namespace motioncue
