#pragma once
// Private: the replay's figures, drawn by gnuplot from timeseries.csv.

#include <filesystem>
#include <string>
#include <vector>

#include "motioncue/config/engine_config.hpp"
#include "motioncue/tools/replay.hpp"
#include "motioncue/tools/timeseries.hpp"

namespace motioncue::report {

/// Writes figures.gp into `dir` (which holds plotdata.csv, a thinned copy of the time
/// series) and runs gnuplot; returns an empty string or what went wrong.
std::string draw_replay_figures(const std::filesystem::path& dir, const ReplaySummary& s, const EngineConfig& config);

}  // namespace motioncue::report
