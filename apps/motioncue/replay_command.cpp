// motioncue replay: the engine offline on scripted (--scenario) or recorded (--input CSV)
// drives, with a report per drive. Several drives run in parallel, one engine
// per thread.
#include <atomic>
#include <cstdio>
#include <memory>
#include <chrono>
#include <mutex>
#include <thread>

#include "commands.hpp"
#include "motioncue/tools/comparison.hpp"
#if MOTIONCUE_WITH_DAEMON
#include "motioncue/daemon/daemon_config.hpp"
#include "motioncue/daemon/lcm_log_stream.hpp"
#endif
#include "motioncue/config/config_paths.hpp"
#include "motioncue/config/scenario_config.hpp"
#include "motioncue/config/vehicle_csv.hpp"
#include "motioncue/tools/replay.hpp"

namespace motioncue::app {
namespace fs = std::filesystem;

namespace {

struct ReplayArgs {
  EngineOptions engine;
  std::vector<std::string> scenarios, inputs, lcm_logs;
  std::string out;
  int decimate = 1;
  std::string format = "csv";
  int hdf5_deflate = 1;
  bool no_figures = false;
  bool quiet = false;
  int jobs = 0;
  DriveLimits limits;  // the work a drive may ask for (--max-duration-s, --max-ticks)
};

report::ReplayInput input_for(const std::string& kind, const std::string& path, const EngineConfig& c,
                              const DriveLimits& limits) {
  std::vector<std::string> warnings;
  report::ReplayInput in = report::replay_input(kind, path, c, limits, &warnings);
  for (const std::string& w : warnings) std::fprintf(stderr, "motioncue: warning: %s\n", w.c_str());
  return in;
}

void print_summary(const report::ReplaySummary& s, const fs::path& dir, bool figures, const char* ts_file) {
  std::printf("%s: %.1f s simulated, plant %s: engine %.3f s (%.0fx real time), with the time series %.3f s (%.0fx)\n",
              s.name.c_str(), s.duration_s, s.plant_enabled ? "on" : "off", s.wall_time_s, s.real_time_factor,
              s.run_wall_time_s, s.run_real_time_factor);
  if (s.plant_enabled)
    std::printf("  max leg length error %.3f mm, position error %.3f mm, angle error %.4f deg\n",
                s.max_leg_length_error_m * 1e3, s.max_position_error_m * 1e3, s.max_angle_error_rad * 180 / M_PI);
  std::printf("  min stroke margin %.1f mm, max leg force %.0f N, guard active %.3f s", s.min_stroke_margin_m * 1e3,
              s.max_leg_force_N, s.guard_active_s);
  if (s.plant_enabled) std::printf(", peak hydraulic power %.1f kW", s.peak_hydraulic_power_W * 1e-3);
  std::printf("\n  report: %s (summary.json, %s%s)\n", fs::absolute(dir).string().c_str(), ts_file,
              figures ? ", *.png" : "");
  if (s.pump_exceeded_ticks > 0)
    std::fprintf(stderr,
                 "motioncue: warning: %s: the legs' demand exceeded the pump's flow or power rating in %ld ticks, "
                 "the first at t = %.3f s (engine_flags bit %u in timeseries.csv; hydraulic_capacity in summary.json)\n",
                 s.name.c_str(), s.pump_exceeded_ticks, s.first_pump_exceeded_s, 10u);
}

report::TimeseriesFormat format_of(const ReplayArgs& a) {
  return a.format == "hdf5" ? report::TimeseriesFormat::Hdf5 : report::TimeseriesFormat::Csv;
}

#if MOTIONCUE_WITH_DAEMON
int run_lcm_log(const ReplayArgs& a, const EngineConfig& c) {
  const std::string file = a.lcm_logs.front();
  // The daemon's settings of the log's configuration (the engine's come with overrides in `c`).
  const DaemonParams dp = load_daemon_config(engine_config_path(a.engine.config())).daemon;
  LcmLogStream log(file, dp, c.platform.gravity);  // streamed: memory independent of the log's length
  report::ReplayOptions opt;
  opt.out_dir = a.out;
  opt.decimate = a.decimate;
  opt.format = format_of(a);
  opt.hdf5_deflate = a.hdf5_deflate;
  opt.figures = !a.no_figures;
  opt.progress = !a.quiet;
  MotionCore core(c, dp);
  report::ReplayRecorder rec(c, fs::path(file).stem().string(), file, log.expected_commands(), opt);
  const LogReplayResult r = log.replay(core, [&](const EngineOutput& o, double took) { rec.record(o, took); });
  const report::ReplaySummary s = rec.finish(core.engine());
  const bool same = r.tick_gaps == 0 && r.missing_samples == 0 && r.max_length_diff <= 1e-9 &&
                    r.max_velocity_diff <= 1e-9 && r.max_force_diff <= 1e-9 && r.max_actual_diff <= 1e-9;
  std::printf("log replay: %ld ticks (%ld missing between logged ticks, %ld without their sample), %ld vehicle samples, "
              "%ld undecodable events\n  max difference to the logged commands: length %.3g m, velocity %.3g m/s, "
              "force %.3g N, actual length %.3g m: %s\n",
              r.ticks, r.tick_gaps, r.missing_samples, log.samples(), log.decode_errors(), r.max_length_diff,
              r.max_velocity_diff, r.max_force_diff, r.max_actual_diff,
              same ? "reproduced (all within 1e-9)" : "DIFFERENT");
  if (!a.quiet) print_summary(s, a.out, !a.no_figures, report::timeseries_file_name(format_of(a)));
  return same ? 0 : 3;
}
#else
int run_lcm_log(const ReplayArgs&, const EngineConfig&) {
  throw ConfigError("", 0, "--lcm-log",
                    "this motioncue was built without the daemon and LCM (MOTIONCUE_BUILD_DAEMON=OFF); "
                    "rebuild with -DMOTIONCUE_BUILD_DAEMON=ON to replay a daemon's log");
}
#endif

// The report folder of configuration k in a comparison: its file's stem, or, where two
// configurations share a stem (a/motioncue.toml, b/motioncue.toml), "<folder>_<stem>".
std::string config_folder(const std::vector<EngineConfig>& configs, std::size_t k) {
  const fs::path& f = configs[k].file;
  for (std::size_t i = 0; i < configs.size(); ++i)
    if (i != k && configs[i].file.stem() == f.stem())
      return fs::absolute(f).parent_path().filename().string() + "_" + f.stem().string();
  return f.stem().string();
}

int run(const ReplayArgs& a) {
  // An LCM log replays the daemon itself (its motion-base states and cue gains included).
  if (!a.lcm_logs.empty()) {
    if (!a.scenarios.empty() || !a.inputs.empty() || a.lcm_logs.size() > 1 || a.engine.configs.size() > 1)
      throw ConfigError("", 0, "", "--lcm-log replays one log on its own, with one --config; give it without --scenario or --input");
    return run_lcm_log(a, load_engine_config(a.engine));
  }
  // Every configuration (several: a comparison, e.g. of tunings) on every drive.
  std::vector<EngineConfig> configs;
  for (std::size_t k = 0; k < std::max<std::size_t>(1, a.engine.configs.size()); ++k)
    configs.push_back(load_engine_config(a.engine, k));
  std::vector<std::pair<std::string, std::string>> drives;
  for (const auto& s : a.scenarios) drives.push_back({"scenario", s});
  for (const auto& s : a.inputs) drives.push_back({"input", s});
  if (drives.empty()) throw ConfigError("", 0, "", "nothing to replay: give --scenario FILE or --input FILE.csv");
  if (fs::exists(a.out) && !fs::is_directory(a.out))
    throw ConfigError("", 0, "--out", "\"" + a.out + "\" is a file; the report needs a folder (it is created when missing)");
  // Read and check every input before running anything (sampled at each configuration's tick).
  struct Job {
    std::size_t config;
    std::string source;
    report::ReplayInput input;
    fs::path dir;
  };
  std::vector<Job> jobs;
  for (std::size_t k = 0; k < configs.size(); ++k)
    for (const auto& [kind, path] : drives) jobs.push_back({k, path, input_for(kind, path, configs[k], a.limits), {}});
  for (Job& j : jobs) {
    j.dir = fs::path(a.out);
    if (configs.size() > 1) j.dir /= config_folder(configs, j.config);
    if (drives.size() > 1) j.dir /= j.input.name;
  }
  for (std::size_t i = 0; i < jobs.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (jobs[i].dir == jobs[j].dir)
        throw ConfigError(jobs[i].source, 0, "", "two runs would write the same report folder " + jobs[i].dir.string() +
                                                     " (inputs or configurations with the same name)");
  const bool single = jobs.size() == 1;
  report::ReplayOptions opt;
  opt.decimate = a.decimate;
  opt.format = format_of(a);
  opt.hdf5_deflate = a.hdf5_deflate;
  opt.figures = !a.no_figures;
  opt.progress = !a.quiet && single;
  std::vector<report::ReplaySummary> results(jobs.size());
  std::vector<std::string> errors(jobs.size());
  std::vector<char> bad_input(jobs.size(), 0);  // a ConfigError (exit 2), not a failure of the run (exit 1)
  std::atomic<std::size_t> next{0};
  // A run's configuration as its report folder names it (its file's stem for one).
  const auto config_label = [&](std::size_t i) {
    return configs.size() > 1 ? config_folder(configs, jobs[i].config) : configs[jobs[i].config].file.stem().string();
  };
  // Several runs have no progress bar (one per run would interleave): a line on stderr as
  // each ends instead, so a long comparison shows where it is.
  std::mutex progress_mutex;
  std::size_t done = 0;
  const auto t_start = std::chrono::steady_clock::now();
  const auto report_done = [&](std::size_t i, const char* how) {
    if (a.quiet || single) return;
    const std::lock_guard<std::mutex> lock(progress_mutex);
    ++done;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    std::fprintf(stderr, "motioncue: [%zu/%zu, %.0f s] %s on %s %s\n", done, jobs.size(), wall, config_label(i).c_str(),
                 jobs[i].input.name.c_str(), how);
  };
  const unsigned n_threads =
      std::min<unsigned>(unsigned(jobs.size()), a.jobs > 0 ? unsigned(a.jobs) : std::max(1u, std::thread::hardware_concurrency()));
  const auto worker = [&] {  // one engine per run; engines share nothing mutable
    for (std::size_t i; (i = next.fetch_add(1)) < jobs.size();) {
      try {
        report::ReplayOptions o = opt;
        o.out_dir = jobs[i].dir;
        results[i] = report::run_replay(configs[jobs[i].config], jobs[i].input, o);
        char how[96];
        std::snprintf(how, sizeof how, "done: error index %.3f, guard active %.3f s", results[i].perception.error_index,
                      results[i].guard_active_s);
        report_done(i, how);
      } catch (const ConfigError& e) {
        errors[i] = e.what();  // names the file itself
        bad_input[i] = 1;
        report_done(i, "failed (the error follows)");
      } catch (const std::exception& e) {
        errors[i] = jobs[i].source + ": " + e.what();
        report_done(i, "failed (the error follows)");
      }
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < n_threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  int failed = 0, bad = 0;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (!errors[i].empty()) {
      std::fprintf(stderr, "motioncue: error: %s\n", errors[i].c_str());
      ++failed;
      bad += bad_input[i];
    } else if (!a.quiet) {
      if (configs.size() > 1) std::printf("[%s] ", configs[jobs[i].config].file.string().c_str());
      print_summary(results[i], jobs[i].dir, !a.no_figures, report::timeseries_file_name(format_of(a)));
    }
  }
  // Several runs: their figures side by side in OUT/comparison.md and comparison.png (not
  // when every run failed on bad input: nothing to compare, and no folder is made).
  if (jobs.size() > 1 && failed < int(jobs.size())) {
    std::vector<report::ComparisonRun> runs;
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      report::ComparisonRun c;
      c.config = config_label(i);
      c.drive = jobs[i].input.name;
      if (errors[i].empty()) c.summary = results[i];
      runs.push_back(std::move(c));
    }
    const std::string err = report::write_comparison(a.out, runs, !a.no_figures);
    if (!err.empty()) std::fprintf(stderr, "motioncue: warning: the comparison's figure not drawn: %s\n", err.c_str());
    if (!a.quiet) {
      const fs::path out = fs::absolute(a.out);
      std::printf("comparison of the %zu runs: %s%s\n", jobs.size(), (out / "comparison.md").string().c_str(),
                  !a.no_figures && err.empty() ? (", " + (out / "comparison.png").string()).c_str() : "");
    }
  }
  return failed == 0 ? 0 : (bad == failed ? 2 : 1);  // bad input only: 2, like any bad file
}

}  // namespace

void add_replay_command(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<ReplayArgs>();
  auto* r = app.add_subcommand("replay", "Run the engine offline on scripted or recorded drives and write a report");
  add_engine_options(*r, a->engine, true);
  r->add_option("--scenario", a->scenarios, "Scenario TOML driving the built-in half-car (repeatable)");
  r->add_option("--input", a->inputs, "Recorded drive, CSV of vehicle states (repeatable)");
  r->add_option("--lcm-log", a->lcm_logs,
                "lcm-logger file of the daemon's traffic: re-runs its ticks and checks the logged commands");
  r->add_option("--out", a->out, "Report folder (one sub-folder per drive when there are several)")->required();
  r->add_option("--decimate", a->decimate, "Write every n-th tick to the time series")->check(CLI::Range(1, 1000000));
  r->add_option("--format", a->format,
                "Time series file: csv (timeseries.csv, the default) or hdf5 (timeseries.h5: a dataset per column, "
                "units as attributes, chunked and compressed)")
      ->check(CLI::IsMember({"csv", "hdf5"}));
  r->add_option("--hdf5-deflate", a->hdf5_deflate,
                "timeseries.h5's compression: shuffle + deflate level 1-9, or 0 for none (default 1; 0 is faster and "
                "its file larger: docs/engine.md)")
      ->check(CLI::Range(0, 9));
  r->add_flag("--no-figures", a->no_figures, "Do not draw the PNG figures");
  r->add_flag("--quiet", a->quiet, "No progress bar and no summary on stdout");
  r->add_option("--max-duration-s", a->limits.max_duration_s,
                "Longest drive a scenario or CSV may ask for, in s (default 36000, 10 h): checked before anything runs")
      ->check(CLI::Range(1e-3, 1e6));
  r->add_option("--max-ticks", a->limits.max_ticks,
                "Most engine ticks a drive may ask for (default 36000000: 10 h at 1 kHz)")
      ->check(CLI::Range(std::int64_t(1), std::int64_t(1) << 40));
  r->add_option("--jobs", a->jobs, "Parallel engines (default: one per core)")->check(CLI::Range(1, 256));
  r->callback([a, &exit_code] { exit_code = run(*a); });
}

}  // namespace motioncue::app
