// The workspace guard: no input sequence whatsoever commands a length, velocity or
// acceleration beyond the limits; length and velocity never jump; feasible requests pass.
#include <catch2/catch.hpp>

#include <random>

#include "motioncue/engine/workspace_guard.hpp"
#include "support/test_support.hpp"

using namespace motioncue;

namespace {
constexpr double kGuardDt = 1e-3;

struct Limits {
  double lo, hi, vmax, amax;
};

void check_command(const LegState& prev, const LegState& cmd, const Limits& l) {
  REQUIRE(cmd.length.allFinite());
  REQUIRE(cmd.velocity.allFinite());
  REQUIRE(cmd.acceleration.allFinite());
  REQUIRE(cmd.length.minCoeff() >= l.lo);
  REQUIRE(cmd.length.maxCoeff() <= l.hi);
  REQUIRE(cmd.velocity.cwiseAbs().maxCoeff() <= l.vmax * (1 + 1e-12));
  REQUIRE(cmd.acceleration.cwiseAbs().maxCoeff() <= l.amax * (1 + 1e-12));
  // Continuity: the length moves by at most what the bounded velocity and acceleration allow,
  // the velocity by at most a_max·dt.
  REQUIRE((cmd.length - prev.length).cwiseAbs().maxCoeff() <= l.vmax * kGuardDt + 0.5 * l.amax * kGuardDt * kGuardDt + 1e-12);
  REQUIRE((cmd.velocity - prev.velocity).cwiseAbs().maxCoeff() <= l.amax * kGuardDt * (1 + 1e-12));
}
}  // namespace

TEST_CASE("guard: random, violent, discontinuous requests never leave the limits", "[guard][slow]") {
  const auto& m = test::default_platform();
  const GuardParams gp;
  WorkspaceGuard guard(m.limits(), gp, kGuardDt);
  const Limits l{m.limits().leg_length_min + gp.stroke_margin, m.limits().leg_length_max - gp.stroke_margin,
                 m.limits().leg_velocity_max, m.limits().leg_acceleration_max};
  std::mt19937_64 rng(51);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int sequences = std::max(100, test::random_count() / 2);
  long limited = 0;
  for (int s = 0; s < sequences; ++s) {
    guard.reset(m.neutral_lengths());
    LegState desired;
    desired.length = m.neutral_lengths();
    LegState prev = guard.command();
    const int kind = s % 5;
    for (int i = 0; i < 1000; ++i) {
      // Sequences of different kinds: jumps anywhere, huge ramps, sinusoids beyond the
      // stroke, chatter, and non-finite values.
      for (Eigen::Index k = 0; k < 6; ++k) {
        switch (kind) {
          case 0:
            if (u(rng) < 0.02) desired.length[k] = 0.5 + 2.5 * u(rng);
            desired.velocity[k] = 0.0;
            desired.acceleration[k] = 0.0;
            break;
          case 1:
            desired.velocity[k] = 20.0 * (u(rng) - 0.5);
            desired.length[k] += desired.velocity[k] * kGuardDt;
            desired.acceleration[k] = 1e4 * (u(rng) - 0.5);
            break;
          case 2: {
            const double w = 1.0 + 30.0 * double(k), A = 0.6;
            desired.length[k] = m.neutral_lengths()[k] + A * std::sin(w * i * kGuardDt);
            desired.velocity[k] = A * w * std::cos(w * i * kGuardDt);
            desired.acceleration[k] = -A * w * w * std::sin(w * i * kGuardDt);
            break;
          }
          case 3:
            desired.length[k] = (i % 2) ? 3.0 : 0.1;
            desired.velocity[k] = (i % 2) ? 1e6 : -1e6;
            desired.acceleration[k] = (i % 3) ? 1e9 : -1e9;
            break;
          default:
            desired.length[k] = u(rng) < 0.1 ? std::numeric_limits<double>::quiet_NaN() : 1.3 + 0.6 * u(rng);
            desired.velocity[k] = u(rng) < 0.05 ? std::numeric_limits<double>::infinity() : 0.0;
            desired.acceleration[k] = 0.0;
        }
      }
      const LegState& cmd = guard.step(desired);
      check_command(prev, cmd, l);
      limited += guard.active();
      prev = cmd;
    }
  }
  CHECK(limited > 0);
}

TEST_CASE("guard: a feasible request is followed exactly enough", "[guard]") {
  const auto& m = test::default_platform();
  WorkspaceGuard guard(m.limits(), GuardParams{}, kGuardDt);
  guard.reset(m.neutral_lengths());
  double worst = 0.0;
  for (int i = 1; i <= 5000; ++i) {
    const double t = i * kGuardDt, w = 2.0, A = 0.05;
    LegState d;
    d.length = m.neutral_lengths().array() + A * std::sin(w * t);
    d.velocity.setConstant(A * w * std::cos(w * t));
    d.acceleration.setConstant(-A * w * w * std::sin(w * t));
    if (i == 1) guard.reset(d.length);  // start on the trajectory (its velocity: caught up in the first ticks)
    const LegState& c = guard.step(d);
    if (i > 500) worst = std::max(worst, (c.length - d.length).cwiseAbs().maxCoeff());
    CHECK_FALSE((i > 500 && guard.active()));
  }
  INFO("worst tracking error " << worst << " m");
  CHECK(worst < 1e-9);  // the tracking law integrated exactly over the tick: rounding only
}

TEST_CASE("guard: a request with large jerk is followed on every tick, not one tick behind", "[guard]") {
  // A leg request with jerk 200 m/s³ (a stiff onset): holding the end-of-tick acceleration
  // over the tick would leave the command j·dt/(2ω²) ≈ 60 µm behind at 40 rad/s.
  const auto& m = test::default_platform();
  WorkspaceGuard guard(m.limits(), GuardParams{}, kGuardDt);
  guard.reset(m.neutral_lengths());
  const double j = 200.0, T = 0.03;  // jerk for 30 ms (to 6 m/s²), then constant acceleration
  double worst = 0.0;
  for (int i = 1; i <= 90; ++i) {  // to 0.45 m/s, below v_max
    const double t = i * kGuardDt, tau = std::min(t, T), r = std::max(0.0, t - T);
    LegState d;
    const double a = j * tau;
    const double v = 0.5 * j * tau * tau + j * T * r;
    const double L = j * tau * tau * tau / 6.0 + 0.5 * j * T * T * r + 0.5 * j * T * r * r;
    d.length = m.neutral_lengths().array() + L;
    d.velocity.setConstant(v);
    d.acceleration.setConstant(a);
    const LegState& c = guard.step(d);
    REQUIRE_FALSE(guard.active());
    worst = std::max(worst, (c.length - d.length).cwiseAbs().maxCoeff());
    REQUIRE(c.acceleration.cwiseAbs().maxCoeff() <= m.limits().leg_acceleration_max);
  }
  INFO("worst tracking error " << worst << " m");
  CHECK(worst < 1e-9);
}

TEST_CASE("guard: running into a stroke end slows the leg smoothly", "[guard]") {
  const auto& m = test::default_platform();
  const GuardParams gp;
  WorkspaceGuard guard(m.limits(), gp, kGuardDt);
  guard.reset(m.neutral_lengths());
  LegState d;
  d.length = m.neutral_lengths();
  double max_decel = 0.0, prev_a = 0.0, max_jerk_step = 0.0;
  for (int i = 0; i < 4000; ++i) {
    d.velocity.setConstant(0.2);  // a steady request that runs through the upper end
    d.length.array() += 0.2 * kGuardDt;
    d.acceleration.setZero();
    const LegState& c = guard.step(d);
    max_decel = std::max(max_decel, -c.acceleration.minCoeff());
    if (i > 0) max_jerk_step = std::max(max_jerk_step, std::abs(c.acceleration[0] - prev_a));
    prev_a = c.acceleration[0];
  }
  const double hi = m.limits().leg_length_max - gp.stroke_margin;
  CHECK(guard.command().length.maxCoeff() <= hi);
  CHECK(guard.command().length.maxCoeff() > hi - 1e-3);  // it does get close
  // Gentle: the deceleration stays well below the braking limit (k·v = 10·0.2 = 2 m/s²).
  INFO("max deceleration " << max_decel << " m/s², largest acceleration step " << max_jerk_step);
  CHECK(max_decel < 2.5);
  CHECK(guard.active_ticks() > 0);
}

TEST_CASE("guard: a leg reset outside the usable stroke is brought back in smoothly, never further out", "[guard]") {
  // The actual lengths of a base that stopped in its margin (a restart after a crash): the
  // reset keeps them, and the next steps move the legs back in within the limits.
  const auto& m = test::default_platform();
  const GuardParams gp;
  WorkspaceGuard guard(m.limits(), gp, kGuardDt);
  const Limits l{m.limits().leg_length_min + gp.stroke_margin, m.limits().leg_length_max - gp.stroke_margin,
                 m.limits().leg_velocity_max, m.limits().leg_acceleration_max};
  LegVector start;
  start << l.lo - 0.015, l.lo - 0.001, l.lo + 0.05, l.hi + 0.012, l.hi, 0.5 * (l.lo + l.hi);
  guard.reset(start);
  CHECK((guard.command().length - start).cwiseAbs().maxCoeff() == 0.0);  // not clamped
  // Two requests: hold where you are (the PARKED hold), then the park position.
  LegState hold;
  hold.length = start;
  LegState prev = guard.command();
  for (int i = 0; i < 200; ++i) {
    const LegState& c = guard.step(hold);
    for (int k = 0; k < 6; ++k) REQUIRE(c.length[k] == Approx(start[k]).margin(1e-12));
    prev = c;
  }
  LegState park;
  park.length.setConstant(l.lo + 0.005);
  LegVector lo_seen = start, hi_seen = start;
  for (int i = 0; i < 5000; ++i) {
    const LegState& c = guard.step(park);
    REQUIRE(c.length.allFinite());
    REQUIRE(c.velocity.cwiseAbs().maxCoeff() <= l.vmax * (1 + 1e-12));
    REQUIRE(c.acceleration.cwiseAbs().maxCoeff() <= l.amax * (1 + 1e-12));
    REQUIRE((c.length - prev.length).cwiseAbs().maxCoeff() <= l.vmax * kGuardDt + 0.5 * l.amax * kGuardDt * kGuardDt + 1e-12);
    REQUIRE((c.velocity - prev.velocity).cwiseAbs().maxCoeff() <= l.amax * kGuardDt * (1 + 1e-12));
    for (int k = 0; k < 6; ++k) {
      // Outside the stroke a leg only ever moves inwards.
      if (start[k] < l.lo) REQUIRE(c.length[k] >= lo_seen[k] - 1e-15);
      if (start[k] > l.hi) REQUIRE(c.length[k] <= hi_seen[k] + 1e-15);
      lo_seen[k] = std::max(lo_seen[k], std::min(c.length[k], l.lo));
      hi_seen[k] = std::min(hi_seen[k], std::max(c.length[k], l.hi));
    }
    prev = c;
  }
  // At the park position, at rest, and inside the stroke from then on.
  CHECK((guard.command().length - park.length).cwiseAbs().maxCoeff() < 1e-6);
  CHECK(guard.command().velocity.cwiseAbs().maxCoeff() < 1e-6);
  CHECK(guard.command().length.minCoeff() >= l.lo);
  CHECK(guard.command().length.maxCoeff() <= l.hi);
}
