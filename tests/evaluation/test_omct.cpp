// The Objective Motion Cueing Test: the cueing chain's measured response against the exact
// discrete response of its configured linear filters, a pure delay, what touching a limit
// looks like, and the whole chain against the cueing chain.
#include <catch2/catch.hpp>

#include "motioncue/tools/omct.hpp"
#include "motioncue/tools/omct_report.hpp"
#include "motioncue/vehicle/input_conditioning.hpp"
#include "support/cueing_support.hpp"

using namespace motioncue;

namespace {

EngineConfig engine_config(const char* file, bool plant) {
  EngineConfig c = load_engine_config(test::config_dir() / file);
  c.plant_enabled = plant;
  c.servo.plant.integrator = PlantIntegrator::Rk4;
  return c;
}

struct Deviation {
  double gain = 0.0, phase_deg = 0.0;
};

// Relative gain error and phase error (deg) of `measured` against `expected`.
Deviation deviation(std::complex<double> measured, std::complex<double> expected) {
  return {std::abs(std::abs(measured) / std::abs(expected) - 1.0), std::abs(std::arg(measured / expected)) * 180 / M_PI};
}

// Every test at every frequency, cueing chain (plant off): within 0.5 % and 0.2° of the
// exact discrete response of the linear filters, no limit touched, steady. (Measured 0.05 %
// and 0.03°; 0.2° catches the half tick of acceleration lag, 0.45° at 15.85 rad/s, that the
// engine once had when it fell back to the FK of the guard's legs.)
void check_against_linear_filters(const std::string& file, const EngineConfig& c, const OmctOptions& opt) {
  const ClassicalWashout washout(omct_engine_config(c).washout, c.dt);
  const InputConditioning input(c.input, c.dt, c.washout.gravity);  // the engine's low-passes come first
  const std::vector<OmctPoint> pts = run_omct(c, omct_tests(), opt, 1);
  REQUIRE(pts.size() == omct_tests().size() * kOmctFrequencies);
  Deviation worst;
  for (const OmctPoint& p : pts) {
    const std::complex<double> H = omct_linear_response(washout, *p.test, p.omega, opt, &input);
    const Deviation d = deviation(p.cueing, H);
    worst.gain = std::max(worst.gain, d.gain);
    worst.phase_deg = std::max(worst.phase_deg, d.phase_deg);
    INFO(file << ": " << p.test->name << " at " << p.omega << " rad/s, amplitude " << p.amplitude << ": measured "
              << std::abs(p.cueing) << " ∠" << std::arg(p.cueing) * 180 / M_PI << "°, linear filters " << std::abs(H)
              << " ∠" << std::arg(H) * 180 / M_PI << "°; limits " << omct_limit_names(p.cueing_limits));
    CHECK(p.cueing_limits == kOmctNone);
    CHECK(d.gain < 0.005);
    CHECK(d.phase_deg < 0.2);
  }
  WARN(file << ": worst cueing-chain deviation from the exact discrete response: gain " << worst.gain * 100
            << " %, phase " << worst.phase_deg << "°");
}

void check_against_linear_filters(const char* file, const OmctOptions& opt) {
  check_against_linear_filters(file, engine_config(file, false), opt);
}

}  // namespace

TEST_CASE("OMCT: the twelve frequencies and the amplitude schedules", "[omct]") {
  REQUIRE(kOmctFrequencies == 12);
  CHECK(omct_frequency(0) == Approx(0.1));
  CHECK(omct_frequency(5) == Approx(1.0));
  CHECK(omct_frequency(11) == Approx(15.849).epsilon(1e-4));
  for (int k = 0; k < 12; ++k) CHECK(omct_frequency(k) == Approx(test::omct_frequency(k)));
  REQUIRE(omct_tests().size() == 10);
  for (const OmctTest& t : omct_tests()) {
    INFO(t.name);
    CHECK(omct_test(t.name).name == t.name);
    for (int k = 0; k < 12; ++k) {
      const double w = omct_frequency(k), A = t.amplitude_at(w);
      CHECK(A > 0.0);
      CHECK(A <= t.amplitude);
      if (is_rotation(t.input)) CHECK(A * w <= 0.1 + 1e-12);  // rate amplitude ≤ 0.1 rad/s
    }
  }
  CHECK_THROWS_AS(omct_test("pitchh"), ConfigError);
  OmctOptions bad;
  bad.cycles = 0;
  CHECK_THROWS_WITH(bad.validate(), Catch::Contains("--cycles"));
}

TEST_CASE("OMCT: default tuning, cueing chain within 0.5 % and 0.2° of its exact discrete linear response", "[omct][slow]") {
  check_against_linear_filters("motioncue.toml", OmctOptions::short_run());
}

TEST_CASE("OMCT: conservative tuning, cueing chain within 0.5 % and 0.2° of its exact discrete linear response", "[omct][slow]") {
  check_against_linear_filters("motioncue_conservative.toml", OmctOptions::short_run());
}

TEST_CASE("OMCT: aggressive tuning, cueing chain within 0.5 % and 0.2° of its exact discrete linear response", "[omct][slow]") {
  check_against_linear_filters("motioncue_aggressive.toml", OmctOptions::short_run());
}

TEST_CASE("OMCT: Reid & Nahon's translational frame, cueing chain within 0.5 % and 0.2° of its linear response", "[omct][slow]") {
  // The translational channel then also high-passes gravity's share of the simulator's tilt:
  // a model without that term is 65 % and 92° off in surge at low frequencies.
  EngineConfig c = engine_config("motioncue.toml", false);
  c.washout.translational_frame = TranslationalFrame::ReidNahon;
  check_against_linear_filters("motioncue.toml with translational_frame = reid_nahon", c, OmctOptions::short_run());
  // And the two frames' models do differ: without the gravity term the model is far off.
  EngineConfig d = c;
  d.washout.translational_frame = TranslationalFrame::SimulatorAttitude;
  const ClassicalWashout rn(c.washout, c.dt), sa(d.washout, d.dt);
  const OmctOptions opt = OmctOptions::short_run();
  double largest = 0.0;
  std::string where;
  for (const OmctTest& t : omct_tests())
    for (int k = 0; k < kOmctFrequencies; ++k) {
      const auto H_rn = omct_linear_response(rn, t, omct_frequency(k), opt);
      const auto H_sa = omct_linear_response(sa, t, omct_frequency(k), opt);
      const double rel = std::abs(H_rn - H_sa) / std::abs(H_rn);
      if (rel > largest) {
        largest = rel;
        where = std::string(t.name) + " at " + std::to_string(omct_frequency(k)) + " rad/s";
      }
    }
  INFO("largest difference between the frames' models: " << largest * 100 << " % (" << where << ")");
  CHECK(largest > 0.2);
}

TEST_CASE("OMCT: pure rotation without gravity's tilt matches its own linear response", "[omct][slow]") {
  // Without the gravity component the pitch → surge false cue is the simulator's own
  // tilt, −g·θ_sim, alone.
  const EngineConfig c = engine_config("motioncue.toml", false);
  OmctOptions opt = OmctOptions::short_run();
  opt.rotation_tilts_gravity = false;
  const ClassicalWashout washout(c.washout, c.dt);
  const InputConditioning input(c.input, c.dt, c.washout.gravity);
  for (const char* name : {"pitch", "pitch_to_surge", "roll_to_sway"})
    for (int k : {0, 4, 8, 11}) {
      const OmctTest& t = omct_test(name);
      const OmctPoint p = run_omct_point(c, t, omct_frequency(k), opt);
      const std::complex<double> H = omct_linear_response(washout, t, p.omega, opt, &input);
      // With gravity the low-frequency pitch is reproduced by tilt coordination; without it,
      // only the high-passed rotation is left: the two models must differ.
      OmctOptions with = opt;
      with.rotation_tilts_gravity = true;
      const std::complex<double> Hg = omct_linear_response(washout, t, p.omega, with, &input);
      INFO(name << " at " << p.omega << " rad/s: measured " << p.cueing << ", model " << H << ", model with gravity " << Hg);
      CHECK(p.cueing_limits == kOmctNone);
      CHECK(deviation(p.cueing, H).gain < 0.01);
      CHECK(deviation(p.cueing, H).phase_deg < 1.0);
      if (k == 0) CHECK(std::abs(Hg - H) > 0.5 * std::abs(H));
    }
}

TEST_CASE("OMCT: an input delay of 40 ms shows up as a phase lag of ω·τ, the gain unchanged", "[omct][delay][slow]") {
  const EngineConfig c = engine_config("motioncue.toml", false);
  OmctOptions plain = OmctOptions::short_run(), delayed = plain;
  delayed.input_delay = 0.040;
  for (const char* name : {"surge", "pitch"})
    for (int k : {3, 7, 9, 11}) {
      const OmctTest& t = omct_test(name);
      const double w = omct_frequency(k);
      const OmctPoint a = run_omct_point(c, t, w, plain), b = run_omct_point(c, t, w, delayed);
      const double lag_deg = -std::arg(b.cueing / a.cueing) * 180 / M_PI;
      INFO(name << " at " << w << " rad/s: measured lag " << lag_deg << "°, ω·τ = " << w * 0.040 * 180 / M_PI << "°");
      CHECK(lag_deg == Approx(w * 0.040 * 180 / M_PI).margin(0.05));
      CHECK(std::abs(b.cueing) == Approx(std::abs(a.cueing)).epsilon(1e-3));
      CHECK(b.cueing_limits == kOmctNone);
    }
}

TEST_CASE("OMCT: a large input touches the tilt rate limit, is reported, and is no longer linear", "[omct][limits]") {
  const EngineConfig c = engine_config("motioncue.toml", false);
  const OmctOptions opt = OmctOptions::short_run();
  const ClassicalWashout washout(c.washout, c.dt);
  OmctTest big = omct_test("surge_to_pitch");
  big.amplitude = 4.0;  // m/s²: the tilt target moves at ≈ 0.38·4/g·1.5 rad/s ≈ 5°/s
  const OmctPoint p = run_omct_point(c, big, 3.0, opt);
  INFO("limits: " << omct_limit_names(p.cueing_limits) << ", measured " << p.cueing << ", linear "
                  << omct_linear_response(washout, big, 3.0, opt));
  CHECK((p.cueing_limits & kOmctTiltRate) != 0);
  CHECK(omct_limit_names(p.cueing_limits).find("tilt_rate") != std::string::npos);
  CHECK(deviation(p.cueing, omct_linear_response(washout, big, 3.0, opt)).gain > 0.05);
}

TEST_CASE("OMCT: the whole chain's attitude follows the cueing chain within 0.1 % and 0.1°", "[omct][whole][slow]") {
  // The shipped plant (reference load model): the actual pose is the forward kinematics of
  // the plant's leg lengths. The servo's reference is the command at the start of each
  // period; when it was the command at its end, the attitude led by one tick (0.91° at
  // 15.85 rad/s, docs/evaluation.md), which this bound catches.
  const EngineConfig c = engine_config("motioncue.toml", true);
  const OmctOptions opt = OmctOptions::short_run();
  for (const char* name : {"pitch", "yaw"})
    for (int k : {0, 5, 11}) {
      const OmctPoint p = run_omct_point(c, omct_test(name), omct_frequency(k), opt);
      const std::complex<double> r = p.whole / p.cueing;
      INFO(name << " at " << p.omega << " rad/s: whole/cueing " << std::abs(r) << " ∠" << std::arg(r) * 180 / M_PI
                << "°; limits " << omct_limit_names(p.whole_limits));
      REQUIRE(p.has_whole);
      CHECK(p.whole_limits == kOmctNone);
      CHECK(std::abs(std::abs(r) - 1.0) < 0.001);
      CHECK(std::abs(std::arg(r)) * 180 / M_PI < 0.1);
    }
}

TEST_CASE("OMCT: with either load model the whole chain's specific force follows the cueing chain", "[omct][whole][slow]") {
  // Specific force needs the actual acceleration, the plant's mean over each tick (its leg
  // velocities' change) through J⁻¹: within 2 % and 1° up to 15.85 rad/s, with the reference
  // load model (the thesis's) and with the platform's inertia coupled into the actuators.
  // (Taken from the equation of motion at the tick's end instead, the reference model's
  // piston ringing near 217 Hz aliased in: heave −15 %, pitch → surge ×4.5 at 15.85 rad/s.)
  // Pitch → surge at the head is the small difference of the {P} origin's acceleration and
  // α × (R h) (the head is 1 m above {P}), about 15 times smaller than each; the mean over a
  // tick lags by half a tick, 0.45° at 15.85 rad/s.
  for (LoadModel model : {LoadModel::Reference, LoadModel::Coupled}) {
    EngineConfig c = engine_config("motioncue.toml", true);
    c.servo.plant.load_model = model;
    const OmctOptions opt = OmctOptions::short_run();
    for (const char* name : {"surge", "heave", "pitch_to_surge"})
      for (int k : {2, 8, 11}) {
        const OmctPoint p = run_omct_point(c, omct_test(name), omct_frequency(k), opt);
        const std::complex<double> r = p.whole / p.cueing;
        INFO((model == LoadModel::Coupled ? "coupled" : "reference")
             << " load model, " << name << " at " << p.omega << " rad/s: whole/cueing " << std::abs(r) << " ∠"
             << std::arg(r) * 180 / M_PI << "°; limits " << omct_limit_names(p.whole_limits));
        CHECK(p.whole_limits == kOmctNone);
        CHECK(std::abs(std::abs(r) - 1.0) < 0.02);
        CHECK(std::abs(std::arg(r)) * 180 / M_PI < 1.0);
      }
  }
}

TEST_CASE("OMCT: phases are unwrapped next to the model's", "[omct]") {
  CHECK(omct_phase_near(std::polar(1.0, 170 * M_PI / 180), -185.0) == Approx(-190.0));
  CHECK(omct_phase_near(std::polar(1.0, -10 * M_PI / 180), 5.0) == Approx(-10.0));
  CHECK(omct_phase_near(std::polar(1.0, -170 * M_PI / 180), 175.0) == Approx(190.0));
}

TEST_CASE("OMCT: the default input conditioning costs at most 5° of phase at 3.98 rad/s on every direct test",
          "[omct][input_conditioning][slow]") {
  const EngineConfig on = engine_config("motioncue.toml", false);
  EngineConfig off = on;
  off.input.fade_in = 0.0;
  for (auto& l : off.input.specific_force) l.order = 0;
  for (auto& l : off.input.angular_rate) l.order = 0;
  off.input.force_spike_rate = off.input.rate_spike_rate = 0.0;
  const double omega = omct_frequency(8);
  REQUIRE(omega == Approx(3.98).epsilon(1e-3));
  const OmctOptions opt = OmctOptions::short_run();
  const InputConditioning input(on.input, on.dt, on.washout.gravity);
  for (const char* name : {"pitch", "roll", "yaw", "surge", "sway", "heave"}) {
    const OmctTest& t = omct_test(name);
    const OmctPoint a = run_omct_point(on, t, omega, opt), b = run_omct_point(off, t, omega, opt);
    const double dphase = std::arg(a.cueing / b.cueing) * 180 / M_PI;
    const double dgain = std::abs(a.cueing) / std::abs(b.cueing) - 1.0;
    // The low-pass alone, from its exact discrete response (the axis the test excites).
    const int k = (t.input == OmctAxis::Roll || t.input == OmctAxis::Surge) ? 0 : (t.input == OmctAxis::Pitch || t.input == OmctAxis::Sway) ? 1 : 2;
    const bool rotation = t.input == OmctAxis::Roll || t.input == OmctAxis::Pitch || t.input == OmctAxis::Yaw;
    const double expected = std::arg(rotation ? input.rate_response(k, omega) : input.force_response(k, omega)) * 180 / M_PI;
    std::printf("OMCT %s at %.2f rad/s: the input conditioning costs %.2f deg of phase, %.3f %% of gain\n", name, omega,
                -dphase, dgain * 100);
    INFO(name << ": phase cost " << -dphase << "°, low-pass " << -expected << "°, limits " << omct_limit_names(a.cueing_limits));
    CHECK(std::abs(dphase) <= 5.0);
    CHECK(std::abs(dgain) < 0.01);
    CHECK(a.cueing_limits == kOmctNone);
    if (t.input != OmctAxis::Pitch && t.input != OmctAxis::Roll)  // (pitch and roll also tilt gravity: f and ω filtered alike)
      CHECK(dphase == Approx(expected).margin(0.2));
  }
}

TEST_CASE("OMCT: a spike rate below the test's reports input_spike in limit_touched", "[omct][input_conditioning]") {
  EngineConfig c = engine_config("motioncue.toml", false);
  c.input.force_spike_rate = 0.5;  // m/s³: the surge sinusoid's 0.3·3.98 exceeds it
  const OmctPoint p = run_omct_point(c, omct_test("surge"), omct_frequency(8), OmctOptions::short_run());
  CHECK((p.cueing_limits & kOmctInputSpike) != 0);
  CHECK_THAT(omct_limit_names(p.cueing_limits), Catch::Contains("input_spike"));
}
