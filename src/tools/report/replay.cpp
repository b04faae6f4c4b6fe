#include "motioncue/cueing/mpc_cueing.hpp"
#include "motioncue/hydraulics/capacity_monitor.hpp"
#include "motioncue/param_error.hpp"
#include "motioncue/platform_model.hpp"
#include "motioncue/tools/replay.hpp"

#include <unistd.h>

#include <charconv>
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

// Columns of timeseries.csv (docs/replay.md). Every name carries its unit; write_row()
// writes them in this order.
const std::vector<std::string>& timeseries_columns() {
  static const std::vector<std::string> cols = [] {
    std::vector<std::string> h{"time_s", "status"};
    for (const char* c : {"ax_mps2", "ay_mps2", "az_mps2", "wx_radps", "wy_radps", "wz_radps", "speed_mps"}) h.push_back(c);
    for (const char* c : {"x_m", "y_m", "z_m", "roll_rad", "pitch_rad", "yaw_rad"}) h.push_back(c);
    for (const char* c : {"x_act_m", "y_act_m", "z_act_m", "roll_act_rad", "pitch_act_rad", "yaw_act_rad"}) h.push_back(c);
    for (const char* c : {"head_x_m", "head_y_m", "head_z_m"}) h.push_back(c);
    for (int i = 1; i <= int(kLegs); ++i) {
      const std::string l = "leg" + std::to_string(i);
      for (const char* c : {"_length_cmd_m", "_length_m", "_velocity_cmd_mps", "_force_N", "_current_mA", "_pressure_bar"})
        h.push_back(l + c);
    }
    for (const char* pre : {"", "perceived_"})
      for (const char* who : {"veh", "sim"}) {
        for (const char* ax : {"x", "y", "z"}) h.push_back(std::string(pre) + "f_" + who + "_" + ax + "_mps2");
        for (const char* ax : {"x", "y", "z"}) h.push_back(std::string(pre) + "w_" + who + "_" + ax + "_radps");
      }
    for (const char* c : {"tilt_pitch_rad", "tilt_roll_rad", "guard_active", "stroke_margin_m", "engine_flags"})
      h.push_back(c);
    return h;
  }();
  return cols;
}

namespace {

// The list of the files a report wrote, in its folder (see ReplayRecorder::finish).
constexpr const char* kManifest = ".motioncue-report";

void write_header(std::FILE* f) {
  std::string h;
  for (const auto& c : timeseries_columns()) h += (h.empty() ? "" : ",") + c;
  h += "\n";
  std::fputs(h.c_str(), f);
}

// ",%.9g" without printf's parsing and locale work: std::to_chars with a precision is
// specified to give printf's digits (a third of the time per number here).
void put(std::string& line, double v) {
  char b[40];
  b[0] = ',';
  const auto r = std::to_chars(b + 1, b + sizeof b, v, std::chars_format::general, 9);
  line.append(b, std::size_t(r.ptr - b));
}

void write_row(std::FILE* f, const EngineOutput& o, std::string& line) {
  line.clear();
  char b[64];
  line.append(b, std::size_t(std::snprintf(b, sizeof b, "%.3f,%d", o.time, int(o.status.code))));
  for (int k = 0; k < 3; ++k) put(line, o.vehicle.a_IVo_V[k]);
  for (int k = 0; k < 3; ++k) put(line, o.vehicle.w_IV_V[k]);
  put(line, o.vehicle.speed);
  const Vector6 qc = o.command.pose.xyzrpy(), qa = o.actual.pose.xyzrpy();
  for (int k = 0; k < kPoseAxes; ++k) put(line, qc[k]);
  for (int k = 0; k < kPoseAxes; ++k) put(line, qa[k]);
  for (int k = 0; k < 3; ++k) put(line, o.washout.p_head[k]);
  for (int i = 0; i < int(kLegs); ++i) {
    put(line, o.legs_command.length[i]);
    put(line, o.plant.length[i]);
    put(line, o.legs_command.velocity[i]);
    put(line, o.force[i]);
    put(line, o.valve_current[i] * 1e3);
    put(line, o.plant.pressure[i] * 1e-5);
  }
  for (const HeadMotion* h : {&o.vehicle_head, &o.simulator_head}) {
    for (int k = 0; k < 3; ++k) put(line, h->f_H[k]);
    for (int k = 0; k < 3; ++k) put(line, h->w_H[k]);
  }
  for (const Perceived* p : {&o.perceived_vehicle, &o.perceived_simulator}) {
    for (int k = 0; k < 3; ++k) put(line, p->f[k]);
    for (int k = 0; k < 3; ++k) put(line, p->w[k]);
  }
  put(line, o.washout.rpy_tilt.y());
  put(line, o.washout.rpy_tilt.x());
  line += (o.status.flags & kEngineGuardActive) ? ",1" : ",0";
  put(line, o.stroke_margin);
  line += ',';
  line += std::to_string(o.status.flags);
  line += '\n';
  std::fwrite(line.data(), 1, line.size(), f);
}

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

}  // namespace

struct ReplayRecorder::Impl {
  EngineConfig config;
  ReplayOptions options;
  ReplayInput meta;  // name and source (no states)
  fs::path tmp;
  std::FILE* ts = nullptr;
  std::FILE* pd = nullptr;
  std::vector<char> buffer = std::vector<char>(1 << 20);
  std::string line;
  std::size_t plot_every = 1, i = 0;
  double engine_seconds = 0.0;
  LegVector lmin = LegVector::Constant(1e9), lmax = LegVector::Constant(-1e9);
  // Perception error; the engine's vestibular models use the thesis's Tables 3-1, 3-2.
  PerceptionErrorScorer perception;
  ReplaySummary s;
  Progress progress;
  bool finished = false;
  std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();

  Impl(const EngineConfig& c, std::string name, std::string source, std::size_t expected, const ReplayOptions& o)
      : config(c),
        options(o),
        perception(PerceptionReference::from_models(OtolithParams{}, CanalParams{}, Vector3(0.0, 0.0, c.washout.gravity)),
                   c.dt),
        progress(o.progress, double(expected) * c.dt) {
    if (options.decimate < 1) throw std::invalid_argument("--decimate must be >= 1");
    meta.name = std::move(name);
    meta.source = std::move(source);
    fs::create_directories(options.out_dir);
    // Everything goes into a private temporary folder first.
    tmp = options.out_dir / (".motioncue-partial-" + std::to_string(::getpid()) + "-" + meta.name);
    fs::remove_all(tmp);
    fs::create_directories(tmp);
    ts = std::fopen((tmp / "timeseries.csv").c_str(), "w");
    if (!ts) throw std::runtime_error("cannot write " + (tmp / "timeseries.csv").string());
    std::setvbuf(ts, buffer.data(), _IOFBF, buffer.size());
    write_header(ts);
    // The figures read a thinned copy (~2000 rows): gnuplot re-parses its file for every curve.
    plot_every = std::max<std::size_t>(1, expected / 2000);
    pd = options.figures ? std::fopen((tmp / "plotdata.csv").c_str(), "w") : nullptr;
    if (pd) write_header(pd);
    line.reserve(4096);
    s.name = meta.name;
    s.plant_enabled = c.plant_enabled;
  }
  ~Impl() {
    if (ts) std::fclose(ts);
    if (pd) std::fclose(pd);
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
  ReplaySummary& s = d.s;
  d.engine_seconds += step_seconds;
  s.status_counts[int(o.status.code)] += 1;
  if ((o.status.flags & kEngineGuardActive) && s.first_guard_active_s < 0.0) s.first_guard_active_s = o.time;
  if (o.status.flags & kEngineInputSpike) ++s.input_spike_ticks;
  if (o.status.flags & kEnginePumpExceeded) {
    if (s.pump_exceeded_ticks++ == 0) s.first_pump_exceeded_s = o.time;
  }
  s.max_leg_length_error_m = std::max(s.max_leg_length_error_m, (o.plant.length - o.legs_command.length).cwiseAbs().maxCoeff());
  s.max_position_error_m =
      std::max(s.max_position_error_m, (o.actual.pose.p_NoPo_B - o.command.pose.p_NoPo_B).cwiseAbs().maxCoeff());
  s.max_angle_error_rad =
      std::max(s.max_angle_error_rad, vector_from_rotation(o.actual.pose.R_BP * o.command.pose.R_BP.transpose()).norm());
  s.min_stroke_margin_m = std::min(s.min_stroke_margin_m, o.stroke_margin);
  s.max_leg_force_N = std::max(s.max_leg_force_N, o.force.cwiseAbs().maxCoeff());
  d.lmin = d.lmin.cwiseMin(o.legs_command.length);
  d.lmax = d.lmax.cwiseMax(o.legs_command.length);
  d.perception.add(o.perceived_vehicle, o.perceived_simulator);
  if (d.i % std::size_t(d.options.decimate) == 0) write_row(d.ts, o, d.line);
  if (d.pd && d.i % d.plot_every == 0) write_row(d.pd, o, d.line);
  if ((d.i & 1023) == 0) d.progress.update(o.time, d.engine_seconds > 0 ? o.time / d.engine_seconds : 0.0);
  ++d.i;
  ++s.ticks;
}

ReplaySummary ReplayRecorder::finish(const Engine& engine) {
  Impl& d = *impl_;
  ReplaySummary& s = d.s;
  const bool write_ok = std::ferror(d.ts) == 0;
  const int rc = std::fclose(d.ts);
  d.ts = nullptr;
  if (rc != 0 || !write_ok) throw std::runtime_error("writing " + (d.tmp / "timeseries.csv").string() + " failed");
  const auto& lim = engine.platform().limits();
  s.duration_s = double(s.ticks) * d.config.dt;
  s.guard_active_s = double(engine.guard_active_ticks()) * d.config.dt;
  s.command_from_legs_ticks = engine.command_from_legs_ticks();
  s.wall_time_s = d.engine_seconds;
  s.real_time_factor = d.engine_seconds > 0 ? s.duration_s / d.engine_seconds : 0.0;
  s.run_wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - d.started).count();
  s.run_real_time_factor = s.run_wall_time_s > 0 ? s.duration_s / s.run_wall_time_s : 0.0;
  s.peak_hydraulic_power_W = d.config.plant_enabled ? engine.capacity().peak_supply_power : 0.0;
  s.stroke_use = (d.lmax - d.lmin) / (lim.leg_length_max - lim.leg_length_min);
  const LegVector& L0 = engine.platform().neutral_lengths();
  for (Eigen::Index k = 0; k < Eigen::Index(kLegs); ++k)
    s.peak_stroke_use[k] = std::max((d.lmax[k] - L0[k]) / (lim.leg_length_max - L0[k]),
                                    (L0[k] - d.lmin[k]) / (L0[k] - lim.leg_length_min));
  s.perception = d.perception.scores();
  write_summary_json(d.tmp / "summary.json", s, d.config, d.meta, engine);
  if (d.pd) {
    std::fclose(d.pd);
    d.pd = nullptr;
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
/// The cueing's input for each sample of a drive, as Engine::step computes it.
std::vector<HeadMotion> conditioned_head_motion(const EngineConfig& config, const std::vector<VehicleState>& states) {
  std::vector<HeadMotion> out;
  out.reserve(states.size());
  AngularAccelerationEstimate dw;
  InputConditioning conditioning(config.input, config.dt, config.washout.gravity);
  for (VehicleState v : states) {
    if (!v.has_angular_acceleration) v.dw_IV_V = dw.update(v);
    out.push_back(head_motion(conditioning.step(v), config.vehicle.p_VoH_V, config.washout.gravity));
  }
  return out;
}
}  // namespace

ReplaySummary run_replay(const EngineConfig& config, const ReplayInput& input, const ReplayOptions& options) {
  if (input.states.empty()) throw ConfigError(input.source, 0, "", "no vehicle samples to replay");
  ReplayRecorder rec(config, input.name, input.source, input.states.size(), options);
  Engine engine(config);
  std::vector<HeadMotion> preview;
  if (MpcCueing* mpc = engine.mpc(); mpc && config.mpc.prediction == MpcPrediction::Preview) {
    // Preview: the MPC sees the recorded future of the drive (tick t is sample t − 1) as
    // the cueing will get it: through the same input conditioning (deterministic: the
    // engine's own conditioning gives these same values when it reaches them).
    preview = conditioned_head_motion(config, input.states);
    mpc->set_preview([&preview](long tick, HeadMotion& head) {
      if (tick < 1 || tick > long(preview.size())) return false;
      head = preview[std::size_t(tick - 1)];
      return true;
    });
  }
  using clock = std::chrono::steady_clock;
  for (const VehicleState& v : input.states) {
    const auto t0 = clock::now();
    engine.step(v);
    engine.solve_cueing();  // the MPC's solve, inline (its plan applies `delay` ticks later, as in the daemon)
    rec.record(engine.output(), std::chrono::duration<double>(clock::now() - t0).count());
  }
  return rec.finish(engine);
}

}  // namespace motioncue::report
