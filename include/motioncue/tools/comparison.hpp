#pragma once
/// \file
/// A comparison of several replays (configurations × drives, `motioncue replay --config A
/// --config B --scenario ...`): `comparison.md`, the perception and workspace figures of every
/// run and each configuration's mean error index over the drives, and `comparison.png`, the
/// error index and the false-cue time per drive, a bar per configuration (gnuplot).

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "motioncue/tools/replay.hpp"

namespace motioncue::report {

/// One run of a comparison.
struct ComparisonRun {
  std::string config;                    ///< the configuration's label (its report folder)
  std::string drive;                     ///< the drive's name (its report folder)
  std::optional<ReplaySummary> summary;  ///< none: the run failed (its error was reported)
};

/// comparison.md's text: a row per run (the drives in the order given, each with the
/// configurations in theirs), then each configuration's mean error index over the drives
/// ("–" where one of its runs failed).
std::string comparison_markdown(const std::vector<ComparisonRun>& runs);

/// Writes `dir`/comparison.md (a temporary file renamed: never half-written) and, with
/// `figures`, `dir`/comparison.png with the gnuplot script and data beside it
/// (comparison.gp, comparison.dat); without, removes an earlier run's comparison.png.
/// Returns an empty string, or what went wrong with the figure (the table is written
/// first). Throws std::runtime_error when the table cannot be written.
std::string write_comparison(const std::filesystem::path& dir, const std::vector<ComparisonRun>& runs, bool figures);

}  // namespace motioncue::report
