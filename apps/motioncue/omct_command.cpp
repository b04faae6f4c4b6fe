// motioncue omct: the Objective Motion Cueing Test (after ICAO 9625) of an engine
// configuration: DIR/omct.csv, DIR/omct_model.csv and a Bode plot per test
// (docs/evaluation.md).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "motioncue/cueing/classical_washout.hpp"
#include "motioncue/tools/omct.hpp"
#include "motioncue/tools/omct_report.hpp"

namespace motioncue::app {
namespace fs = std::filesystem;

namespace {

struct OmctArgs {
  EngineOptions engine;
  std::string out;
  bool short_run = false;
  std::vector<std::string> tests;
  double input_delay_ms = 0.0;
  bool no_gravity_tilt = false;
  int jobs = 0;
  bool no_figures = false, quiet = false;
  // Overrides of the run's length (else those of --short or the full run).
  double settle_s = NAN, min_block_s = NAN, tolerance = NAN, whole_tolerance = NAN;
  int cycles = -1, max_blocks = -1;
};

int run(const OmctArgs& a) {
  EngineConfig c = load_engine_config(a.engine);
  OmctOptions o = a.short_run ? OmctOptions::short_run() : OmctOptions::full_run();
  if (std::isfinite(a.settle_s)) o.settle = a.settle_s;
  if (std::isfinite(a.min_block_s)) o.min_block = a.min_block_s;
  if (std::isfinite(a.tolerance)) o.tolerance = a.tolerance;
  if (std::isfinite(a.whole_tolerance)) o.whole_tolerance = a.whole_tolerance;
  if (a.cycles >= 0) o.cycles = a.cycles;
  if (a.max_blocks >= 0) o.max_blocks = a.max_blocks;
  o.ramp = std::min(o.ramp, o.settle);
  o.input_delay = a.input_delay_ms * 1e-3;
  o.rotation_tilts_gravity = !a.no_gravity_tilt;
  o.validate();
  std::vector<OmctTest> tests;
  for (const std::string& t : a.tests) tests.push_back(omct_test(t));
  if (tests.empty()) tests = omct_tests();

  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<OmctPoint> pts = run_omct(c, tests, o, a.jobs);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string fig_err = write_omct_report(pts, c, o, a.out, !a.no_figures);
  if (!fig_err.empty()) std::fprintf(stderr, "motioncue: warning: figures not drawn: %s\n", fig_err.c_str());

  double simulated = 0.0;
  int limited = 0;
  for (const OmctPoint& p : pts) {
    simulated += p.simulated;
    if (p.whole_limits != kOmctNone) ++limited;
  }
  if (!a.quiet) {
    const OmctLinearModel linear(omct_engine_config(c));
    std::printf("OMCT of %s (%s run, plant %s%s%s): %zu tests x %d frequencies, %.0f s simulated in %.1f s\n",
                c.file.string().c_str(), a.short_run ? "short" : "full",
                c.plant_enabled ? "on, " : "off", c.plant_enabled ? to_string(c.servo.plant.integrator) : "",
                c.plant_enabled ? (c.servo.plant.load_model == LoadModel::Coupled ? ", coupled load" : ", reference load") : "",
                tests.size(), kOmctFrequencies, simulated, wall);
    std::printf("  %-15s %-36s %22s %28s  %s\n", "test", "input -> output", "cueing vs linear model",
                "whole/cueing at 15.85 rad/s", "limits touched");
    for (const OmctTest& t : tests) {
      double dg = 0.0, dp = 0.0;
      const OmctPoint* hi = nullptr;
      std::string lims;
      for (const OmctPoint& p : pts) {
        if (p.test->name != std::string(t.name)) continue;
        const std::complex<double> H = linear.response(t, p.omega, o);
        dg = std::max(dg, std::abs(std::abs(p.cueing) / std::abs(H) - 1.0));
        dp = std::max(dp, std::abs(std::arg(p.cueing / H)) * 180 / M_PI);
        hi = &p;
        if (p.whole_limits != kOmctNone) lims += (lims.empty() ? "" : ", ") + omct_limit_names(p.whole_limits);
      }
      char whole[64] = "-";
      if (hi && hi->has_whole) {
        const std::complex<double> r = hi->whole / hi->cueing;
        std::snprintf(whole, sizeof whole, "%.3f, %+.2f deg", std::abs(r), std::arg(r) * 180 / M_PI);
      }
      char model[64];
      std::snprintf(model, sizeof model, "%.3f %%, %.2f deg", dg * 100, dp);
      std::printf("  %-15s %-36s %22s %28s  %s\n", t.name,
                  (std::string(omct_input_name(t.input)) + " -> " + omct_output_name(t.output)).c_str(), model, whole,
                  lims.empty() ? "none" : lims.c_str());
    }
    std::printf("  report: %s (omct.csv, omct_model.csv, omct_<test>.png)\n", fs::absolute(a.out).string().c_str());
  }
  if (limited)
    std::fprintf(stderr, "motioncue: warning: a limit, the guard or the plant acted in %d of %zu runs (limit_touched in omct.csv)\n",
                 limited, pts.size());
  return 0;
}

}  // namespace

void add_omct_command(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<OmctArgs>();
  auto* r = app.add_subcommand("omct", "Objective Motion Cueing Test: frequency response of the cueing chain at the driver's head");
  add_engine_options(*r, a->engine);
  r->add_option("--out", a->out, "Report folder")->required();
  r->add_flag("--short", a->short_run, "Shortened run (fewer cycles per frequency), as CI runs it");
  r->add_option("--tests", a->tests, "Tests to run, comma-separated (default: all ten)")->delimiter(',');
  r->add_option("--input-delay-ms", a->input_delay_ms, "Pure transport delay of the vehicle input (ms, whole ticks)")
      ->check(CLI::Range(0.0, 10000.0));
  r->add_flag("--no-gravity-tilt", a->no_gravity_tilt, "Rotational tests without gravity's component (pure rotation)");
  r->add_option("--settle-s", a->settle_s, "Seconds before the first measurement block");
  r->add_option("--cycles", a->cycles, "Minimum whole periods per measurement block");
  r->add_option("--min-block-s", a->min_block_s, "Minimum seconds per measurement block");
  r->add_option("--tolerance", a->tolerance, "Cueing chain steady when two blocks differ by at most this fraction");
  r->add_option("--whole-tolerance", a->whole_tolerance,
                "Whole chain (servo and plant) steady when two blocks differ by at most this fraction");
  r->add_option("--max-blocks", a->max_blocks, "Most measurement blocks per frequency");
  r->add_option("--jobs", a->jobs, "Parallel engines (default: one per core)")->check(CLI::Range(1, 256));
  r->add_flag("--no-figures", a->no_figures, "Do not draw the Bode plots");
  r->add_flag("--quiet", a->quiet, "Nothing on stdout");
  r->callback([a, &exit_code] { exit_code = run(*a); });
}

}  // namespace motioncue::app
