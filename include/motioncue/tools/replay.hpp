#pragma once
/// \file
/// The engine run offline on a recorded or scripted drive, with a report a motion engineer
/// can judge: DIR/timeseries.csv or timeseries.h5 (per tick), DIR/summary.json and PNG
/// figures reproducing the thesis's Fig. 4-3 to 4-18 (docs/replay.md). The drive is
/// streamed: memory does not depend on its length. Offline; throws on bad input. Output is
/// written to a temporary folder and moved into DIR only when the run succeeded, so a run
/// that fails halfway leaves no half-written file posing as a result.

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "motioncue/config/drive_limits.hpp"
#include "motioncue/config/engine_config.hpp"
#include "motioncue/engine/engine.hpp"
#include "motioncue/perception/perception_error.hpp"
#include "motioncue/tools/timeseries.hpp"
#include "motioncue/vehicle/vehicle_state_source.hpp"

namespace motioncue::report {

struct ReplayInput {
  std::string name;                  ///< shown in titles and summary
  std::string source;                ///< file it came from
  /// Opens the drive's stream, one state per engine tick (each run opens its own). Empty:
  /// `states` is the drive.
  std::function<std::unique_ptr<VehicleStateSource>()> open;
  std::vector<VehicleState> states;  ///< one per engine tick (a short drive given in memory)
};

struct ReplayOptions {
  std::filesystem::path out_dir;
  int decimate = 1;          ///< write every n-th tick to the time series (≥ 1)
  bool figures = true;       ///< draw the PNGs (gnuplot)
  bool progress = true;      ///< a progress bar on stderr when it is a terminal
  TimeseriesFormat format = TimeseriesFormat::Csv;  ///< timeseries.csv or timeseries.h5
  int hdf5_deflate = 1;      ///< timeseries.h5's shuffle + deflate level, 0 (none: fastest) to 9
};

/// The figures of summary.json.
struct ReplaySummary {
  std::string name;
  double duration_s = 0.0;
  long ticks = 0;
  double max_leg_length_error_m = 0.0;   ///< |actual − commanded| leg length
  double max_position_error_m = 0.0;     ///< actual vs commanded {P} origin, per axis
  double max_angle_error_rad = 0.0;      ///< rotation angle between actual and commanded attitude
  double min_stroke_margin_m = 1e9;      ///< commanded length to the nearest stroke end
  double max_leg_force_N = 0.0;          ///< max |F| (inverse dynamics)
  double peak_hydraulic_power_W = 0.0;   ///< P_s·Σ|Q_L| (plant on)
  double guard_active_s = 0.0;
  /// Cueing ticks whose commanded motion was the FK of the guard's legs instead of the
  /// washout's request (the guard acted, or its error was still decaying after it did).
  long command_from_legs_ticks = 0;
  double first_guard_active_s = -1.0;    ///< time of the guard's first tick, −1 if none (1 ms: the start was a step)
  /// Ticks on which the input conditioning held a new sample's axis as an isolated spike.
  long input_spike_ticks = 0;
  long pump_exceeded_ticks = 0;          ///< ticks whose flow or supply power exceeded the pump's rating
  double first_pump_exceeded_s = -1.0;   ///< time of the first such tick, −1 if none
  double real_time_factor = 0.0;         ///< simulated time / wall time of the engine ticks
  double wall_time_s = 0.0;              ///< engine ticks only
  /// The whole run from the recorder's start to timeseries.csv closed: engine ticks, the
  /// scores and writing the time series (not the input's preparation, not the figures).
  double run_wall_time_s = 0.0;
  double run_real_time_factor = 0.0;     ///< simulated time / run_wall_time_s
  LegVector stroke_use = LegVector::Zero();  ///< fraction of each leg's stroke swept by the command
  /// Per leg, the largest excursion of the command from the neutral length as a fraction
  /// of the stroke available in that direction, max((L − L₀)/(L_max − L₀), (L₀ − L)/(L₀ − L_min)):
  /// 1 = at a stroke end (the guard keeps it below 1 − margin/(L_max − L₀)).
  LegVector peak_stroke_use = LegVector::Zero();
  /// Perceived vehicle vs simulator motion (evaluation/perception_error.hpp), on the
  /// actual motion (the commanded one when the plant is off).
  PerceptionScores perception;
  long status_counts[8] = {0, 0, 0, 0, 0, 0, 0, 0};  ///< ticks per EngineCode
  bool plant_enabled = true;
};

/// The summary's figures accumulated tick by tick, without files (ReplayRecorder's, and the
/// Python package's whole-drive call). add() does not allocate.
class ReplayScorer {
 public:
  ReplayScorer(const EngineConfig& config, std::string name);
  /// One tick's output and the wall time the tick took (s).
  void add(const EngineOutput& o, double step_seconds) noexcept;
  /// The summary so far; `run_wall_time_s`: the whole run's wall time (s).
  ReplaySummary summary(const Engine& engine, double run_wall_time_s) const;
  long ticks() const noexcept { return s_.ticks; }
  double engine_seconds() const noexcept { return engine_seconds_; }
  /// Engine time measured elsewhere (a loop timed as a whole), s.
  void add_engine_seconds(double s) noexcept { engine_seconds_ += s; }

 private:
  EngineConfig config_;
  ReplaySummary s_;
  double engine_seconds_ = 0.0;
  LegVector lmin_ = LegVector::Constant(1e9), lmax_ = LegVector::Constant(-1e9);
  double max_sin2_ = 0.0;  // the largest |skew part of R_actual R_commandᵀ|² so far (4 sin² of the angle)
  PerceptionErrorScorer perception_;
};

/// Feeds `source` to `engine` tick by tick (step(), then the MPC's inline solve), calling
/// `on_tick(output, step_seconds)` after each; with MPC preview, the MPC sees the recorded
/// future through a look-ahead window of the stream (constant memory). Returns the ticks run.
/// `time_ticks` false: no clock read per tick (two cost ~60 ns, 4 % of a plant-off tick), and
/// step_seconds is 0.
long run_drive(Engine& engine, const EngineConfig& config, VehicleStateSource& source,
               const std::function<void(const EngineOutput&, double)>& on_tick, bool time_ticks = true);

/// The drive of `motioncue replay --scenario PATH` (kind "scenario") or `--input PATH` (kind
/// "input": a vehicle CSV), streamed, sampled at the configuration's tick: the file's header and
/// first rows are checked here, before anything runs (ConfigError naming file and line). The
/// CSV reader's warnings go to `warnings` when given. The CLI and the Python package's
/// in-process replay (python -m motioncue.sweep) both build their drives here.
ReplayInput replay_input(const std::string& kind, const std::string& path, const EngineConfig& config,
                         const DriveLimits& limits = {}, std::vector<std::string>* warnings = nullptr);

/// Runs `input` through a fresh engine built from `config` and writes the report into
/// options.out_dir (created if needed). Returns the summary.
ReplaySummary run_replay(const EngineConfig& config, const ReplayInput& input, const ReplayOptions& options);

/// Writes the report of any sequence of engine ticks (the plain replay, the daemon's log
/// replay): record() each tick, then finish() moves the files into place. Destroyed
/// without finish(), it removes everything it wrote.
class ReplayRecorder {
 public:
  ReplayRecorder(const EngineConfig& config, std::string name, std::string source, std::size_t expected_ticks,
                 const ReplayOptions& options);
  ~ReplayRecorder();
  ReplayRecorder(const ReplayRecorder&) = delete;
  ReplayRecorder& operator=(const ReplayRecorder&) = delete;

  /// One tick's output and the wall time the tick took (s).
  void record(const EngineOutput& o, double step_seconds);
  /// Writes summary.json and the figures and moves everything into options.out_dir.
  ReplaySummary finish(const Engine& engine);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace motioncue::report
