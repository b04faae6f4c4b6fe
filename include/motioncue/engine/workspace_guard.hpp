#pragma once
/// \file
/// The workspace guard between the washout and the legs. Each leg's commanded length is a
/// double integrator driven by a bounded acceleration that tracks the washout's desired
/// leg state (feedforward acceleration plus a critically damped correction). The
/// acceleration is clamped, each tick, to the interval that keeps
///   |L̈| ≤ a_max,  |L̇| ≤ v_max,  and  L̇ ≤ V(d) = √(2·a_b·d + c²) − c  towards a stroke end,
/// with d the distance to the end of the usable stroke [L_min + margin, L_max − margin],
/// a_b = braking_fraction·a_max and c = a_b/k (k = approach_frequency). V is an approach
/// curve on which the leg can always stop before the end: exponential (V ≈ k·d) close to it,
/// constant deceleration (V ≈ √(2 a_b d)) far from it, and the deceleration it needs,
/// a_b·V/(V + c), never exceeds a_b. So a leg that runs into a limit slows down smoothly
/// instead of being braked at a_max at the last moment. So no input sequence whatsoever can
/// command a length, velocity or acceleration beyond the limits, the commanded length and
/// velocity never jump (they are integrals), and when the washout's request is feasible
/// the command follows it (to well below a micrometre). Acting is counted. Real-time safe.

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "motioncue/engine/guard_params.hpp"
#include "motioncue/kinematics/leg_state.hpp"

namespace motioncue {

/// Which limit bound a leg this tick (bit flags).
enum GuardFlags : unsigned {
  kGuardNone = 0,
  kGuardAcceleration = 1u << 0,
  kGuardVelocity = 1u << 1,
  kGuardStroke = 1u << 2,
  kGuardInvalidInput = 1u << 3,  ///< the desired state was not finite: braking to rest
};

class WorkspaceGuard {
 public:
  WorkspaceGuard(const PlatformLimits& lim, const GuardParams& g, double dt) : lim_(lim), g_(g), dt_(dt) {
    if (auto e = GuardParams::validate(g, lim)) throw ConfigError(*e);
    lo_ = g.usable_stroke_min(lim);
    hi_ = g.usable_stroke_max(lim);
    a_brake_ = g.braking_fraction * lim.leg_acceleration_max;
    reset(LegVector::Constant(0.5 * (lo_ + hi_)));
  }

  /// At rest at `length`, where the legs are: a leg outside the usable stroke (e.g. the
  /// actual length of a base that stopped in its margin) is not moved there at once, it is
  /// taken back in smoothly by the next steps (never further out, within the velocity and
  /// acceleration limits). Non-finite lengths are taken as the middle of the stroke.
  void reset(const LegVector& length) noexcept {
    for (Eigen::Index k = 0; k < Eigen::Index(kLegs); ++k)
      out_.length[k] = std::isfinite(length[k]) ? length[k] : 0.5 * (lo_ + hi_);
    out_.velocity.setZero();
    out_.acceleration.setZero();
    mean_acceleration_.setZero();
    prev_ = out_;  // the request the leg is on: at rest where it is
    have_prev_ = true;
    flags_.fill(kGuardNone);
    active_ = false;
  }

  /// Advances one tick towards the desired leg state (the state wanted at the end of this
  /// tick); returns the commanded one. Real-time safe.
  ///
  /// Tracking law: with e = L_cmd − L_des, the command obeys ë + 2ω ė + ω² e = 0, so its
  /// error decays critically damped whatever the request does within the tick. The law is
  /// integrated exactly over the tick from the error at its start (against the previous
  /// request) to the end state (L₁, L̇₁); the leg moves between the two on the cubic through
  /// both ends (its acceleration linear in time). A request that the leg is on follows
  /// exactly (e stays 0 to rounding). When that cubic would leave a limit, the leg instead
  /// takes the constant acceleration towards L̇₁, clamped to the admissible interval, and
  /// the guard is active.
  const LegState& step(const LegState& desired) noexcept {
    const double w = g_.tracking_frequency, dt = dt_;
    const double amax = lim_.leg_acceleration_max, vmax = lim_.leg_velocity_max;
    const double decay = std::exp(-w * dt);
    active_ = false;
    bool all_finite = true;
    for (Eigen::Index k = 0; k < Eigen::Index(kLegs); ++k) {
      unsigned f = kGuardNone;
      const double L = out_.length[k], v = out_.velocity[k];
      const double Ld = desired.length[k], vd = desired.velocity[k], ad = desired.acceleration[k];
      double a_req;
      if (std::isfinite(Ld) && std::isfinite(vd) && std::isfinite(ad)) {
        // The request at the start of the tick: the previous one, or this one extrapolated
        // back over the tick when there is none.
        const double Lp = have_prev_ ? prev_.length[k] : Ld - vd * dt + 0.5 * ad * dt * dt;
        const double vp = have_prev_ ? prev_.velocity[k] : vd - ad * dt;
        // Exact solution of the error dynamics over the tick.
        const double e0 = L - Lp, ed0 = v - vp, c = ed0 + w * e0;
        const double e1 = (e0 + c * dt) * decay, ed1 = (ed0 - w * c * dt) * decay;
        const double L1 = Ld + e1, v1 = vd + ed1, a1 = ad - w * w * e1 - 2.0 * w * ed1;
        // The cubic from (L, v) to (L1, v1): acceleration α + β t, t ∈ [0, dt].
        const double dL = L1 - L - v * dt, dv = v1 - v;
        const double beta = (6.0 * dv * dt - 12.0 * dL) / (dt * dt * dt);
        const double alpha = (dv - 0.5 * beta * dt * dt) / dt;
        f = cubic_violation(L, v, alpha, beta, L1, v1, a1);
        if (f == kGuardNone) {
          set(k, L1, v1, a1, 2.0 * dL / (dt * dt));
          flags_[std::size_t(k)] = kGuardNone;
          continue;
        }
        a_req = dv / dt;
      } else {
        all_finite = false;
        a_req = -v / dt;  // brake to rest
        f = kGuardInvalidInput;
      }
      // Limited: a constant acceleration towards L̇₁, in the admissible interval.
      double a_hi = std::min(amax, (vmax - v) / dt);
      double a_lo = std::max(-amax, (-vmax - v) / dt);
      // Braking: after this tick the leg must still be able to stop before the stroke end at
      // a_brake: v_next ≤ V(hi − L_next) (and symmetrically at the bottom).
      a_hi = std::min(a_hi, brake_bound(hi_ - L, v));
      a_lo = std::max(a_lo, -brake_bound(L - lo_, -v));
      if (a_lo > a_hi) a_lo = a_hi = std::clamp(0.5 * (a_lo + a_hi), -amax, amax);  // cannot happen from a viable state
      const double a = std::clamp(a_req, a_lo, a_hi);
      if (a != a_req) {
        const bool by_accel = (a == amax || a == -amax);
        const bool by_vel = (a == (vmax - v) / dt || a == (-vmax - v) / dt);
        f = (f & kGuardInvalidInput) | (by_accel ? kGuardAcceleration : (by_vel ? kGuardVelocity : kGuardStroke));
      }
      // Exact integration of the double integrator over the tick (a leg that started
      // outside the usable stroke may stay out there while it is brought back in).
      set(k, std::clamp(L + v * dt + 0.5 * a * dt * dt, std::min(lo_, L), std::max(hi_, L)), v + a * dt, a, a);
      flags_[std::size_t(k)] = f;
      active_ = true;
    }
    have_prev_ = all_finite;
    if (all_finite) prev_ = desired;
    if (active_) ++active_ticks_;
    return out_;
  }

  const LegState& command() const noexcept { return out_; }
  /// m/s², per leg: the constant acceleration that moves the leg over the last tick as the
  /// command did, 2·(L₁ − L₀ − L̇₀·dt)/dt² (so L̇₀ + ā·dt/2 is its mean velocity). Equals
  /// command().acceleration on a limited tick.
  const LegVector& mean_acceleration() const noexcept { return mean_acceleration_; }
  bool active() const noexcept { return active_; }                ///< limited this tick
  unsigned flags(std::size_t leg) const noexcept { return flags_[leg]; }
  long active_ticks() const noexcept { return active_ticks_; }    ///< ticks limited since construction
  double lower() const noexcept { return lo_; }                   ///< m, usable stroke
  double upper() const noexcept { return hi_; }                   ///< m

 private:
  void set(Eigen::Index k, double L, double v, double a, double a_mean) noexcept {
    out_.length[k] = L;
    out_.velocity[k] = v;
    out_.acceleration[k] = a;
    mean_acceleration_[k] = a_mean;
  }

  // Which limit the cubic from (L, v), acceleration α + β t over the tick, to (L1, v1), with
  // the reported end acceleration a1, would break (kGuardNone: none). The end state must
  // also lie on or below the approach curve towards both stroke ends.
  unsigned cubic_violation(double L, double v, double alpha, double beta, double L1, double v1,
                           double a1) const noexcept {
    const double amax = lim_.leg_acceleration_max, vmax = lim_.leg_velocity_max, dt = dt_;
    if (!(std::abs(alpha) <= amax && std::abs(alpha + beta * dt) <= amax && std::abs(a1) <= amax))
      return kGuardAcceleration;
    double v_peak = std::max(std::abs(v), std::abs(v1));
    double t_turn = -1.0;  // where the velocity is extremal inside the tick (α + β t = 0)
    if (beta != 0.0) t_turn = -alpha / beta;
    if (t_turn > 0.0 && t_turn < dt) v_peak = std::max(v_peak, std::abs(v + t_turn * (alpha + 0.5 * beta * t_turn)));
    if (!(v_peak <= vmax)) return kGuardVelocity;
    if (!(L1 >= lo_ && L1 <= hi_)) return kGuardStroke;
    if (!(v1 <= approach_speed(hi_ - L1) && -v1 <= approach_speed(L1 - lo_))) return kGuardStroke;
    // The length inside the tick: extremal where the velocity changes sign.
    const double disc = alpha * alpha - 2.0 * beta * v;  // v + α t + β t²/2 = 0
    for (double t : {beta != 0.0 && disc >= 0.0 ? (-alpha + std::sqrt(disc)) / beta : -1.0,
                     beta != 0.0 && disc >= 0.0 ? (-alpha - std::sqrt(disc)) / beta : -1.0,
                     beta == 0.0 && alpha != 0.0 ? -v / alpha : -1.0}) {
      if (t > 0.0 && t < dt) {
        const double Lt = L + t * (v + t * (0.5 * alpha + beta * t / 6.0));
        if (!(Lt >= lo_ && Lt <= hi_)) return kGuardStroke;
      }
    }
    return kGuardNone;
  }

  // The approach curve V(d) = √(2·a_b·d + c²) − c (0 for d ≤ 0).
  double approach_speed(double d) const noexcept {
    const double c = a_brake_ / g_.approach_frequency;
    return std::sqrt(2.0 * a_brake_ * std::max(0.0, d) + c * c) - c;
  }

  // Largest acceleration that keeps the velocity towards a stroke end (v, at distance d)
  // on or below the approach curve after this tick: v + a·dt ≤ V(d − v·dt).
  double brake_bound(double d, double v) const noexcept {
    return (approach_speed(d - v * dt_) - v) / dt_;
  }

  PlatformLimits lim_;
  GuardParams g_;
  double dt_;
  double lo_, hi_, a_brake_;
  LegState out_;
  LegVector mean_acceleration_ = LegVector::Zero();
  LegState prev_;         // the last request, when it was finite
  bool have_prev_ = false;
  std::array<unsigned, kLegs> flags_{};
  bool active_ = false;
  long active_ticks_ = 0;
};

}  // namespace motioncue
