// The two shipped tunings against the default on the four shipped scenarios, with the
// hydraulic plant: the conservative one uses clearly less workspace, the aggressive one
// scores a clearly lower perception error and stays inside the stroke without the guard
// (the numbers are in docs/evaluation.md).
#include <catch2/catch.hpp>

#include <map>

#include "motioncue/config/scenario_config.hpp"
#include "motioncue/tools/replay.hpp"
#include "support/test_support.hpp"

using namespace motioncue;

namespace {

const char* const kScenarios[] = {"thesis_case1", "thesis_case2", "double_lane_change", "hard_brake"};

std::map<std::string, report::ReplaySummary> run_all(const char* engine_file) {
  const EngineConfig c = load_engine_config(test::config_dir() / engine_file);
  std::map<std::string, report::ReplaySummary> out;
  test::TempDir dir;
  for (const char* s : kScenarios) {
    const Scenario sc = load_scenario(test::config_dir() / "scenarios" / (std::string(s) + ".toml"));
    report::ReplayInput in;
    in.name = sc.name;
    in.source = s;
    in.states = scenario_vehicle_states(sc, c.vehicle.half_car, c.dt);
    report::ReplayOptions o;
    o.out_dir = dir.path / s;
    o.figures = false;
    o.progress = false;
    out[s] = report::run_replay(c, in, o);
  }
  return out;
}

double max_use(const report::ReplaySummary& s) { return s.peak_stroke_use.maxCoeff(); }

}  // namespace

TEST_CASE("tunings: the shipped engine configurations load and name their tuning", "[tunings]") {
  const EngineConfig c = load_engine_config(test::config_dir() / "motioncue_conservative.toml");
  const EngineConfig a = load_engine_config(test::config_dir() / "motioncue_aggressive.toml");
  CHECK(c.cueing_file.filename() == "conservative.toml");
  CHECK(a.cueing_file.filename() == "aggressive.toml");
  // Apart from the cueing, the same platform, servo and vehicle as the shipped default.
  const EngineConfig d = load_engine_config(test::config_dir() / "motioncue.toml");
  CHECK(c.platform_file == d.platform_file);
  CHECK(a.servo_file == d.servo_file);
  CHECK(a.vehicle_file == d.vehicle_file);
}

TEST_CASE("tunings: conservative uses clearly less workspace, aggressive scores a clearly lower perception error inside "
          "the stroke", "[tunings][slow]") {
  const auto def = run_all("motioncue.toml");
  const auto con = run_all("motioncue_conservative.toml");
  const auto agg = run_all("motioncue_aggressive.toml");
  double def_use = 0, con_use = 0, def_idx = 0, con_idx = 0, agg_idx = 0;
  for (const char* s : kScenarios) {
    const auto &d = def.at(s), &c = con.at(s), &a = agg.at(s);
    INFO(s << ": error index default " << d.perception.error_index << ", conservative " << c.perception.error_index
           << ", aggressive " << a.perception.error_index << "; peak stroke use " << max_use(d) << ", " << max_use(c)
           << ", " << max_use(a) << "; aggressive margin " << a.min_stroke_margin_m << " m, guard " << a.guard_active_s
           << " s");
    for (const auto* r : {&d, &c, &a})
      for (int code = int(EngineCode::FkFailed); code <= int(EngineCode::PlantFailed); ++code) CHECK(r->status_counts[code] == 0);
    // Conservative: never more workspace than the default, nowhere near the stroke ends.
    CHECK(max_use(c) <= max_use(d));
    CHECK(c.guard_active_s == 0.0);
    // Aggressive: a lower error on every scenario, inside the stroke, the guard idle.
    CHECK(a.perception.error_index < d.perception.error_index);
    CHECK(a.perception.error_index < c.perception.error_index);
    CHECK(a.min_stroke_margin_m > 0.02);
    CHECK(a.guard_active_s == 0.0);
    CHECK(max_use(a) < 1.0);
    // The surge cue is where the aggressive tuning gains: at least 10 % less RMS error on
    // every scenario with a longitudinal manoeuvre.
    if (std::string(s) != "double_lane_change")
      CHECK(a.perception.axes[0].rms_error < 0.9 * d.perception.axes[0].rms_error);
    def_use = std::max(def_use, max_use(d));
    con_use = std::max(con_use, max_use(c));
    def_idx += d.perception.error_index / 4;
    con_idx += c.perception.error_index / 4;
    agg_idx += a.perception.error_index / 4;
  }
  INFO("peak stroke use default " << def_use << ", conservative " << con_use << "; mean error index default " << def_idx
                                  << ", conservative " << con_idx << ", aggressive " << agg_idx);
  CHECK(con_use < 0.6 * def_use);
  CHECK(agg_idx < 0.9 * def_idx);
  CHECK(agg_idx < 0.9 * con_idx);
}
