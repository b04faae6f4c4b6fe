// Input conditioning (vehicle/input_conditioning.hpp): the low-pass against the analytic
// Butterworth response, its rate output against the derivative of its value, isolated spikes
// held and real steps let through, the fade from rest (never a 1 g drop), pass-through.
#include <catch2/catch.hpp>

#include <cmath>
#include <complex>
#include <random>

#include "motioncue/vehicle/input_conditioning.hpp"

using namespace motioncue;

namespace {
constexpr double kConditioningDt = 1e-3, kG = 9.81;

InputConditioningParams off() {
  InputConditioningParams p;
  p.fade_in = 0.0;
  for (auto& l : p.specific_force) l.order = 0;
  for (auto& l : p.angular_rate) l.order = 0;
  p.force_spike_rate = p.rate_spike_rate = 0.0;
  return p;
}

// The specific force the conditioned sample carries (level or not): a − g_V.
Vector3 f_of(const VehicleState& v) { return specific_force_from_acceleration(v.a_IVo_V, v.roll, v.pitch, kG); }

// A level vehicle whose specific force is f and rate w at time t.
VehicleState level(double t, const Vector3& f, const Vector3& w = Vector3::Zero()) {
  VehicleState v;
  v.time = t;
  v.a_IVo_V = acceleration_from_specific_force(f, 0.0, 0.0, kG);
  v.w_IV_V = w;
  return v;
}
}  // namespace

TEST_CASE("input conditioning: everything off passes a sample through", "[vehicle][input_conditioning]") {
  InputConditioning c(off(), kConditioningDt, kG);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0), ang(-0.3, 0.3);
  for (int i = 1; i <= 2000; ++i) {
    VehicleState v;
    v.time = i * kConditioningDt;
    v.a_IVo_V = Vector3(u(rng), u(rng), u(rng));
    v.w_IV_V = Vector3(u(rng), u(rng), u(rng)) * 0.1;
    v.dw_IV_V = Vector3(u(rng), u(rng), u(rng));
    v.roll = ang(rng);
    v.pitch = ang(rng);
    const VehicleState& o = c.step(v);
    REQUIRE((o.a_IVo_V - v.a_IVo_V).norm() < 1e-13);
    REQUIRE((o.w_IV_V - v.w_IV_V).norm() == 0.0);
    REQUIRE((o.dw_IV_V - v.dw_IV_V).norm() == 0.0);
    REQUIRE(o.roll == v.roll);
    REQUIRE(o.pitch == v.pitch);
  }
  CHECK(c.spikes() == 0);
}

TEST_CASE("input conditioning: the low-pass is the Butterworth filter it claims (gain, phase, discrete response)",
          "[vehicle][input_conditioning]") {
  InputConditioningParams p = off();
  p.specific_force[0] = {2, 15.0};
  p.angular_rate[2] = {1, 5.0};
  for (const double omega : {3.98, 25.0, 94.2, 300.0}) {
    InputConditioning c(p, kConditioningDt, kG);
    // Drive f_x and w_z with sinusoids; fit the response over whole periods after 2 s.
    const double T = 2.0 * M_PI / omega;
    const long n0 = std::lround(2.0 / kConditioningDt), n = std::lround(std::ceil(4.0 / T) * T / kConditioningDt);
    std::complex<double> yf = 0.0, yw = 0.0, uin = 0.0;
    for (long i = 1; i <= n0 + n; ++i) {
      const double t = i * kConditioningDt, s = std::sin(omega * t);
      const VehicleState& o = c.step(level(t, Vector3(s, 0.0, kG), Vector3(0.0, 0.0, s)));
      if (i <= n0) continue;
      const std::complex<double> e = std::polar(1.0, -omega * t);
      uin += s * e, yf += f_of(o).x() * e, yw += o.w_IV_V.z() * e;
    }
    const std::complex<double> Hf = yf / uin, Hw = yw / uin;
    // Analytic continuous responses: ωc²/(s² + √2 ωc s + ωc²) and ωc/(s + ωc).
    const double wc2 = 2.0 * M_PI * 15.0, wc1 = 2.0 * M_PI * 5.0;
    const std::complex<double> jw(0.0, omega);
    const std::complex<double> H2 = wc2 * wc2 / (jw * jw + std::sqrt(2.0) * wc2 * jw + wc2 * wc2);
    const std::complex<double> H1 = wc1 / (jw + wc1);
    INFO("omega " << omega << ": measured " << std::abs(Hf) << " / " << std::arg(Hf) * 180 / M_PI << " deg, analytic "
                  << std::abs(H2) << " / " << std::arg(H2) * 180 / M_PI);
    // The sampled sinusoid is not piecewise linear: the first-order hold is exact to O((ωT)²).
    const double tol = 2e-4 + 0.1 * (omega * kConditioningDt) * (omega * kConditioningDt);
    CHECK(std::abs(Hf - H2) < tol * std::abs(H2) + 1e-6);
    CHECK(std::abs(Hw - H1) < tol * std::abs(H1) + 1e-6);
    // The discrete response the OMCT's linear model uses, against the measured one.
    CHECK(std::abs(c.force_response(0, omega) - Hf) < 1e-6 + 1e-3 * std::abs(Hf));
    CHECK(std::abs(c.rate_response(2, omega) - Hw) < 1e-6 + 1e-3 * std::abs(Hw));
    CHECK(c.force_response(1, omega) == std::complex<double>(1.0));  // order 0
  }
  // The shipped default's phase at 3.98 rad/s: −atan(√2 u/(1 − u²)), u = 3.98/(2π·15).
  InputConditioning d(InputConditioningParams{}, kConditioningDt, kG);
  const double u = 3.98 / (2.0 * M_PI * 15.0);
  CHECK(-std::arg(d.force_response(0, 3.98)) * 180 / M_PI ==
        Approx(std::atan2(std::sqrt(2.0) * u, 1.0 - u * u) * 180 / M_PI).epsilon(1e-4));
  CHECK(-std::arg(d.force_response(0, 3.98)) * 180 / M_PI < 5.0);
}

TEST_CASE("input conditioning: the angular acceleration is the derivative of the filtered rate",
          "[vehicle][input_conditioning]") {
  for (int order : {1, 2}) {
    InputConditioningParams p = off();
    for (auto& l : p.angular_rate) l = {order, 8.0};
    for (const bool noisy : {false, true}) {
      InputConditioning c(p, kConditioningDt, kG);
      std::mt19937 rng(3);
      std::normal_distribution<double> noise(0.0, noisy ? 0.05 : 0.0);
      Vector3 w_prev = Vector3::Zero(), dw_prev = Vector3::Zero(), w_raw_prev = Vector3::Zero();
      double worst = 0.0, largest = 0.0, raw_largest = 0.0;
      for (int i = 1; i <= 3000; ++i) {
        const double t = i * kConditioningDt;
        // A yaw manoeuvre, with gyro noise or without.
        const Vector3 w(noise(rng), noise(rng), 0.3 * std::sin(2.0 * t) + noise(rng));
        VehicleState v = level(t, Vector3(0.0, 0.0, kG), w);
        v.dw_IV_V = Vector3(1e3, 1e3, 1e3);  // a given value is not used by a filtered axis
        const VehicleState& o = c.step(v);
        // Trapezoid: (w_k − w_{k−1})/T = mean of the exact derivative's end values, to O(T²·w‴).
        if (i > 200) {
          worst = std::max(worst, ((o.w_IV_V - w_prev) / kConditioningDt - 0.5 * (o.dw_IV_V + dw_prev)).cwiseAbs().maxCoeff());
          largest = std::max(largest, o.dw_IV_V.cwiseAbs().maxCoeff());
          raw_largest = std::max(raw_largest, ((w - w_raw_prev) / kConditioningDt).cwiseAbs().maxCoeff());
        }
        w_prev = o.w_IV_V, dw_prev = o.dw_IV_V, w_raw_prev = w;
      }
      INFO("order " << order << (noisy ? ", noisy" : ", smooth") << ": worst mismatch " << worst << " rad/s², largest "
                    << largest << " rad/s² (raw differences: " << raw_largest << ")");
      if (!noisy) {
        CHECK(worst < 1e-5);
        CHECK(largest == Approx(0.6).epsilon(0.02));  // d/dt 0.3 sin 2t, barely filtered at 8 Hz
      } else {
        CHECK(largest < 0.1 * raw_largest);  // no differentiated noise reaches the head's lever arm
      }
    }
  }
}

TEST_CASE("input conditioning: an isolated spike is held, a real step gets through", "[vehicle][input_conditioning]") {
  InputConditioningParams p = off();
  p.force_spike_rate = 400.0;
  p.rate_spike_rate = 40.0;
  SECTION("a 15 m/s² one-sample spike in a 100 Hz recording (zero-order hold at 1 kHz)") {
    InputConditioning c(p, kConditioningDt, kG);
    double worst = 0.0;
    for (int i = 1; i <= 2000; ++i) {
      const double ts = std::floor(i / 10.0) * 0.01;  // the sample held for 10 ticks
      const double base = 1.5 * std::sin(0.8 * ts);
      const double spike = (std::lround(ts * 100) == 100) ? 15.0 : 0.0;
      const VehicleState& o = c.step(level(ts, Vector3(base + spike, 0.0, kG)));
      worst = std::max(worst, std::abs(f_of(o).x() - base));
    }
    INFO("largest deviation from the spike-free input " << worst << " m/s²");
    CHECK(worst < 0.02);
    CHECK(c.spikes() >= 1);
  }
  SECTION("the same spike linearly interpolated at 1 kHz (replay)") {
    InputConditioning c(p, kConditioningDt, kG);
    double worst = 0.0;
    for (int i = 1; i <= 2000; ++i) {
      const double t = i * kConditioningDt;
      const double base = 1.5 * std::sin(0.8 * t);
      const double spike = 15.0 * std::max(0.0, 1.0 - std::abs(t - 1.0) / 0.01);  // a triangle ±10 ms
      const VehicleState& o = c.step(level(t, Vector3(base, spike, kG)));
      worst = std::max(worst, std::abs(f_of(o).y()));
    }
    INFO("largest leak of the spike " << worst << " m/s²");
    CHECK(worst < 0.5);  // the triangle's foot within the rate (0.4 m/s² per ms)
    CHECK(c.spikes() >= 10);
  }
  SECTION("a real 6 m/s² step in a recording is held at most spike_hold, then followed") {
    InputConditioning c(p, kConditioningDt, kG);
    int first = -1;
    for (int i = 1; i <= 200; ++i) {
      const double ts = std::floor(i / 10.0) * 0.01;
      const VehicleState& o = c.step(level(ts, Vector3(ts >= 0.05 ? -6.0 : 0.0, 0.0, kG)));
      if (first < 0 && f_of(o).x() < -5.99) first = i;
    }
    CHECK(first > 50);               // held: it looked like a spike
    CHECK(first <= 50 + 50 + 10);    // accepted after 50 ms: a departure that lasts is real
  }
  SECTION("a 4 m/s² braking onset over 0.1 s is never held") {
    InputConditioning c(p, kConditioningDt, kG);
    for (int i = 1; i <= 400; ++i) {
      const double ts = std::floor(i / 10.0) * 0.01;
      const VehicleState& o = c.step(level(ts, Vector3(-4.0 * std::clamp((ts - 0.1) / 0.1, 0.0, 1.0), 0.0, kG)));
      REQUIRE(f_of(o).x() == Approx(-4.0 * std::clamp((ts - 0.1) / 0.1, 0.0, 1.0)).margin(1e-12));
    }
    CHECK(c.spikes() == 0);
  }
  SECTION("a smooth drive with road vibration has no spike") {
    InputConditioning c(p, kConditioningDt, kG);
    for (int i = 1; i <= 5000; ++i) {
      const double t = i * kConditioningDt;
      const double vib = 0.7 * std::sin(2 * M_PI * 12.0 * t) + 0.3 * std::sin(2 * M_PI * 27.0 * t + 1.0);
      c.step(level(t, Vector3(2.0 * std::sin(0.5 * t), 2.0 * std::cos(0.7 * t), kG + vib), Vector3(0, 0, 0.4 * std::sin(t))));
    }
    CHECK(c.spikes() == 0);
  }
}

TEST_CASE("input conditioning: the fade starts at rest f = (0, 0, g), never f = 0", "[vehicle][input_conditioning]") {
  InputConditioningParams p;  // the shipped default: 1 s fade-in, 15 Hz low-pass
  InputConditioning c(p, kConditioningDt, kG);
  // A recording starting mid-drive: accelerating at 1.5 m/s², yawing, pitched nose-up 3°.
  VehicleState v;
  v.pitch = -0.05;
  v.a_IVo_V = Vector3(1.5, 0.8, 0.0);
  v.w_IV_V = Vector3(0.0, 0.0, 0.2);
  const Vector3 f_in = f_of(v);
  double fx_prev = 0.0, max_step = 0.0;
  for (int i = 1; i <= 3000; ++i) {
    v.time = i * kConditioningDt;
    const VehicleState& o = c.step(v);
    const Vector3 f = f_of(o);
    if (i == 1) {
      CHECK((f - Vector3(0.0, 0.0, kG)).norm() < 1e-6);  // tick 1 is rest, not a step
      CHECK(o.w_IV_V.norm() < 1e-6);
    }
    // Between rest and the input on every axis; the vertical near g (no drop).
    REQUIRE(f.z() > kG - 0.05);
    REQUIRE(f.x() >= -1e-12);
    REQUIRE(f.x() <= f_in.x() + 1e-9);
    if (i > 1) max_step = std::max(max_step, std::abs(f.x() - fx_prev));
    fx_prev = f.x();
  }
  CHECK((f_of(c.output()) - f_in).norm() < 1e-9);  // faded in and settled
  CHECK(c.output().w_IV_V.z() == Approx(0.2));
  CHECK(max_step < f_in.x() * 1.875 * kConditioningDt * 1.01);  // the quintic's peak slope 1.875/T on f_x
  SECTION("a caller's gain of 0 is rest, whatever the attitude") {
    const VehicleState& o = c.step(v, 0.0);
    CHECK((f_of(o) - Vector3(0.0, 0.0, kG)).norm() < 1e-12);
    CHECK(o.w_IV_V.norm() == 0.0);
    CHECK(o.roll == 0.0);
    CHECK(o.pitch == 0.0);
  }
}

TEST_CASE("input conditioning: a non-finite sample passes unchanged and never reaches the filters",
          "[vehicle][input_conditioning]") {
  InputConditioning c(InputConditioningParams{}, kConditioningDt, kG);
  for (int i = 1; i <= 1500; ++i) c.step(level(i * kConditioningDt, Vector3(1.0, 0.0, kG)));
  VehicleState bad = level(1.501, Vector3(1.0, 0.0, kG));
  bad.a_IVo_V.x() = std::nan("");
  CHECK(!c.step(bad).finite());
  const VehicleState& o = c.step(level(1.502, Vector3(1.0, 0.0, kG)));
  REQUIRE(o.finite());
  CHECK(f_of(o).x() == Approx(1.0).margin(1e-6));
  // Absurd but finite: held as a spike, filters stay finite.
  const VehicleState& h = c.step(level(1.503, Vector3(1e300, 0.0, kG)));
  CHECK(h.finite());
  CHECK(c.spike_this_tick());
}
