#pragma once
/// \file
/// Scenario input profiles. A profile is given as breakpoints (t_i, v_i): linear between
/// them, constant outside, a repeated time is a step. Differentiated, steps and corners
/// would be impulses (the thesis's Case 1 and 2 are exactly such steps and ramps), so every
/// step and corner is rounded by a quintic blend of width τ centred on it:
///   v(t) = v₀ + Σ jumps·H_τ(t − t_i) + Σ slope changes·R_τ(t − t_i),
///   H_τ = smoothstep 6u⁵ − 15u⁴ + 10u³ over [−τ/2, τ/2], R_τ = ∫H_τ.
/// The profile is C², with analytic first and second derivatives. Evaluation is
/// real-time safe; construction allocates.

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include "motioncue/smoothstep.hpp"

namespace motioncue {

class SmoothProfile {
 public:
  SmoothProfile() = default;
  /// `points` in non-decreasing time; `blend` τ (s) > 0. Throws std::invalid_argument.
  SmoothProfile(const std::vector<std::array<double, 2>>& points, double blend) : tau_(blend) {
    if (points.empty()) throw std::invalid_argument("a profile needs at least one point");
    if (!(blend > 0.0)) throw std::invalid_argument("the blend time must be > 0");
    v0_ = points.front()[1];
    for (std::size_t i = 1; i < points.size(); ++i)
      if (!(points[i][0] >= points[i - 1][0]))
        throw std::invalid_argument("profile times must not decrease (point " + std::to_string(i + 1) + ")");
    double slope = 0.0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const double t = points[i][0];
      double new_slope = 0.0;
      if (i + 1 < points.size() && points[i + 1][0] > t)
        new_slope = (points[i + 1][1] - points[i][1]) / (points[i + 1][0] - t);
      else if (i + 1 < points.size())  // a step at t
        jumps_.push_back({t, points[i + 1][1] - points[i][1]});
      if (i + 1 < points.size() && points[i + 1][0] == t) continue;
      if (new_slope != slope) kinks_.push_back({t, new_slope - slope});
      slope = new_slope;
    }
  }

  double value(double t) const noexcept { return eval(t, 0); }
  double derivative(double t) const noexcept { return eval(t, 1); }
  double second_derivative(double t) const noexcept { return eval(t, 2); }
  double blend() const noexcept { return tau_; }

 private:
  // order 0: H (steps) / R (kinks); 1: H' / H; 2: H'' / H'.
  double eval(double t, int order) const noexcept {
    double v = order == 0 ? v0_ : 0.0;
    for (const auto& [ti, dv] : jumps_) v += dv * step_fn(t - ti, order);
    for (const auto& [ti, dm] : kinks_) v += dm * ramp_fn(t - ti, order);
    return v;
  }
  double step_fn(double x, int order) const noexcept {
    const SmoothstepPoint s = quintic_smoothstep(x + 0.5 * tau_, tau_);
    return order == 0 ? s.value : order == 1 ? s.rate : s.acceleration;
  }
  double ramp_fn(double x, int order) const noexcept {
    if (order > 0) return step_fn(x, order - 1);
    const double u = (x + 0.5 * tau_) / tau_;
    if (u <= 0.0) return 0.0;
    if (u >= 1.0) return x;
    return tau_ * u * u * u * u * (2.5 + u * (-3.0 + u));
  }

  double tau_ = 0.2;
  double v0_ = 0.0;
  std::vector<std::array<double, 2>> jumps_, kinks_;
};

}  // namespace motioncue
