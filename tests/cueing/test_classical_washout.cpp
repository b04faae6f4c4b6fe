// The classical washout checked against its own exact discrete transfer functions, step
// responses, step-size independence, and bad input.
#include <catch2/catch.hpp>

#include "motioncue/cueing/simulator_cue.hpp"
#include "support/cueing_support.hpp"

using namespace motioncue;
using test::default_washout;

namespace {

constexpr double kDt = 1e-3;

// Frequency response of one washout path through step(): `drive` writes the input sample
// into a HeadMotion, `pick` reads the output.
std::complex<double> washout_response(double omega, const std::function<void(HeadMotion&, double)>& drive,
                                      const std::function<double(const WashoutOutput&)>& pick, double A) {
  ClassicalWashout w(default_washout(), kDt);
  WashoutOutput out;
  return test::measure_response(
      omega, kDt, 25.0, 12.0,
      [&](double u, double) {
        HeadMotion h;
        drive(h, u);
        w.step(h, out);
        return pick(out);
      },
      A);
}

void check_close(std::complex<double> measured, std::complex<double> expected, double omega) {
  INFO("omega " << omega << " rad/s: measured " << std::abs(measured) << " ∠" << std::arg(measured) * 180 / M_PI
                << "°, expected " << std::abs(expected) << " ∠" << std::arg(expected) * 180 / M_PI << "°");
  CHECK(std::abs(std::abs(measured) / std::abs(expected) - 1.0) < 0.005);
  const double dphase = std::arg(measured / expected) * 180 / M_PI;
  CHECK(std::abs(dphase) < 0.5);
}

}  // namespace

TEST_CASE("translational channels match their exact discrete response (0.1-15.85 rad/s)", "[washout][frequency][slow]") {
  const ClassicalWashout ref(default_washout(), kDt);
  for (int axis = 0; axis < 3; ++axis) {
    const double k = default_washout().translational[std::size_t(axis)].scaling.gain;
    for (int i = 0; i < 12; ++i) {
      const double w = test::omct_frequency(i);
      const auto H = washout_response(
          w, [&](HeadMotion& h, double u) { h.f_H(axis) += u; }, [&](const WashoutOutput& o) { return o.p_head(axis); },
          0.05);
      check_close(H, k * ref.translational_filter(axis).response(0, w), w);
    }
  }
}

TEST_CASE("rotational channels match their exact discrete response", "[washout][frequency][slow]") {
  const ClassicalWashout ref(default_washout(), kDt);
  for (int axis = 0; axis < 3; ++axis) {
    const double k = default_washout().rotational[std::size_t(axis)].scaling.gain;
    for (int i = 0; i < 12; ++i) {
      const double w = test::omct_frequency(i);
      const auto H = washout_response(
          w, [&](HeadMotion& h, double u) { h.w_H(axis) = u; }, [&](const WashoutOutput& o) { return o.rpy(axis); },
          0.01);
      check_close(H, k * ref.rotational_filter(axis).response(0, w), w);
    }
  }
}

TEST_CASE("tilt coordination matches low-pass × smoothing / g with the thesis's signs", "[washout][frequency][slow]") {
  const ClassicalWashout ref(default_washout(), kDt);
  const auto& p = default_washout();
  for (int axis = 0; axis < 2; ++axis) {  // x → pitch (−), y → roll (+)
    const double k = p.translational[std::size_t(axis)].scaling.gain * p.tilt[std::size_t(axis)].gain / p.gravity;
    const double sign = axis == 0 ? -1.0 : 1.0;
    const int out_axis = axis == 0 ? 1 : 0;
    for (int i = 0; i < 12; ++i) {
      const double w = test::omct_frequency(i);
      const auto H = washout_response(
          w, [&](HeadMotion& h, double u) { h.f_H(axis) += u; },
          [&](const WashoutOutput& o) { return o.rpy_tilt(out_axis); }, 0.02);
      check_close(H, sign * k * ref.tilt_lowpass(axis).response(0, w) * ref.tilt_smoothing(axis).response(0, w), w);
    }
  }
}

TEST_CASE("a 1 s, 5 m/s² surge step: back within 1 mm of neutral within 10 s", "[washout][step]") {
  ClassicalWashout w(default_washout(), kDt);
  WashoutOutput o;
  double peak = 0.0, worst_late = 0.0, max_tilt_rate = 0.0;
  for (int i = 1; i <= 14000; ++i) {
    const double t = i * kDt;
    HeadMotion h;
    h.f_H.x() = (t >= 1.0 && t < 2.0) ? 5.0 : 0.0;
    w.step(h, o);
    peak = std::max(peak, std::abs(o.p_head.x()));
    max_tilt_rate = std::max(max_tilt_rate, std::abs(o.rpy_dot.y()));
    if (t >= 12.0)
      worst_late = std::max({worst_late, o.p_head.norm(), o.platform.pose.p_NoPo_B.norm()});
  }
  INFO("peak " << peak << " m, worst after 12 s " << worst_late << " m");
  CHECK(peak > 0.02);
  CHECK(worst_late < 1e-3);
  CHECK(max_tilt_rate <= default_washout().tilt[0].rate_limit * (1 + 1e-9));
}

TEST_CASE("a second-order high-pass would not return to neutral (why the default is third-order)", "[washout][step]") {
  WashoutParams p = default_washout();
  p.translational[0].hp_first_order_frequency = 0.0;
  ClassicalWashout w(p, kDt);
  WashoutOutput o;
  for (int i = 1; i <= 20000; ++i) {
    HeadMotion h;
    h.f_H.x() = i * kDt >= 1.0 ? 1.0 : 0.0;  // sustained
    w.step(h, o);
  }
  // Settles at k·a/ω_n² ≠ 0.
  const double k = p.translational[0].scaling.gain, wn = p.translational[0].hp_frequency;
  CHECK(o.p_head.x() == Approx(k * 1.0 / (wn * wn)).epsilon(1e-3));
}

TEST_CASE("tilt coordination sustains the specific force on a long step, at no more than the rate limit", "[washout][tilt]") {
  const auto& p = default_washout();
  ClassicalWashout w(p, kDt);
  WashoutOutput o;
  const double a = 1.5;
  double max_rate = 0.0;
  HeadMotion sim;
  for (int i = 1; i <= 30000; ++i) {
    HeadMotion h;
    h.f_H.x() += i * kDt >= 1.0 ? a : 0.0;
    w.step(h, o);
    max_rate = std::max(max_rate, std::abs(o.rpy_dot.y()));
    sim = simulator_head_motion(o.platform, p.p_PoH_P, p.gravity);
  }
  const double expected = p.translational[0].scaling.gain * p.tilt[0].gain * a;
  CHECK(sim.f_H.x() == Approx(expected).epsilon(0.01));
  CHECK(o.rpy.y() < 0.0);  // nose up: the driver's back goes down
  CHECK(o.p_head.norm() < 1e-4);
  CHECK(max_rate <= p.tilt[0].rate_limit * (1 + 1e-9));
}

TEST_CASE("no start-up step: at rest the platform stays exactly at neutral whatever the heave gain", "[washout]") {
  WashoutParams p = default_washout();
  p.translational[2].scaling.gain = 0.3;
  ClassicalWashout w(p, kDt);
  WashoutOutput o;
  for (int i = 0; i < 5000; ++i) {
    HeadMotion rest;  // f = (0, 0, g)
    w.step(rest, o);
    REQUIRE(o.platform.pose.p_NoPo_B.norm() == 0.0);
    REQUIRE(o.platform.acceleration.norm() == 0.0);
  }
}

TEST_CASE("pose, twist and acceleration are consistent derivatives", "[washout]") {
  std::vector<WashoutOutput> outs;
  test::run_case(2, kDt, 10.0, [&](double, const HeadMotion&, const WashoutOutput& o) { outs.push_back(o); });
  double worst_v = 0.0, worst_a = 0.0, scale_v = 0.0, scale_a = 0.0;
  for (std::size_t i = 1; i + 1 < outs.size(); ++i) {
    const auto& m = outs[i].platform;
    const Vector3 v_fd = (outs[i + 1].platform.pose.p_NoPo_B - outs[i - 1].platform.pose.p_NoPo_B) / (2 * kDt);
    const Vector3 w_fd = vector_from_rotation(outs[i + 1].platform.pose.R_BP * outs[i - 1].platform.pose.R_BP.transpose()) / (2 * kDt);
    const Vector6 a_fd = (outs[i + 1].platform.twist - outs[i - 1].platform.twist) / (2 * kDt);
    Vector6 v;
    v << v_fd, w_fd;
    worst_v = std::max(worst_v, (v - m.twist).cwiseAbs().maxCoeff());
    worst_a = std::max(worst_a, (a_fd - m.acceleration).cwiseAbs().maxCoeff());
    scale_v = std::max(scale_v, m.twist.cwiseAbs().maxCoeff());
    scale_a = std::max(scale_a, m.acceleration.cwiseAbs().maxCoeff());
  }
  INFO("twist error " << worst_v << " of " << scale_v << ", acceleration error " << worst_a << " of " << scale_a);
  CHECK(worst_v < 1e-3 * scale_v);
  CHECK(worst_a < 2e-2 * scale_a);  // central differences across rate-limiter corners
}

TEST_CASE("the same input at 100 Hz, 500 Hz and 1 kHz gives the same trajectory to 1 % of its peak", "[washout][stepsize]") {
  for (int which : {1, 2}) {
    std::vector<Vector6> at_1k, at_500, at_100;
    const auto record = [](std::vector<Vector6>& v, int every) {
      return [&v, every, n = 0](double, const HeadMotion&, const WashoutOutput& o) mutable {
        if (++n % every == 0) v.push_back(o.platform.pose.xyzrpy());
      };
    };
    test::run_case(which, 1e-3, 20.0, record(at_1k, 10));
    test::run_case(which, 2e-3, 20.0, record(at_500, 5));
    test::run_case(which, 1e-2, 20.0, record(at_100, 1));
    REQUIRE(at_1k.size() == at_100.size());
    REQUIRE(at_1k.size() == at_500.size());
    Vector6 peak = Vector6::Zero(), err100 = Vector6::Zero(), err500 = Vector6::Zero();
    for (std::size_t i = 0; i < at_1k.size(); ++i) {
      peak = peak.cwiseMax(at_1k[i].cwiseAbs());
      err100 = err100.cwiseMax((at_100[i] - at_1k[i]).cwiseAbs());
      err500 = err500.cwiseMax((at_500[i] - at_1k[i]).cwiseAbs());
    }
    for (int k = 0; k < 6; ++k) {
      if (peak(k) < 1e-6) continue;  // axis not excited
      INFO("case " << which << " axis " << k << ": peak " << peak(k) << ", 100 Hz error " << err100(k)
                   << ", 500 Hz error " << err500(k));
      CHECK(err100(k) < 0.01 * peak(k));
      CHECK(err500(k) < 0.01 * peak(k));
    }
  }
}

TEST_CASE("non-finite input never reaches a filter: the last good sample is used and reported", "[washout][badinput]") {
  ClassicalWashout a(default_washout(), kDt), b(default_washout(), kDt);
  WashoutOutput oa, ob;
  HeadMotion last;
  for (int i = 1; i <= 3000; ++i) {
    HeadMotion h;
    h.f_H.x() += 2.0 * std::sin(0.003 * i);
    h.w_H.z() = 0.1 * std::sin(0.002 * i);
    HeadMotion bad = h;
    const bool corrupt = (i % 500 == 250);
    if (corrupt) {
      bad.f_H.y() = std::numeric_limits<double>::quiet_NaN();
      bad.dw_H.x() = std::numeric_limits<double>::infinity();
    }
    const WashoutStatus s = a.step(bad, oa);
    b.step(corrupt ? last : h, ob);  // reference: the bad sample replaced by the last good one
    CHECK((s == WashoutStatus::InputRejected) == corrupt);
    REQUIRE(oa.platform.pose.p_NoPo_B.allFinite());
    REQUIRE(oa.platform.acceleration.allFinite());
    CHECK((oa.platform.pose.xyzrpy() - ob.platform.pose.xyzrpy()).norm() == 0.0);
    if (!corrupt) last = h;
  }
}

TEST_CASE("absurd magnitudes are limited and reported", "[washout][badinput]") {
  ClassicalWashout w(default_washout(), kDt);
  WashoutOutput o;
  HeadMotion h;
  h.f_H = Vector3(1e6, -1e6, 1e9);
  h.w_H = Vector3(1e4, 0, 0);
  CHECK(w.step(h, o) == WashoutStatus::InputLimited);
  const auto& lim = default_washout().input_limits;
  CHECK(std::abs(o.f_scaled.x()) <= default_washout().translational[0].scaling.limit);
  CHECK(o.platform.acceleration.allFinite());
  CHECK(o.a_head.cwiseAbs().maxCoeff() < 2 * lim.specific_force);
}

TEST_CASE("Reid & Nahon's frame couples tilt into surge, the default frame does not", "[washout][frame]") {
  // With a sustained surge input, R&N feed the tilt's own gravity component g·sin θ into
  // the high-pass surge filter: extra surge motion while the tilt builds.
  WashoutParams rn = default_washout();
  rn.translational_frame = TranslationalFrame::ReidNahon;
  double peak_default = 0.0, peak_rn = 0.0;
  for (int mode = 0; mode < 2; ++mode) {
    ClassicalWashout w(mode == 0 ? default_washout() : rn, kDt);
    WashoutOutput o;
    for (int i = 1; i <= 15000; ++i) {
      HeadMotion h;
      h.f_H.x() += i * kDt >= 1.0 ? 2.0 : 0.0;
      w.step(h, o);
      (mode == 0 ? peak_default : peak_rn) = std::max(mode == 0 ? peak_default : peak_rn, std::abs(o.p_head.x()));
    }
  }
  INFO("peak surge: default " << peak_default << " m, Reid & Nahon " << peak_rn << " m");
  CHECK(std::abs(peak_rn - peak_default) > 0.05 * peak_default);
}
