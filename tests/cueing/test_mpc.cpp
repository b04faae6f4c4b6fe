// The model-predictive cueing: its configuration errors, that its plan keeps the legs inside
// their limits by itself, that late, failed and non-finite solves end in a smooth and safe
// command, that a worker thread gives the same commands as inline solves, and that its
// unconstrained law is the linear system the OMCT measures.
#include <catch2/catch.hpp>

#include <atomic>
#include <random>
#include <thread>

#include "motioncue/cueing/mpc_cueing.hpp"
#include "motioncue/kinematics/inverse_kinematics.hpp"
#include "motioncue/kinematics/rotation.hpp"
#include "motioncue/perception/perception_error.hpp"
#include "motioncue/tools/omct.hpp"
#include "support/config_error_support.hpp"
#include "support/cueing_support.hpp"

using namespace motioncue;

namespace {

EngineConfig mpc_config(bool plant = false) {
  EngineConfig c = load_engine_config(test::config_dir() / "motioncue_mpc.toml");
  c.plant_enabled = plant;
  return c;
}

// What every command of a run must satisfy: inside the usable stroke, the leg limits, and
// continuous (velocity changes by at most a_max·dt).
struct CommandCheck {
  double lo, hi, vmax, amax, dt;
  LegState prev;
  bool first = true;
  long violations = 0;
  void operator()(const LegState& c) {
    for (Eigen::Index k = 0; k < 6; ++k) {
      const bool ok = std::isfinite(c.length[k]) && c.length[k] >= lo - 1e-12 && c.length[k] <= hi + 1e-12 &&
                      std::abs(c.velocity[k]) <= vmax * (1 + 1e-9) && std::abs(c.acceleration[k]) <= amax * (1 + 1e-9) &&
                      (first || std::abs(c.velocity[k] - prev.velocity[k]) <= amax * dt * (1 + 1e-9));
      violations += !ok;
    }
    prev = c;
    first = false;
  }
};
CommandCheck check_for(const Engine& e) {
  const auto& lim = e.params().platform.limits;
  return {e.usable_stroke_min(), e.usable_stroke_max(), lim.leg_velocity_max, lim.leg_acceleration_max, e.dt(), {}};
}

}  // namespace

TEST_CASE("mpc config: the shipped file loads, a bad or missing value is named with its file, line and key", "[mpc][config]") {
  const EngineConfig c = mpc_config();
  REQUIRE(c.cueing == CueingAlgorithm::Mpc);
  CHECK(c.mpc.horizon_steps() == 200);
  CHECK(c.cueing_delay_ticks == 5);
  CHECK(c.washout.p_PoH_P.z() == Approx(1.0));
  const auto bad = [](const std::string& from, const std::string& to) {
    return test::load_modified_config("cueing/mpc.toml", from, to, [](const std::filesystem::path& f) {
      // The cueing file is read through an engine file that names it.
      const std::filesystem::path e = f.parent_path() / "engine.toml";
      std::string text = test::read_file(test::config_dir() / "motioncue_mpc.toml");
      const auto at = [&](const char* key) { return text.find(key); };
      for (const char* k : {"platform = \"", "vehicle = \"", "servo = \""})
        text.insert(at(k) + std::string(k).size(), (test::config_dir().string() + "/"));
      text.replace(text.find("cueing = \"cueing/mpc.toml\""), std::string("cueing = \"cueing/mpc.toml\"").size(),
                   "cueing = \"" + f.string() + "\"");
      test::write_file(e, text);
      (void)load_engine_config(e);
    });
  };
  ConfigError e = bad("step_ms = 10.0", "step_ms = 2.5");
  CHECK(e.key() == "[mpc] step_ms");
  CHECK_THAT(e.what(), Catch::Contains("whole number of engine ticks"));
  e = bad("jerk = [1e-5, 1e-5, 1e-5, 1e-4, 1e-4, 1e-4]", "jerk = [1e-5, 0.0, 1e-5, 1e-4, 1e-4, 1e-4]");
  CHECK(e.key() == "[mpc.weights] jerk");
  CHECK_THAT(e.what(), Catch::Contains("unique solution"));
  e = bad("stroke_use_max = 0.72", "stroke_use_max = 1.5");
  CHECK(e.key() == "[mpc.limits] stroke_use_max");
  CHECK(e.line() > 0);
  // The lateral stroke budget: optional (0, off, when absent), else in [0.02, stroke_use_max].
  CHECK(c.mpc.lateral_stroke_use_max == 0.0);
  e = bad("stroke_use_max = 0.72", "stroke_use_max = 0.72\nlateral_stroke_use_max = 0.9");
  CHECK(e.key() == "[mpc.limits] lateral_stroke_use_max");
  CHECK_THAT(e.what(), Catch::Contains("is 0.9; must be 0 (no budget) or in [0.02, stroke_use_max = 0.72]"));
  e = bad("stroke_use_max = 0.72", "stroke_use_max = 0.72\nlateral_stroke_use_max = -0.1");
  CHECK(e.key() == "[mpc.limits] lateral_stroke_use_max");
  e = bad("stroke_use_max = 0.72", "stroke_use_max = 0.72\nlateral_stroke_use_max = 0.01");  // in (0, 0.02): a typo, not a budget
  CHECK(e.key() == "[mpc.limits] lateral_stroke_use_max");
  CHECK_THAT(e.what(), Catch::Contains("is 0.01; must be 0 (no budget) or in [0.02"));
  CHECK(load_engine_config(test::config_dir() / "motioncue_mpc_few_false_cues.toml").mpc.lateral_stroke_use_max == 0.11);
  e = bad("perception = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]", "perception = [1.0, 1.0]");
  CHECK(e.key() == "[mpc.weights] perception");
  e = bad("prediction = \"decay\"", "prediction = \"psychic\"");
  CHECK(e.key() == "[mpc] prediction");
  // The prediction's trend: six times, each 0 or 0.01 to 10 s; its filter at least a step.
  CHECK(c.mpc.trend_time == std::array<double, 6>{1, 1, 1, 0, 0, 0});
  const std::string trend = "trend_time_s = [1.0, 1.0, 1.0, 0.0, 0.0, 0.0]";
  e = bad(trend, "trend_time_s = [1.0, 1.0, 1.0, 0.0, -1.0, 0.0]");
  CHECK(e.key() == "[mpc] trend_time_s");
  CHECK_THAT(e.what(), Catch::Contains("-1"));
  e = bad(trend, "trend_time_s = [1.0, 0.005, 1.0, 0.0, 0.0, 0.0]");
  CHECK(e.key() == "[mpc] trend_time_s");
  CHECK_THAT(e.what(), Catch::Contains("0.005 s; each must be 0 (no trend) or in [0.01, 10]"));
  e = bad(trend, "trend_time_s = [1.0, 1.0, 1.0]");
  CHECK(e.key() == "[mpc] trend_time_s");
  e = bad("trend_filter_s = 0.1", "trend_filter_s = 0.002");
  CHECK(e.key() == "[mpc] trend_filter_s");
  CHECK_THAT(e.what(), Catch::Contains("at least the MPC's step (0.01 s)"));
  e = bad("blocks_steps = [1, 1, 1, 1, 1, 2, 2, 3, 4, 6, 8, 12, 16, 32, 50, 60]", "blocks_steps = [1, 1]");
  CHECK(e.key() == "[mpc] blocks_steps");
  CHECK_THAT(e.what(), Catch::Contains("horizon"));
  e = bad("neutral_velocity = 0.05", "");
  CHECK_THAT(e.what(), Catch::Contains("neutral_velocity") && Catch::Contains("missing"));
  // The false-cue dead-zone: optional (off when absent: MpcParams' default), six weights, a
  // margin in [0.1, 1]. The shipped file has it on the perceived yaw rate alone.
  CHECK(MpcParams{}.false_cue_weight == std::array<double, 6>{0, 0, 0, 0, 0, 0});
  CHECK(c.mpc.false_cue_weight == std::array<double, 6>{0, 0, 0, 0, 0, 300});
  struct Case {
    const char* line;  // in place of the shipped line
    const char* key;
    const char* says;
  };
  for (const Case& k : {Case{"false_cue = [0, 0, 0, 1e4, -1, 0]", "false_cue", "-1"},
                        Case{"false_cue = [1e4, 1e4]", "false_cue", "at least 6"},
                        Case{"false_cue = [0, 0, 0, 1e7, 0, 0]", "false_cue", "[0, 1e6]"},
                        Case{"false_cue_margin = 1.5", "false_cue_margin", "is 1.5 thresholds; must be in [0.1, 1]"}}) {
    const bool margin = std::string(k.key) == "false_cue_margin";
    e = margin ? bad("false_cue_margin = 0.9", k.line) : bad("false_cue = [0.0, 0.0, 0.0, 0.0, 0.0, 3e2]", k.line);
    CHECK(e.key() == std::string("[mpc.weights] ") + k.key);
    CHECK_THAT(e.what(), Catch::Contains(k.says));
  }
  // The perceived angular-rate caps: three values, each 0 (none) or 0.5 to 57.3 °/s; their weight.
  CHECK(c.mpc.perceived_rate_error_max[1] == Approx(6.8 * M_PI / 180.0));
  const std::string caps = "perceived_rate_error_max_degps = [6.8, 6.8, 6.8]";
  for (const Case& k : {Case{"perceived_rate_error_max_degps = [6.8, 6.8]", "[mpc.limits] perceived_rate_error_max_degps", "at least 3"},
                        Case{"perceived_rate_error_max_degps = [0.2, 6.8, 6.8]", "[mpc.limits] perceived_rate_error_max_degps",
                             "0.2 deg/s; each must be 0 (no cap) or in [0.5, 57.3]"},
                        Case{"perceived_rate_error_max_degps = [6.8, -1, 0]", "[mpc.limits] perceived_rate_error_max_degps", "-1"}}) {
    e = bad(caps, k.line);
    CHECK(e.key() == k.key);
    CHECK_THAT(e.what(), Catch::Contains(k.says));
  }
  e = bad("perceived_rate_error = [1e4, 1e4, 10]", "perceived_rate_error = [1e4, 2e6, 1e4]");
  CHECK(e.key() == "[mpc.weights] perceived_rate_error");
  CHECK_THAT(e.what(), Catch::Contains("[0, 1e6]"));
  e = bad("perceived_rate_error = [1e4, 1e4, 10]", "perceived_rate_error = 1e4");
  CHECK(e.key() == "[mpc.weights] perceived_rate_error");
}

TEST_CASE("mpc: the prediction's trend follows a ramp of surge the fading hold misses", "[mpc][slow]") {
  // The vehicle's surge ramps up at 1 m/s³ for 3 s, holds 3 m/s² for 2 s, ramps back down in
  // 3 s. The fading hold predicts the ramp's current value fading away; with the trend it
  // predicts the value going on rising (or falling) and levelling off. Both inside the same
  // limits: the trend must lower the perceived surge's error (measured 0.546 -> 0.517 m/s²),
  // and more in the ramp's first 1.5 s, where the stroke is still free (0.296 -> 0.257).
  const auto run = [](bool with_trend, double* onset_error) {
    EngineConfig c = mpc_config();
    if (!with_trend) c.mpc.trend_time = {0, 0, 0, 0, 0, 0};
    Engine e(c);
    PerceptionErrorScorer scorer(
        PerceptionReference::from_models(OtolithParams{}, CanalParams{}, Vector3(0, 0, c.washout.gravity)), c.dt);
    double onset2 = 0.0;
    long onset_n = 0;
    for (int i = 1; i <= 12000; ++i) {
      VehicleState v;
      v.time = i * c.dt;
      const double t = v.time - 1.0;
      const double a = t < 0.0 ? 0.0 : t < 3.0 ? t : t < 5.0 ? 3.0 : t < 8.0 ? 3.0 - (t - 5.0) : 0.0;
      v.a_IVo_V = Vector3(a, 0.0, 0.0);
      (void)e.step(v);
      e.solve_cueing();
      const auto& o = e.output();
      scorer.add(o.perceived_vehicle, o.perceived_simulator);
      if (t > 0.0 && t < 1.5) {
        const double d = o.perceived_simulator.f.x() - o.perceived_vehicle.f.x();
        onset2 += d * d;
        ++onset_n;
      }
    }
    REQUIRE(e.mpc()->stats().failed == 0);
    *onset_error = std::sqrt(onset2 / double(onset_n));
    return scorer.scores().axes[0].rms_error;
  };
  double onset_off = 0.0, onset_on = 0.0;
  const double off = run(false, &onset_off), on = run(true, &onset_on);
  INFO("perceived surge RMS error, fading hold " << off << " m/s², with the trend " << on << " m/s²; in the ramp's first "
                                                 << "1.5 s " << onset_off << " -> " << onset_on << " m/s²");
  CHECK(on < 0.97 * off);
  CHECK(onset_on < 0.92 * onset_off);
}

TEST_CASE("mpc: the trend never acts in preview mode, even without a recorded future", "[mpc]") {
  // Preview without a preview source (the daemon) falls back to holding the sample: the
  // trend must not come back with it (the linear law and summary.json say it is off).
  const auto commands = [](bool trend) {
    EngineConfig c = mpc_config();
    c.mpc.prediction = MpcPrediction::Preview;
    if (!trend) c.mpc.trend_time = {0, 0, 0, 0, 0, 0};
    Engine e(c);
    std::vector<double> out;
    for (int i = 1; i <= 3000; ++i) {
      VehicleState v;
      v.time = i * c.dt;
      v.a_IVo_V = Vector3(std::min(3.0, std::max(0.0, v.time - 0.5)), 0.0, 0.0);  // a ramp: a trend to see
      (void)e.step(v);
      e.solve_cueing();
      for (Eigen::Index k = 0; k < 6; ++k) out.push_back(e.output().legs_command.length[k]);
    }
    return out;
  };
  const std::vector<double> with = commands(true), without = commands(false);
  double moved = 0.0;
  for (std::size_t k = 0; k < without.size(); ++k) moved = std::max(moved, std::abs(without[k] - without[k % 6]));
  REQUIRE(moved > 1e-3);  // the platform cues the ramp
  CHECK(with == without);
}

TEST_CASE("mpc: a step that would overrun the stroke is met by the plan itself, every leg inside its limits", "[mpc][slow]") {
  // 8 m/s² forward and 6 m/s² sideways for 6 s: a classical washout at these gains would
  // run the legs into the guard. The plan stays inside its own stroke (0.72 of each side)
  // and rates, so the guard never acts.
  EngineConfig c = mpc_config();
  Engine e(c);
  CommandCheck chk = check_for(e);
  long guard = 0, unplanned = 0;
  double worst_use = 0.0;
  const LegVector& L0 = e.platform().neutral_lengths();
  const auto& lim = c.platform.limits;
  for (int i = 1; i <= 12000; ++i) {
    VehicleState v;
    v.time = i * c.dt;
    const bool on = v.time > 1.0 && v.time < 7.0;
    v.a_IVo_V = on ? Vector3(8.0, 6.0, 0.0) : Vector3::Zero();
    const EngineStatus s = e.step(v);
    e.solve_cueing();
    guard += (s.flags & kEngineGuardActive) != 0;
    if (i > 30) unplanned += (s.flags & kEngineMpcFallback) != 0;
    chk(e.output().legs_command);
    const LegState& d = e.output().legs_desired;  // the plan's own legs, before the guard
    for (Eigen::Index k = 0; k < 6; ++k)
      worst_use = std::max(worst_use, std::max((d.length[k] - L0[k]) / (lim.leg_length_max - L0[k]),
                                               (L0[k] - d.length[k]) / (L0[k] - lim.leg_length_min)));
  }
  INFO("peak stroke use of the plan " << worst_use << ", guard ticks " << guard << ", unplanned ticks " << unplanned);
  CHECK(guard == 0);
  CHECK(chk.violations == 0);
  CHECK(unplanned == 0);
  CHECK(worst_use <= c.mpc.stroke_use_max + 0.01);  // the constraints sit at the block ends
  CHECK(worst_use > 0.5);                          // and the plan does use the stroke
  CHECK(e.mpc()->stats().failed == 0);
}

namespace {

// A lane change and a surge at once: 5 m/s² sideways, one way for 2 s and back for 2 s, with
// 3 m/s² forward throughout (1 to 7 s). Per tick, from the plan's head pose (before the
// guard): the stroke use of sway and roll alone — the legs of a pose with only the head's y
// and roll, through the full inverse kinematics (not the plan's linearisation) — and of the
// whole pose; and every command.
struct LateralRun {
  double lateral_use = 0.0, lateral_pose_use = 0.0, total_use = 0.0;
  long guard = 0, unplanned = 0, violations = 0, failed = 0;
  std::vector<double> lengths;
};
LateralRun lateral_run(double budget, double a_y) {
  EngineConfig c = mpc_config();
  c.mpc.lateral_stroke_use_max = budget;
  Engine e(c);
  CommandCheck chk = check_for(e);
  const LegVector& L0 = e.platform().neutral_lengths();
  const auto& lim = c.platform.limits;
  const Vector3 h = c.washout.p_PoH_P;
  const auto use = [&](const LegVector& L) {
    double u = 0.0;
    for (Eigen::Index k = 0; k < 6; ++k)
      u = std::max(u, std::max((L[k] - L0[k]) / (lim.leg_length_max - L0[k]), (L0[k] - L[k]) / (L0[k] - lim.leg_length_min)));
    return u;
  };
  LateralRun r;
  for (int i = 1; i <= 10000; ++i) {
    VehicleState v;
    v.time = i * c.dt;
    const double side = v.time > 1.0 && v.time < 3.0 ? 1.0 : v.time >= 3.0 && v.time < 5.0 ? -1.0 : 0.0;
    v.a_IVo_V = Vector3(v.time > 1.0 && v.time < 7.0 ? 3.0 : 0.0, a_y * side, 0.0);
    const EngineStatus s = e.step(v);
    e.solve_cueing();
    r.guard += (s.flags & kEngineGuardActive) != 0;
    if (i > 30) r.unplanned += (s.flags & kEngineMpcFallback) != 0;
    chk(e.output().legs_command);
    const WashoutOutput& w = e.output().washout;
    const auto legs = [&](Vector3 p, Vector3 rpy) {
      PlatformPose pose;
      pose.R_BP = rotation_from_rpy(rpy);
      pose.p_NoPo_B = p + h - pose.R_BP * h;
      return leg_lengths(e.platform(), pose);
    };
    // The budget's own measure: ∂L/∂y·y + ∂L/∂roll·roll at the plan's pose (central
    // differences here); and what a pose with only that sway and roll takes of the stroke.
    constexpr double d = 1e-6;
    const Vector3 dy(0, d, 0), dr(d, 0, 0);
    const LegVector lat = (legs(w.p_head + dy, w.rpy) - legs(w.p_head - dy, w.rpy)) / (2 * d) * w.p_head.y() +
                          (legs(w.p_head, w.rpy + dr) - legs(w.p_head, w.rpy - dr)) / (2 * d) * w.rpy.x();
    r.lateral_use = std::max(r.lateral_use, use(L0 + lat));
    r.lateral_pose_use = std::max(r.lateral_pose_use, use(legs(Vector3(0, w.p_head.y(), 0), Vector3(w.rpy.x(), 0, 0))));
    r.total_use = std::max(r.total_use, use(e.output().legs_desired.length));
    for (Eigen::Index k = 0; k < 6; ++k) r.lengths.push_back(e.output().legs_command.length[k]);
  }
  r.violations = chk.violations;
  r.failed = e.mpc()->stats().failed;
  return r;
}

}  // namespace

TEST_CASE("mpc: the lateral stroke budget holds sway and roll to their share of the stroke, and nothing else", "[mpc][slow]") {
  // Without the budget sway and roll alone would take 0.95 of the stroke (the whole pose is
  // held to 0.72 by the stroke rows); with 0.11 of it (config/cueing/mpc_few_false_cues.toml)
  // they stay within it, by the budget's own linear measure at the plan's pose (the rows sit
  // at the block ends: + 0.005), while the surge still takes the stroke the budget leaves
  // (above 0.5). A pose of only that sway and roll (the Jacobian at neutral, not at the
  // pitched and surged plan) takes at most a quarter more. Neither run needs the guard or
  // leaves the legs' limits.
  const LateralRun off = lateral_run(0.0, 5.0), on = lateral_run(0.11, 5.0);
  INFO("sway and roll's stroke use: " << off.lateral_use << " without the budget, " << on.lateral_use
                                      << " with 0.11 (a pose of only sway and roll: " << off.lateral_pose_use << ", "
                                      << on.lateral_pose_use << "); whole pose " << off.total_use << ", " << on.total_use);
  CHECK(off.lateral_use > 0.8);
  CHECK(on.lateral_use <= 0.11 + 0.005);
  CHECK(on.lateral_use > 0.1);  // and the budget is used
  CHECK(on.lateral_pose_use <= 1.25 * 0.11);
  CHECK(off.lateral_pose_use > 0.5);
  CHECK(on.total_use > 0.5);
  for (const LateralRun* r : {&off, &on}) {
    CHECK(r->guard == 0);
    CHECK(r->violations == 0);
    CHECK(r->unplanned == 0);
    CHECK(r->failed == 0);
  }
  // A drive without sway or roll never meets the budget's rows: the same commands (to the
  // solver's arithmetic, 1e-9 m) with it as without.
  const LateralRun straight_off = lateral_run(0.0, 0.0), straight_on = lateral_run(0.11, 0.0);
  REQUIRE(straight_on.lengths.size() == straight_off.lengths.size());
  double diff = 0.0;
  for (std::size_t k = 0; k < straight_on.lengths.size(); ++k)
    diff = std::max(diff, std::abs(straight_on.lengths[k] - straight_off.lengths[k]));
  CHECK(diff < 1e-9);
  CHECK(straight_on.total_use > 0.5);
}

namespace {

// A sustained surge (3 m/s² for 6 s): the tilt that cues it makes the driver perceive a pitch
// rate the vehicle does not have. Optionally the vehicle pitches too, smoothly (a rate step
// cannot be followed by any causal cue: the simulator's rate is continuous): up with a half
// sine of `vehicle_pitch_rate_degps` over 1.5 s, then back.
struct SurgeRun {
  std::array<double, 6> false_cue_weight{0, 0, 0, 0, 0, 0};
  std::array<double, 3> perceived_rate_cap{0, 0, 0};  // rad/s
  double pitch_rate_max_degps = 12.0;                 // the plan's own limit
  double vehicle_pitch_rate_degps = 0.0;
};
struct SurgeResult {
  PerceptionScores scores;
  double peak_w_y_error = 0.0;  // peak |perceived pitch rate, simulator − vehicle| (rad/s)
  double peak_w_y_vehicle = 0.0;
};

SurgeResult sustained_surge(const SurgeRun& run) {
  EngineConfig c = mpc_config();
  c.mpc.pitch_rate_max = run.pitch_rate_max_degps * M_PI / 180.0;
  c.mpc.false_cue_weight = run.false_cue_weight;
  c.mpc.perceived_rate_error_max = run.perceived_rate_cap;
  Engine e(c);
  PerceptionErrorScorer scorer(PerceptionReference::from_models(OtolithParams{}, CanalParams{}, Vector3(0, 0, c.washout.gravity)),
                               c.dt);
  SurgeResult r;
  const double q = run.vehicle_pitch_rate_degps * M_PI / 180.0;
  for (int i = 1; i <= 10000; ++i) {
    VehicleState v;
    v.time = i * c.dt;
    v.a_IVo_V = v.time > 1.0 && v.time < 7.0 ? Vector3(3.0, 0.0, 0.0) : Vector3::Zero();
    const double up = v.time > 2.0 && v.time < 3.5 ? std::sin(M_PI * (v.time - 2.0) / 1.5) : 0.0;
    const double down = v.time > 4.0 && v.time < 5.5 ? std::sin(M_PI * (v.time - 4.0) / 1.5) : 0.0;
    v.w_IV_V = Vector3(0.0, q * (up - down), 0.0);
    (void)e.step(v);
    e.solve_cueing();
    const auto& o = e.output();
    scorer.add(o.perceived_vehicle, o.perceived_simulator);
    r.peak_w_y_error = std::max(r.peak_w_y_error, std::abs(o.perceived_simulator.w.y() - o.perceived_vehicle.w.y()));
    r.peak_w_y_vehicle = std::max(r.peak_w_y_vehicle, std::abs(o.perceived_vehicle.w.y()));
  }
  r.scores = scorer.scores();
  return r;
}

}  // namespace

TEST_CASE("mpc: the false-cue dead-zone keeps the perceived pitch rate below its threshold", "[mpc][slow]") {
  // Without the dead-zone the tilt is perceived: a false cue (|s| > δ where the vehicle has
  // no pitch rate) for a while. With it (1e4 on w_y: nearly a constraint) the perceived pitch
  // rate stays within the band, 0.9 δ (+ what one block end to the next lets through), and
  // the surge is still cued: the perceived surge's error less than 1.6x (1.47x).
  const CanalParams can;
  const double th = can.threshold(1);
  SurgeRun dead_zone;
  dead_zone.false_cue_weight = {0, 0, 0, 0, 1e4, 0};
  const SurgeResult r_off = sustained_surge(SurgeRun{}), r_on = sustained_surge(dead_zone);
  const PerceptionScores &off = r_off.scores, &on = r_on.scores;
  const double peak_off = r_off.peak_w_y_error, peak_on = r_on.peak_w_y_error;
  const auto& w_off = off.axes[4];
  const auto& w_on = on.axes[4];
  WARN("perceived pitch rate: peak " << peak_off * 180 / M_PI << " -> " << peak_on * 180 / M_PI << " deg/s (threshold "
                                     << th * 180 / M_PI << "), false-cue time " << w_off.false_cue_time << " -> "
                                     << w_on.false_cue_time << " s; perceived surge rms error " << off.axes[0].rms_error
                                     << " -> " << on.axes[0].rms_error << " m/s²");
  REQUIRE(w_off.false_cue_time > 0.5);  // there is something to remove
  CHECK(w_on.false_cue_time < 0.1 * w_off.false_cue_time);
  CHECK(peak_on < 1.05 * th);
  CHECK(peak_off > 1.5 * th);
  CHECK(on.axes[0].rms_error < 1.6 * off.axes[0].rms_error);
  CHECK(on.axes[0].rms_error < 0.9 * 3.0);  // still a cue: well below the vehicle's 3 m/s² left uncued
}

TEST_CASE("mpc: the perceived angular-rate cap holds the perceived pitch-rate error, about the vehicle's", "[mpc][slow]") {
  // The sustained surge with the plan's pitch rate allowed up to 20 °/s: uncapped, the MPC
  // tilts fast and the driver perceives a pitch rate the vehicle does not have well beyond
  // 4 °/s. With the cap [0, 4, 0] °/s the perceived error stays at the cap (+ what passes
  // between the plan's block ends and the linearisation: 10 %), and the surge is still cued.
  const double cap = 4.0 * M_PI / 180.0;
  SurgeRun run;
  run.pitch_rate_max_degps = 20.0;
  const SurgeResult r_free = sustained_surge(run);
  run.perceived_rate_cap = {0, cap, 0};
  const SurgeResult r_cap = sustained_surge(run);
  const PerceptionScores &free = r_free.scores, &capped = r_cap.scores;
  const double peak_free = r_free.peak_w_y_error, peak_cap = r_cap.peak_w_y_error;
  WARN("perceived pitch-rate error, peak: " << peak_free * 180 / M_PI << " -> " << peak_cap * 180 / M_PI
                                            << " deg/s (cap 4); perceived surge rms error " << free.axes[0].rms_error << " -> "
                                            << capped.axes[0].rms_error << " m/s²");
  CHECK(peak_free > 1.5 * cap);  // there is something to hold
  CHECK(peak_cap < 1.1 * cap);
  CHECK(capped.axes[0].rms_error < 0.9 * 3.0);  // still a cue
  // The cap is about the vehicle's perception, not about rest: with the vehicle pitching at
  // up to 6 °/s (perceived well beyond the cap) the error still stays at the cap, so the
  // simulator follows the vehicle's pitch at least that far (about rest, the error would
  // reach the vehicle's perceived peak). It follows no farther: a pitch tilts gravity into a
  // false surge cue, which weighs more.
  run.vehicle_pitch_rate_degps = 6.0;
  const SurgeResult r_pitching = sustained_surge(run);
  const double peak_err = r_pitching.peak_w_y_error, peak_vehicle = r_pitching.peak_w_y_vehicle;
  WARN("vehicle pitching at up to 6 deg/s (perceived peak " << peak_vehicle * 180 / M_PI
                                                              << " deg/s): perceived pitch-rate error peak "
                                                              << peak_err * 180 / M_PI << " deg/s");
  REQUIRE(peak_vehicle > 1.3 * cap);
  CHECK(peak_err < 1.1 * cap);
}

TEST_CASE("mpc: late, failed and non-finite solves end in a smooth, safe command", "[mpc][slow]") {
  EngineConfig c = mpc_config();
  Engine e(c);
  CommandCheck chk = check_for(e);
  MpcCueing& mpc = *e.mpc();
  long late = 0, failed = 0, fallback = 0;
  const auto drive = [&](int from, int to, bool solve) {
    for (int i = from; i <= to; ++i) {
      VehicleState v;
      v.time = i * c.dt;
      v.a_IVo_V = Vector3(3.0 * std::sin(0.7 * v.time), 2.0 * std::sin(1.3 * v.time), 0.0);
      v.w_IV_V = Vector3(0.0, 0.0, 0.2 * std::sin(0.9 * v.time));
      const EngineStatus s = e.step(v);
      if (solve) e.solve_cueing();
      late += (s.flags & kEngineMpcLate) != 0;
      failed += (s.flags & kEngineMpcFailed) != 0;
      fallback += (s.flags & kEngineMpcFallback) != 0;
      chk(e.output().legs_command);
    }
  };
  drive(1, 3000, true);
  CHECK(late + failed == 0);
  // A stalled solver: no plan for 3 s. Every due plan is late; the last plan runs out after
  // its 2 s and the head returns to neutral.
  drive(3001, 6000, false);
  CHECK(late >= 290);
  CHECK(fallback > 500);
  // The solver is back: the late plans (of requests given up) are discarded, new ones used.
  const long fallback_before = fallback;
  drive(6001, 7000, true);
  CHECK(fallback - fallback_before < 40);
  // A failed solve and a plan with a NaN jerk: refused, flagged, the last plan goes on.
  mpc.inject_fault(MpcCueing::Fault::Fail);
  drive(7001, 7100, true);
  mpc.inject_fault(MpcCueing::Fault::NotFinite);
  drive(7101, 7200, true);
  CHECK(failed == 2);
  CHECK(mpc.stats().failed == 2);
  drive(7201, 9000, true);
  INFO(late << " late, " << failed << " failed, " << fallback << " fallback ticks, " << chk.violations << " violations");
  CHECK(chk.violations == 0);
  CHECK(e.output().legs_command.length.allFinite());
}

TEST_CASE("mpc: a worker thread gives the same commands, to the bit, as solving inline", "[mpc][slow]") {
  // The daemon solves in a worker; replay and the OMCT solve inline. A plan requested at
  // tick k drives the ticks after k + delay either way, so while no solve is late the two
  // must agree exactly. (The loop here waits for the worker only to keep it from being late
  // on a loaded machine; the worker never sees the loop's state but through the requests.)
  const EngineConfig c = mpc_config();
  Engine inline_engine(c), threaded(c);
  std::atomic<bool> stop{false};
  std::thread worker([&] {
    while (!stop) {
      if (!threaded.solve_cueing()) std::this_thread::yield();
    }
  });
  long first_difference = 0;
  for (int i = 1; i <= 4000 && first_difference == 0; ++i) {
    VehicleState v;
    v.time = i * c.dt;
    v.a_IVo_V = Vector3(4.0 * std::sin(0.5 * v.time), 0.0, 0.5 * std::sin(3.0 * v.time));
    v.w_IV_V = Vector3(0.0, 0.05 * std::sin(2.0 * v.time), 0.1 * std::sin(0.4 * v.time));
    inline_engine.step(v);
    inline_engine.solve_cueing();
    threaded.step(v);
    while (threaded.mpc()->solves_done() < threaded.mpc()->requests_posted()) std::this_thread::yield();
    const auto& a = inline_engine.output().legs_command.length;
    const auto& b = threaded.output().legs_command.length;
    if (std::memcmp(a.data(), b.data(), sizeof(double) * 6) != 0) first_difference = i;
  }
  stop = true;
  worker.join();
  CHECK(first_difference == 0);
  CHECK(threaded.mpc()->stats().late == 0);
  CHECK(threaded.mpc()->stats().solves == 400);
}

TEST_CASE("mpc: violent seeded input never commands beyond the legs' limits", "[mpc][guard][slow]") {
  // Both shipped MPCs: the default and the one with the false-cue dead-zone (more rows).
  for (const char* file : {"motioncue_mpc.toml", "motioncue_mpc_few_false_cues.toml"}) {
    EngineConfig c = load_engine_config(test::config_dir() / file);
    c.plant_enabled = false;
    Engine e(c);
    CommandCheck chk = check_for(e);
    std::mt19937_64 rng(1404);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    VehicleState v;
    for (int i = 1; i <= 6000; ++i) {
      v.time = i * c.dt;
      if (i % 150 == 0) v.a_IVo_V = Vector3(25.0 * u(rng), 25.0 * u(rng), 15.0 * u(rng));
      if (i % 230 == 0) v.w_IV_V = Vector3(2.0 * u(rng), 2.0 * u(rng), 2.0 * u(rng));
      if (i % 997 == 0) v.a_IVo_V.x() = std::numeric_limits<double>::quiet_NaN();
      e.step(v);
      e.solve_cueing();
      chk(e.output().legs_command);
      if (i % 997 == 0) v.a_IVo_V.x() = 0.0;
    }
    INFO(file << ": " << chk.violations << " violations; MPC failed " << e.mpc()->stats().failed << " of "
              << e.mpc()->stats().solves);
    CHECK(chk.violations == 0);
    CHECK(e.mpc()->stats().failed <= 5);  // the NaN samples are rejected, not planned on (501 of 600 once)
  }
}

TEST_CASE("engine: a non-finite vehicle sample is rejected, what the driver perceives and the MPC carry on", "[mpc][engine]") {
  // One NaN sample at 1 s in a smooth drive, an infinite rate at 2 s. The cueing holds its last good sample; the
  // vestibular models of the vehicle and of the MPC's reference must hold theirs too: once a
  // NaN entered those filters the perceived vehicle was NaN for the rest of the drive (the
  // perception scores with it), and every later MPC solve failed, the platform parked at
  // neutral by the fallback.
  for (const char* file : {"motioncue.toml", "motioncue_mpc.toml"}) {
    INFO(file);
    EngineConfig c = load_engine_config(test::config_dir() / file);
    c.plant_enabled = false;
    Engine e(c);
    long non_finite = 0, rejected = 0, fallback_late = 0;
    for (int i = 1; i <= 3000; ++i) {
      VehicleState v;
      v.time = i * c.dt;
      v.a_IVo_V = Vector3(2.0 * std::sin(1.5 * v.time), 1.0 * std::sin(0.9 * v.time), 0.0);
      v.w_IV_V = Vector3(0.0, 0.0, 0.2 * std::sin(0.7 * v.time));
      if (i == 1000) v.a_IVo_V.y() = std::numeric_limits<double>::quiet_NaN();
      if (i == 2000) v.w_IV_V.x() = std::numeric_limits<double>::infinity();
      const EngineStatus s = e.step(v);
      e.solve_cueing();
      rejected += (s.flags & kEngineInputRejected) != 0;
      if (i > 1100) fallback_late += (s.flags & kEngineMpcFallback) != 0;
      const EngineOutput& o = e.output();
      non_finite += !(o.perceived_vehicle.f.allFinite() && o.perceived_vehicle.w.allFinite() &&
                      o.perceived_simulator.f.allFinite() && o.perceived_simulator.w.allFinite() &&
                      o.legs_command.length.allFinite());
    }
    INFO(rejected << " ticks rejected");
    CHECK(rejected == 2);  // those two samples, nothing after them
    CHECK(non_finite == 0);
    if (e.mpc()) {
      CHECK(e.mpc()->stats().failed == 0);
      CHECK(fallback_late == 0);
    }
  }
}

TEST_CASE("mpc: the unconstrained law is the linear system the OMCT measures (0.5 %, 0.5°)", "[mpc][omct][slow]") {
  // Where no constraint of the plan is active, the MPC is a linear time-invariant law; its
  // exact response (OmctLinearModel: the closed loop at the MPC step with the delay, the
  // fundamental of its 1 kHz output) must be what the OMCT measures. Heave (no tilt, far
  // from the stroke) at four frequencies, yaw and surge where the stroke is not reached.
  const EngineConfig c = mpc_config();
  const OmctLinearModel model(c);
  const OmctOptions opt = OmctOptions::short_run();
  int compared = 0;
  for (const auto& [name, k] : std::vector<std::pair<const char*, int>>{
           {"heave", 2}, {"heave", 6}, {"heave", 9}, {"heave", 11}, {"yaw", 10}, {"surge", 11}, {"pitch", 11}}) {
    const OmctTest& t = omct_test(name);
    const OmctPoint p = run_omct_point(c, t, omct_frequency(k), opt);
    const std::complex<double> H = model.response(t, p.omega, opt);
    const double gain = std::abs(std::abs(p.cueing) / std::abs(H) - 1.0), phase = std::abs(std::arg(p.cueing / H)) * 180 / M_PI;
    INFO(name << " at " << p.omega << " rad/s: measured " << std::abs(p.cueing) << " ∠" << std::arg(p.cueing) * 180 / M_PI
              << "°, linear law " << std::abs(H) << " ∠" << std::arg(H) * 180 / M_PI << "°; limits "
              << omct_limit_names(p.cueing_limits));
    if (p.cueing_limits != kOmctNone) continue;  // a constraint acted: not the linear law
    ++compared;
    CHECK(gain < 0.005);
    CHECK(phase < 0.5);
  }
  CHECK(compared >= 5);
}
