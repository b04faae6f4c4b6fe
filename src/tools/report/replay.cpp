#include "motioncue/config/scenario_config.hpp"
#include "motioncue/config/vehicle_csv.hpp"
#include "motioncue/cueing/mpc_cueing.hpp"
#include "motioncue/detail/flush_subnormals.hpp"
#include "motioncue/hydraulics/capacity_monitor.hpp"
#include "motioncue/param_error.hpp"
#include "motioncue/platform_model.hpp"
#include "motioncue/tools/replay.hpp"

#include <unistd.h>

#include <cmath>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "motioncue/tools/gnuplot.hpp"
#include "motioncue/vehicle/angular_acceleration.hpp"
#include "motioncue/vehicle/input_conditioning.hpp"
#include "tools/report/figures.hpp"
#include "tools/report/json_writer.hpp"

namespace motioncue::report {

namespace fs = std::filesystem;

namespace {

// The list of the files a report wrote, in its folder (see ReplayRecorder::finish).
constexpr const char* kManifest = ".motioncue-report";

}  // namespace

// The progress line of a long replay. In a named namespace: ReplayRecorder::Impl, a class
// of external linkage, has one as a member.
namespace replay_detail {

class Progress {
 public:
  Progress() = default;
  Progress(bool enabled, double total) : enabled_(enabled && ::isatty(2)), total_(total) {}
  void update(double done, double rtf) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (!started_) {
      start_ = last_ = now;
      started_ = true;
    }
    if (now - start_ < std::chrono::seconds(1) || now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    shown_ = true;
    const int width = 30, filled = int(width * done / total_);
    std::fprintf(stderr, "\r[%-*s] %3.0f%%  %.1f / %.1f s simulated, %.0fx real time ", width,
                 std::string(std::size_t(std::max(0, filled)), '#').c_str(), 100.0 * done / total_, done, total_, rtf);
  }
  ~Progress() {
    if (shown_) std::fputs("\r\033[K", stderr);
  }

 private:
  bool enabled_ = false;
  double total_ = 1.0;
  bool started_ = false, shown_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace replay_detail
using replay_detail::Progress;

ReplayScorer::ReplayScorer(const EngineConfig& c, std::string name)
    : config_(c),
      // Perception error; the engine's vestibular models use the thesis's Tables 3-1, 3-2.
      perception_(PerceptionReference::from_models(OtolithParams{}, CanalParams{}, Vector3(0.0, 0.0, c.washout.gravity)),
                  c.dt) {
  s_.name = std::move(name);
  s_.plant_enabled = c.plant_enabled;
}

void ReplayScorer::add(const EngineOutput& o, double step_seconds) noexcept {
  // The engine's output holds no subnormals, but the squares and co-moments of small errors
  // (below 1.5e-154) underflow into them; flushed as in Engine::step.
  const detail::FlushSubnormals ftz;
  ReplaySummary& s = s_;
  engine_seconds_ += step_seconds;
  s.status_counts[int(o.status.code)] += 1;
  if ((o.status.flags & kEngineGuardActive) && s.first_guard_active_s < 0.0) s.first_guard_active_s = o.time;
  if (o.status.flags & kEngineInputSpike) ++s.input_spike_ticks;
  if (o.status.flags & kEnginePumpExceeded) {
    if (s.pump_exceeded_ticks++ == 0) s.first_pump_exceeded_s = o.time;
  }
  s.max_leg_length_error_m = std::max(s.max_leg_length_error_m, (o.plant.length - o.legs_command.length).cwiseAbs().maxCoeff());
  s.max_position_error_m =
      std::max(s.max_position_error_m, (o.actual.pose.p_NoPo_B - o.command.pose.p_NoPo_B).cwiseAbs().maxCoeff());
  {
    // The angle (a log map: acos, sin) only where it may be a new largest: |w|, w the skew part
    // of R, is 2 sin θ, increasing with θ up to 90° (trace >= 1); the slack of 1e-6 is far
    // beyond rounding, so the maximum is the one every tick's angle would give. w = 0 below
    // 90° is θ = 0.
    const Matrix3 R = o.actual.pose.R_BP * o.command.pose.R_BP.transpose();
    const double q = Vector3(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1)).squaredNorm();
    if (R.trace() < 1.0 || (q > 0.0 && q >= max_sin2_ * (1.0 - 1e-6)))
      s.max_angle_error_rad = std::max(s.max_angle_error_rad, vector_from_rotation(R).norm());
    max_sin2_ = std::max(max_sin2_, q);
  }
  s.min_stroke_margin_m = std::min(s.min_stroke_margin_m, o.stroke_margin);
  s.max_leg_force_N = std::max(s.max_leg_force_N, o.force.cwiseAbs().maxCoeff());
  lmin_ = lmin_.cwiseMin(o.legs_command.length);
  lmax_ = lmax_.cwiseMax(o.legs_command.length);
  perception_.add(o.perceived_vehicle, o.perceived_simulator);
  ++s.ticks;
}

ReplaySummary ReplayScorer::summary(const Engine& engine, double run_wall_time_s) const {
  ReplaySummary s = s_;
  const auto& lim = engine.platform().limits();
  s.duration_s = double(s.ticks) * config_.dt;
  s.guard_active_s = double(engine.guard_active_ticks()) * config_.dt;
  s.command_from_legs_ticks = engine.command_from_legs_ticks();
  s.wall_time_s = engine_seconds_;
  s.real_time_factor = engine_seconds_ > 0 ? s.duration_s / engine_seconds_ : 0.0;
  s.run_wall_time_s = run_wall_time_s;
  s.run_real_time_factor = s.run_wall_time_s > 0 ? s.duration_s / s.run_wall_time_s : 0.0;
  s.peak_hydraulic_power_W = config_.plant_enabled ? engine.capacity().peak_supply_power : 0.0;
  s.stroke_use = (lmax_ - lmin_) / (lim.leg_length_max - lim.leg_length_min);
  const LegVector& L0 = engine.platform().neutral_lengths();
  for (Eigen::Index k = 0; k < Eigen::Index(kLegs); ++k)
    s.peak_stroke_use[k] = std::max((lmax_[k] - L0[k]) / (lim.leg_length_max - L0[k]),
                                    (L0[k] - lmin_[k]) / (L0[k] - lim.leg_length_min));
  s.perception = perception_.scores();
  return s;
}

struct ReplayRecorder::Impl {
  EngineConfig config;
  ReplayOptions options;
  ReplayInput meta;  // name and source (no states)
  fs::path tmp;
  std::unique_ptr<TimeseriesWriter> ts, pd;
  std::vector<double> row = std::vector<double>(timeseries_width());
  std::size_t plot_every = 1, i = 0;
  ReplayScorer scorer;
  Progress progress;
  bool finished = false;
  std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();

  Impl(const EngineConfig& c, std::string name, std::string source, std::size_t expected, const ReplayOptions& o)
      : config(c), options(o), scorer(c, name), progress(o.progress, double(expected) * c.dt) {
    if (options.decimate < 1) throw std::invalid_argument("--decimate must be >= 1");
    meta.name = std::move(name);
    meta.source = std::move(source);
    fs::create_directories(options.out_dir);
    // Everything goes into a private temporary folder first.
    tmp = options.out_dir / (".motioncue-partial-" + std::to_string(::getpid()) + "-" + meta.name);
    fs::remove_all(tmp);
    fs::create_directories(tmp);
    const fs::path file = tmp / timeseries_file_name(options.format);
    if (options.format == TimeseriesFormat::Hdf5) {
      Hdf5Options h;
      h.tick_s = c.dt;
      h.decimate = options.decimate;
      h.deflate_level = options.hdf5_deflate;
      h.attributes = {{"name", meta.name}, {"source", meta.source}, {"config", c.file.string()},
                      {"plant", c.plant_enabled ? to_string(c.servo.plant.integrator) : "off"}};
      ts = make_hdf5_timeseries_writer(file, h);
    } else {
      ts = make_csv_timeseries_writer(file);
    }
    // The figures read a thinned copy (~2000 rows): gnuplot re-parses its file for every
    // curve, so a ten-hour drive plots as fast as a minute's.
    plot_every = std::max<std::size_t>(1, expected / 2000);
    if (options.figures) pd = make_csv_timeseries_writer(tmp / "plotdata.csv");
  }
  ~Impl() {
    ts.reset();
    pd.reset();
    std::error_code ec;
    if (!finished) fs::remove_all(tmp, ec);
  }
};

ReplayRecorder::ReplayRecorder(const EngineConfig& config, std::string name, std::string source,
                               std::size_t expected_ticks, const ReplayOptions& options)
    : impl_(std::make_unique<Impl>(config, std::move(name), std::move(source), expected_ticks, options)) {}

ReplayRecorder::~ReplayRecorder() = default;

void ReplayRecorder::record(const EngineOutput& o, double step_seconds) {
  Impl& d = *impl_;
  d.scorer.add(o, step_seconds);
  const bool to_ts = d.i % std::size_t(d.options.decimate) == 0, to_pd = d.pd && d.i % d.plot_every == 0;
  if (to_ts || to_pd) timeseries_row(o, d.row.data());
  if (to_ts) d.ts->write(d.row.data());
  if (to_pd) d.pd->write(d.row.data());
  if ((d.i & 1023) == 0)
    d.progress.update(o.time, d.scorer.engine_seconds() > 0 ? o.time / d.scorer.engine_seconds() : 0.0);
  ++d.i;
}

ReplaySummary ReplayRecorder::finish(const Engine& engine) {
  Impl& d = *impl_;
  d.ts->close();
  const ReplaySummary s =
      d.scorer.summary(engine, std::chrono::duration<double>(std::chrono::steady_clock::now() - d.started).count());
  write_summary_json(d.tmp / "summary.json", s, d.config, d.meta, engine);
  if (d.pd) {
    d.pd->close();
    d.pd.reset();
    const std::string err = draw_replay_figures(d.tmp, s, d.config);
    if (!err.empty()) std::fprintf(stderr, "motioncue: warning: figures not drawn: %s\n", err.c_str());
    fs::remove(d.tmp / "plotdata.csv");
  }
  // Success. An earlier report in this folder lists its files in its manifest; those this
  // run does not write (its figures, under --no-figures) would pose as this run's results
  // and are removed. Only names that manifest lists are touched, never a user's own files.
  const fs::path& out = d.options.out_dir;
  for (const auto& e : fs::directory_iterator(d.tmp))  // checked before anything changes
    if (fs::is_directory(out / e.path().filename()))
      throw std::runtime_error((out / e.path().filename()).string() +
                               " is a folder; the report's file of that name would replace it");
  {
    std::string names;
    for (const auto& e : fs::directory_iterator(d.tmp)) names += e.path().filename().string() + "\n";
    std::ofstream m(d.tmp / kManifest);
    m << names;
    if (!m) throw std::runtime_error("cannot write " + (d.tmp / kManifest).string());
  }
  {
    std::ifstream m(out / kManifest);
    for (std::string n; std::getline(m, n);) {
      const bool plain = !n.empty() && n.find('/') == std::string::npos && n != "." && n != ".." && n != kManifest;
      if (plain && !fs::exists(d.tmp / n) && fs::is_regular_file(out / n)) fs::remove(out / n);
    }
  }
  for (const auto& e : fs::directory_iterator(d.tmp)) {
    const fs::path dst = out / e.path().filename();
    fs::remove(dst);
    fs::rename(e.path(), dst);
  }
  fs::remove_all(d.tmp);
  d.finished = true;
  return s;
}

namespace {

// A drive's states with a look-ahead window for the MPC's preview: the states of ticks
// [tick, tick + window) are in memory, never more. With `preview`, each state's head
// motion as the cueing will get it (through the same input conditioning, run over the
// states in order as they are read: deterministic, so the engine's own conditioning gives
// these same values when it reaches them).
class Lookahead {
 public:
  Lookahead(VehicleStateSource& source, std::size_t window, const EngineConfig& config, bool preview)
      : source_(source),
        config_(config),
        preview_(preview),
        ring_(std::max<std::size_t>(1, window)),
        heads_(preview ? ring_.size() : 0),
        conditioning_(config.input, config.dt, config.washout.gravity) {}
  // The state of tick `tick` (1-based, in order); false at the end of the drive.
  bool at(long tick, const VehicleState*& v) {
    const std::size_t idx = std::size_t(tick - 1), w = ring_.size();
    while (!exhausted_ && end_ < idx + w) {
      VehicleState& s = ring_[end_ % w];
      if (source_.next(s)) {
        if (preview_) {
          VehicleState c = s;
          if (!c.has_angular_acceleration) c.dw_IV_V = dw_.update(c);
          heads_[end_ % w] = head_motion(conditioning_.step(c), config_.vehicle.p_VoH_V, config_.washout.gravity);
        }
        ++end_;
      } else {
        exhausted_ = true;
      }
    }
    if (idx >= end_) return false;
    v = &ring_[idx % w];
    return true;
  }
  // The conditioned head motion of a later tick (false beyond the drive or the window).
  bool peek(long tick, HeadMotion& head) const {
    if (tick < 1 || !preview_) return false;
    const std::size_t idx = std::size_t(tick - 1);
    if (idx >= end_ || idx + ring_.size() < end_) return false;
    head = heads_[idx % ring_.size()];
    return true;
  }

 private:
  VehicleStateSource& source_;
  const EngineConfig& config_;
  bool preview_;
  std::vector<VehicleState> ring_;
  std::vector<HeadMotion> heads_;
  AngularAccelerationEstimate dw_;
  InputConditioning conditioning_;
  std::size_t end_ = 0;  // states read so far
  bool exhausted_ = false;
};

// A drive held in memory as a source.
class StatesSource final : public VehicleStateSource {
 public:
  explicit StatesSource(const std::vector<VehicleState>& states) : states_(states) {}
  bool next(VehicleState& v) override {
    if (i_ >= states_.size()) return false;
    v = states_[i_++];
    return true;
  }
  std::size_t expected_ticks() const override { return states_.size(); }

 private:
  const std::vector<VehicleState>& states_;
  std::size_t i_ = 0;
};

}  // namespace

long run_drive(Engine& engine, const EngineConfig& config, VehicleStateSource& source,
               const std::function<void(const EngineOutput&, double)>& on_tick, bool time_ticks) {
  MpcCueing* mpc = engine.mpc();
  const bool preview = mpc && config.mpc.prediction == MpcPrediction::Preview;
  // The preview reaches at most one horizon past the plan's apply tick (request + delay,
  // delay < one step): two horizons and two steps of look-ahead cover it.
  const std::size_t window =
      preview ? std::size_t(std::ceil((2.0 * config.mpc.horizon_steps() * config.mpc.step + 2.0 * config.mpc.step) /
                                      config.dt)) + 16
              : 1;
  Lookahead ahead(source, window, config, preview);
  if (preview) {
    // Preview: the MPC sees the recorded future of the drive (tick t is sample t − 1), as
    // the cueing will get it.
    mpc->set_preview([&ahead](long tick, HeadMotion& head) { return ahead.peek(tick, head); });
  }
  using clock = std::chrono::steady_clock;
  // One subnormal-flush scope over the whole loop: the engine's own scope per tick, and the
  // scorer's, then find the mode set and write nothing (detail/flush_subnormals.hpp). The
  // engine's numbers are the same; the preview's conditioning of the recorded future, outside
  // the engine, now flushes as the engine's conditioning does.
  const detail::FlushSubnormals ftz;
  long tick = 0;
  for (const VehicleState* v = nullptr; ahead.at(tick + 1, v);) {
    ++tick;
    const auto t0 = time_ticks ? clock::now() : clock::time_point{};
    engine.step(*v);
    engine.solve_cueing();  // the MPC's solve, inline (its plan applies `delay` ticks later, as in the daemon)
    on_tick(engine.output(), time_ticks ? std::chrono::duration<double>(clock::now() - t0).count() : 0.0);
  }
  if (preview) mpc->set_preview({});
  return tick;
}

ReplayInput replay_input(const std::string& kind, const std::string& path, const EngineConfig& c,
                         const DriveLimits& limits, std::vector<std::string>* warnings) {
  ReplayInput in;
  in.source = path;
  in.name = fs::path(path).stem().string();
  if (in.name.empty() || in.name.front() == '.')  // the stem names the report folder
    throw ConfigError(path, 0, "", "the file's name \"" + in.name + "\" cannot name a report folder; rename the file");
  const double dt = c.dt;
  if (kind == "scenario") {
    const Scenario s = load_scenario(path, dt, limits);
    in.name = s.name;
    const HalfCarParams car = c.vehicle.half_car;
    in.open = [s, car, dt] { return std::make_unique<ScenarioStates>(s, car, dt); };
  } else if (kind == "input") {
    const VehicleCsvOptions options{c.washout.gravity, c.input.max_sample_gap, limits};
    std::vector<std::string> w;
    VehicleCsvReader check(path, dt, options, &w);
    if (warnings) warnings->insert(warnings->end(), w.begin(), w.end());
    in.open = [path, dt, options] { return std::make_unique<VehicleCsvReader>(path, dt, options); };
  } else {
    throw ConfigError(path, 0, "", "drive kind \"" + kind + "\" is neither \"scenario\" (a scenario TOML) nor \"input\" (a vehicle CSV)");
  }
  return in;
}

ReplaySummary run_replay(const EngineConfig& config, const ReplayInput& input, const ReplayOptions& options) {
  std::unique_ptr<VehicleStateSource> source =
      input.open ? input.open() : std::make_unique<StatesSource>(input.states);
  if (source->expected_ticks() == 0) throw ConfigError(input.source, 0, "", "no vehicle samples to replay");
  ReplayRecorder rec(config, input.name, input.source, source->expected_ticks(), options);
  Engine engine(config);
  run_drive(engine, config, *source, [&rec](const EngineOutput& o, double took) { rec.record(o, took); });
  return rec.finish(engine);
}

}  // namespace motioncue::report
