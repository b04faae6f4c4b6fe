// Perception-error scoring: zero for identical signals, the definitions on signals with
// known answers, and a strictly positive error for the default tuning on the thesis's Case 1.
#include <catch2/catch.hpp>

#include "motioncue/engine/engine.hpp"
#include "motioncue/perception/perception_error.hpp"
#include "support/cueing_support.hpp"

using namespace motioncue;

namespace {
constexpr double kDt = 1e-3;
const PerceptionReference& reference() {
  static const PerceptionReference r =
      PerceptionReference::from_models(OtolithParams{}, CanalParams{}, Vector3(0.0, 0.0, 9.81));
  return r;
}
}  // namespace

TEST_CASE("perception error: identical vehicle and simulator signals score zero", "[perception]") {
  PerceptionErrorScorer s(reference(), kDt);
  VestibularModel model(kDt);
  model.reset(Vector3(0, 0, 9.81));
  for (int i = 1; i <= 20000; ++i) {
    const double t = i * kDt;
    const Perceived p = model.step(Vector3(2.0 * std::sin(0.7 * t), -1.0 * std::sin(1.3 * t), 9.81 + 0.5 * std::sin(2 * t)),
                                   Vector3(0.1 * std::sin(t), 0.05 * std::cos(0.4 * t), 0.2 * std::sin(0.9 * t)));
    s.add(p, p);
  }
  const PerceptionScores r = s.scores();
  CHECK(r.samples == 20000);
  CHECK(r.duration == Approx(20.0));
  CHECK(r.error_index == 0.0);
  for (int k = 0; k < kPerceptionAxes; ++k) {
    INFO(perception_axis_name(k));
    const PerceptionAxisScore& a = r.axes[std::size_t(k)];
    CHECK(a.rms_error == 0.0);
    CHECK(a.peak_error == 0.0);
    CHECK(a.above_threshold_time == 0.0);
    CHECK(a.false_cues == 0);
    CHECK(a.false_cue_time == 0.0);
    CHECK(a.correlation == Approx(1.0).epsilon(1e-9));
    CHECK(a.rms_vehicle > 0.0);
  }
}

TEST_CASE("perception error: the definitions on sinusoids with known answers", "[perception]") {
  // Perceived f_x of the vehicle v = A sin ωt over 10 whole periods; the simulator gives
  // half of it (right direction), or its opposite (wrong direction).
  const double A = 1.0, w = 2 * M_PI, th = reference().threshold[0];  // 0.17 m/s²
  const int n = 10000;                                                // 10 s, 10 periods
  for (double ratio : {0.5, -1.0}) {
    PerceptionErrorScorer s(reference(), kDt);
    for (int i = 0; i < n; ++i) {
      Perceived v, m;
      v.f.z() = m.f.z() = 0.4 * 9.81;  // at rest on z
      v.f.x() = A * std::sin(w * i * kDt);
      m.f.x() = ratio * v.f.x();
      s.add(v, m);
    }
    const PerceptionAxisScore a = s.scores().axes[0];
    const double e = std::abs(1.0 - ratio) * A;  // error amplitude
    INFO("ratio " << ratio);
    CHECK(a.rms_error == Approx(e / std::sqrt(2.0)).epsilon(1e-6));
    CHECK(a.peak_error == Approx(e).epsilon(1e-6));
    CHECK(a.correlation == Approx(ratio > 0 ? 1.0 : -1.0).epsilon(1e-9));
    // |e sin| > δ for the fraction 1 − (2/π) asin(δ/e) of the time (±1 sample at each of the
    // 40 threshold crossings).
    CHECK(a.above_threshold_time == Approx(10.0 * (1.0 - 2.0 / M_PI * std::asin(th / e))).margin(0.04));
    if (ratio > 0) {
      CHECK(a.false_cues == 0);
      CHECK(a.false_cue_time == 0.0);
    } else {
      // Every half period the simulator is perceived, above δ, against the vehicle.
      CHECK(a.false_cues == 20);
      CHECK(a.false_cue_time == Approx(10.0 * (1.0 - 2.0 / M_PI * std::asin(th / A))).margin(0.04));
    }
    // The untouched axes: no error, no correlation (constant), nothing perceived.
    CHECK(s.scores().axes[2].rms_error == 0.0);
    CHECK(std::isnan(s.scores().axes[2].correlation));
    CHECK(s.scores().axes[2].false_cues == 0);
  }
}

TEST_CASE("perception error: motion on the simulator where the vehicle has none is a false cue", "[perception]") {
  PerceptionErrorScorer s(reference(), kDt);
  for (int i = 0; i < 3000; ++i) {
    Perceived v, m;
    v.f.z() = m.f.z() = 0.4 * 9.81;
    m.w.y() = (i >= 1000 && i < 2000) ? 0.1 : 0.0;  // 5.7°/s > 3°/s for 1 s
    s.add(v, m);
  }
  const PerceptionAxisScore a = s.scores().axes[4];
  CHECK(a.false_cues == 1);
  CHECK(a.false_cue_time == Approx(1.0));
  CHECK(a.above_threshold_time == Approx(1.0));
  CHECK(a.peak_error == Approx(0.1));
}

TEST_CASE("perception error: the default tuning on thesis Case 1 scores a strictly positive error", "[perception][thesis]") {
  EngineConfig c = load_engine_config(test::config_dir() / "motioncue.toml");
  c.servo.plant.integrator = PlantIntegrator::Rk4;
  Engine e(c);
  PerceptionErrorScorer s(reference(), c.dt);
  const auto tc = test::thesis_case(1);
  HalfCar car(c.vehicle.half_car, c.dt);
  car.reset(tc.initial_speed);
  for (int i = 1; i <= 20000; ++i) {
    const double t = i * c.dt;
    e.step(car.step(tc.a_x.value(t), tc.yaw_rate.value(t)));
    s.add(e.output().perceived_vehicle, e.output().perceived_simulator);
  }
  const PerceptionScores r = s.scores();
  const PerceptionAxisScore& fx = r.axes[0];
  INFO("f_x: rms error " << fx.rms_error << " m/s², peak " << fx.peak_error << ", correlation " << fx.correlation
                         << ", above threshold " << fx.above_threshold_time << " s, false cues " << fx.false_cues
                         << "; error index " << r.error_index);
  CHECK(r.error_index > 0.0);
  CHECK(fx.rms_error > 0.0);
  // 5 m/s² for 4 s cannot be sustained on ±0.25 m: 0.4·0.95 of it at best, by tilt.
  CHECK(fx.rms_error > 0.3);
  CHECK(fx.peak_error > 1.0);
  CHECK(fx.above_threshold_time > 2.0);
  // … but the cue is in the right direction.
  CHECK(fx.correlation > 0.5);
  // The tilt is rate-limited to the rotation threshold: the pitch rate is barely perceived.
  CHECK(r.axes[4].peak_error < 3.0 * r.axes[4].threshold);
}
