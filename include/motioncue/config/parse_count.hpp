#pragma once
/// \file
/// How many times this process has parsed a configuration file: a load parses each file
/// once (the tests hold it to that), and a caller can see what a load read.

#include <filesystem>

namespace motioncue {

/// Parses of `file` so far (0 if never parsed).
long toml_parse_count(const std::filesystem::path& file);

}  // namespace motioncue
