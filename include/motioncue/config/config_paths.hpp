#pragma once
/// \file
/// Where the shipped configuration lives, so that the tools work from any folder.

#include <filesystem>

namespace motioncue {

/// The shipped config folder, the first that exists of:
///  1. $MOTIONCUE_CONFIG_DIR (if set, it must be a folder: a ConfigError otherwise);
///  2. <this program's folder>/../share/motioncue/config (the motioncue tools, installed or
///     in the build tree, which mirrors the install layout);
///  3. <the install prefix this library was configured for>/share/motioncue/config (a
///     vendor's own program linked against an installed motioncue).
/// Throws ConfigError naming the folders tried and what a caller can do instead (pass a
/// file to load_engine_config(), or set MOTIONCUE_CONFIG_DIR).
std::filesystem::path default_config_dir();

/// default_config_dir() / relative, checked to exist.
std::filesystem::path default_config_file(const std::filesystem::path& relative);

}  // namespace motioncue
