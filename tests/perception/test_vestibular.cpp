#include <catch2/catch.hpp>

#include <limits>

#include "motioncue/perception/vestibular_model.hpp"
#include "support/cueing_support.hpp"

using namespace motioncue;

TEST_CASE("otolith and canal models have the thesis's transfer functions (Tables 3-1, 3-2)", "[vestibular]") {
  const double dt = 1e-3;
  VestibularModel v(dt);
  const OtolithParams o;
  const CanalParams c;
  for (int axis = 0; axis < 3; ++axis)
    for (int i = 0; i < 12; ++i) {
      const double w = test::omct_frequency(i);
      const std::complex<double> s(0, w);
      const auto Ho = o.gain(axis) * (o.tau_a(axis) * s + 1.0) / ((o.tau_L(axis) * s + 1.0) * (o.tau_s(axis) * s + 1.0));
      const auto Hc = c.T_L(axis) * c.T_a(axis) * s * s /
                      ((c.T_L(axis) * s + 1.0) * (c.T_s(axis) * s + 1.0) * (c.T_a(axis) * s + 1.0));
      CHECK(std::abs(v.otolith_filter(axis).continuous().response(0, w) - Ho) < 1e-12 * std::abs(Ho));
      CHECK(std::abs(v.canal_filter(axis).continuous().response(0, w) - Hc) < 1e-12 * std::abs(Hc));
      // The discrete filters follow the continuous ones closely at 1 kHz.
      CHECK(std::abs(v.otolith_filter(axis).response(0, w) / Ho - 1.0) < 1e-2);
      CHECK(std::abs(v.canal_filter(axis).response(0, w) / Hc - 1.0) < 1e-2);
    }
  CHECK(c.threshold.y() == Approx(3.0 * M_PI / 180));
  CHECK(o.threshold.z() == Approx(0.28));
}

TEST_CASE("otoliths sense a sustained specific force (gain K), canals forget a sustained rotation", "[vestibular]") {
  VestibularModel v(1e-3);
  v.reset(Vector3(0, 0, 9.81));
  Perceived p;
  for (int i = 0; i < 200000; ++i) p = v.step(Vector3(1.0, 0, 9.81), Vector3(0, 0, 0.2));
  CHECK(p.f.x() == Approx(0.4).epsilon(1e-3));
  CHECK(p.f.z() == Approx(0.4 * 9.81).epsilon(1e-6));
  CHECK(std::abs(p.w.z()) < 1e-3 * 0.2);
}

TEST_CASE("vestibular model: a non-finite sample is replaced by the last finite one", "[vestibular]") {
  // A NaN or infinite sample must not enter the filters (their states would keep it for the
  // rest of the run): the model fed NaN at one tick and an infinite rate at another gives,
  // to the bit, what a model fed the previous sample at those ticks gives.
  const double dt = 1e-3;
  VestibularModel a(dt), b(dt);
  a.reset(Vector3(0, 0, 9.81));
  b.reset(Vector3(0, 0, 9.81));
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  Vector3 f_prev(0, 0, 9.81), w_prev = Vector3::Zero();
  long different = 0, non_finite = 0;
  for (int i = 1; i <= 4000; ++i) {
    const double t = i * dt;
    Vector3 f(2.0 * std::sin(0.7 * t), -1.0 * std::sin(1.3 * t), 9.81), w(0.1 * std::sin(t), 0.0, 0.2 * std::sin(0.9 * t));
    Vector3 fa = f, wa = w;
    if (i == 1) fa.x() = nan;  // straight after reset: the rest it was reset to
    if (i == 1000) fa.y() = nan;
    if (i == 2500) wa.z() = inf;
    const bool bad = i == 1 || i == 1000 || i == 2500;
    const Perceived pa = a.step(fa, wa);
    const Perceived pb = b.step(bad ? f_prev : f, bad ? w_prev : w);
    if (!bad) f_prev = f, w_prev = w;
    non_finite += !(pa.f.allFinite() && pa.w.allFinite());
    different += !(pa.f == pb.f && pa.w == pb.w);
  }
  CHECK(non_finite == 0);
  CHECK(different == 0);
}
