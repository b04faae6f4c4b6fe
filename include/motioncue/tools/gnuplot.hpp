#pragma once
/// \file
/// Figures are drawn with gnuplot (pngcairo), the one plotting tool of the project.
/// Offline only.

#include <filesystem>
#include <string>

namespace motioncue::report {

/// True if `gnuplot --version` can be started from PATH and succeeds.
bool gnuplot_available();

/// Writes `script` to `script_path` and runs gnuplot on it with the script's folder as the
/// working directory (posix_spawnp: safe from a multi-threaded program). gnuplot's messages
/// go to `script_path`.log, removed on success. Returns an empty string on success, else what
/// went wrong (not installed, cannot start, its exit status and the first lines of its
/// messages, the log kept).
std::string run_gnuplot(const std::filesystem::path& script_path, const std::string& script);

/// Escapes a string for a gnuplot double-quoted literal.
std::string gp_quote(const std::string& s);

}  // namespace motioncue::report
