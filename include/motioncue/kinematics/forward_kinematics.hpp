#pragma once
/// \file
/// Forward kinematics by Newton–Raphson (thesis 2.3, eqs. 2.5–2.6): the pose whose leg
/// lengths equal the given ones. Iterates on the twist-like increment δ = [δp; δφ]
/// (δφ a rotation vector in {B}), solving J·δ = −(L(pose) − L*), which is the thesis's
/// Z⁻¹F step written with the leg-length residual instead of its square.
/// Every result carries a status; a wrong pose is never returned silently.
/// Real-time safe: no allocation, no throw.

#include <cmath>
#include <limits>

#include <Eigen/LU>

#include "motioncue/kinematics/fk_result.hpp"
#include "motioncue/kinematics/jacobian.hpp"

namespace motioncue {

struct FkSettings {
  int max_iterations = 30;
  double residual_tolerance = 1e-12;  ///< m, max |L_i(pose) − L_i*|
  double step_tolerance = 1e-12;      ///< m and rad, max |δ|
  /// Reciprocal condition estimate of the scaled J below which the pose is near-singular.
  double singular_rcond = 1e-6;
};

/// Solves for `out` starting from `guess`. `out` may alias `guess`.
///
/// The Jacobian is factored at the guess and reused while the residual falls at least
/// fourfold per step (chord iterations; from a 1 kHz warm start two steps reach 1e-12 m),
/// refreshed otherwise (Newton), with step halving when the residual would grow. The
/// iteration stops when the residual is below residual_tolerance and the next step below
/// step_tolerance; that last step is applied.
inline FkResult forward_kinematics(const PlatformModel& model, const LegVector& lengths,
                                   const PlatformPose& guess, PlatformPose& out,
                                   const FkSettings& settings = {}) noexcept {
  FkResult res;
  if (!lengths.allFinite() || (lengths.array() <= 0.0).any()) {
    res.status = FkStatus::InvalidInput;
    return res;
  }
  // Work with J scaled to [m, m·rad/scale]: its rcond is unit-independent (see jacobian.hpp).
  const double scale = characteristic_length(model);
  PlatformPose x = guess;
  LegGeometry geo;
  leg_geometry(model, x, geo);
  LegVector r = geo.length - lengths;
  double rn = r.cwiseAbs().maxCoeff();
  const auto factor = [&](Eigen::PartialPivLU<Matrix6>& lu) {
    Matrix6 J = jacobian(geo);
    J.rightCols<3>() /= scale;
    lu.compute(J);
  };
  Eigen::PartialPivLU<Matrix6> lu;
  factor(lu);
  const bool det0_positive = lu.determinant() > 0.0;
  bool converged = false;
  for (int it = 1; it <= settings.max_iterations && std::isfinite(rn); ++it) {
    Vector6 d = lu.solve(-r);
    d.tail<3>() /= scale;  // back to [m, rad]
    if (!d.allFinite()) break;
    const double step = std::max(d.head<3>().cwiseAbs().maxCoeff(), d.tail<3>().cwiseAbs().maxCoeff());
    if (rn <= settings.residual_tolerance && step <= settings.step_tolerance) {
      x.p_NoPo_B += d.head<3>();
      x.R_BP = rotation_from_vector(d.tail<3>()) * x.R_BP;
      res.iterations = it;
      converged = true;
      break;
    }
    // Step, halving it while the residual would grow.
    double lambda = 1.0, rtn = 0.0;
    PlatformPose trial;
    LegVector rt;
    for (int ls = 0; ls < 10; ++ls) {
      trial.p_NoPo_B = x.p_NoPo_B + lambda * d.head<3>();
      trial.R_BP = rotation_from_vector(lambda * d.tail<3>()) * x.R_BP;
      rt = leg_lengths(model, trial) - lengths;
      rtn = rt.cwiseAbs().maxCoeff();
      if (std::isfinite(rtn) && rtn < rn) break;
      lambda *= 0.5;
    }
    res.iterations = it;
    if (!std::isfinite(rtn) || !(rtn < rn)) break;  // no descent: stuck
    const bool slow = rtn > 0.25 * rn;
    x = trial;
    r = rt;
    rn = rtn;
    if (slow) {  // chord step too weak: refresh the Jacobian (Newton)
      leg_geometry(model, x, geo);
      factor(lu);
    }
  }
  out = x;  // products of exact rotations: orthonormal to rounding (the guess is re-orthonormalised)
  res.residual = rn;
  // Singularity indicator: the LU's pivot ratio is cheap; only when it is small is the
  // (costlier) reciprocal condition estimate computed to confirm.
  const auto piv = lu.matrixLU().diagonal().cwiseAbs();
  const double pivot_ratio = piv.minCoeff() / piv.maxCoeff();
  res.rcond = pivot_ratio < 1e-2 ? lu.rcond() : pivot_ratio;
  if (!converged) {
    res.status = FkStatus::NotConverged;
    return res;
  }
  res.status = FkStatus::Converged;
  if (res.rcond < settings.singular_rcond) {
    res.status = FkStatus::NearSingular;
  } else if ((lu.determinant() > 0.0) != det0_positive) {
    res.status = FkStatus::JumpedBranch;
  }
  return res;
}

/// Forward kinematics for a stream of leg lengths sampled at a fixed rate: warm-started
/// from the linear extrapolation of the last two solutions, and checked for continuity.
class ForwardKinematicsTracker {
 public:
  struct Settings {
    FkSettings fk;
    /// A solution farther than this from the extrapolated guess is a jumped branch
    /// (m for the translation, rad for the rotation).
    double max_jump_translation = 0.05;
    double max_jump_rotation = 0.1;
  };

  explicit ForwardKinematicsTracker(const PlatformModel& model) : ForwardKinematicsTracker(model, Settings{}) {}
  ForwardKinematicsTracker(const PlatformModel& model, const Settings& s) : model_(&model), settings_(s) {}

  /// Forgets the history; the next solve starts from `pose`.
  void reset(const PlatformPose& pose = {}) noexcept {
    last_ = prev_ = pose;
    have_prev_ = false;
  }

  /// Solves for the pose of `lengths`; on any status but Converged the history is kept
  /// (the next call starts again from the last good solution).
  FkResult solve(const LegVector& lengths, PlatformPose& out) noexcept {
    PlatformPose guess = last_;
    if (have_prev_) {  // linear extrapolation: x_{k+1} ≈ 2 x_k − x_{k−1}
      guess.p_NoPo_B = 2.0 * last_.p_NoPo_B - prev_.p_NoPo_B;
      guess.R_BP = orthonormalize(last_.R_BP * prev_.R_BP.transpose() * last_.R_BP);
    }
    FkResult r = forward_kinematics(*model_, lengths, guess, out, settings_.fk);
    if (r.status == FkStatus::Converged) {
      // ‖R₁ − R₂‖_F = 2√2·sin(θ/2) ≈ √2·θ for the angle θ between them.
      const double dp = (out.p_NoPo_B - guess.p_NoPo_B).norm();
      const double dr = (out.R_BP - guess.R_BP).norm() / std::sqrt(2.0);
      if (dp > settings_.max_jump_translation || dr > settings_.max_jump_rotation)
        r.status = FkStatus::JumpedBranch;
    }
    if (r.status == FkStatus::Converged || r.status == FkStatus::NearSingular) {
      prev_ = last_;
      last_ = out;
      have_prev_ = true;
    }
    return r;
  }

 private:
  const PlatformModel* model_;
  Settings settings_;
  PlatformPose last_, prev_;
  bool have_prev_ = false;
};

/// The platform's motion at `pose` from the legs' rates: the twist J⁻¹L̇ and the
/// acceleration J⁻¹(L̈ − J̇q̇) (the velocity terms: the legs' acceleration at zero platform
/// acceleration, from the inverse kinematics). `geo` is scratch. Real-time safe.
inline PlatformMotion platform_motion_from_legs(const PlatformModel& model, const PlatformPose& pose,
                                                const LegVector& velocity, const LegVector& acceleration,
                                                LegGeometry& geo) noexcept {
  leg_geometry(model, pose, geo);
  const Eigen::PartialPivLU<Matrix6> lu(jacobian(geo));
  PlatformMotion m;
  m.pose = pose;
  m.twist = lu.solve(velocity);
  LegState bias;
  leg_state(model, m, geo, bias);  // L̈ at zero platform acceleration: the velocity terms
  m.acceleration = lu.solve(acceleration - bias.acceleration);
  return m;
}

}  // namespace motioncue
