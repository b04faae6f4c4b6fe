#pragma once
/// \file
/// The immutable description of one Stewart platform: joint geometry, limits, inertia,
/// friction (thesis chapter 2). Built once at configuration time (may throw); every
/// real-time function takes it by const reference.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>

#include "motioncue/kinematics/rotation.hpp"
#include "motioncue/param_error.hpp"
#include "motioncue/platform_params.hpp"
#include "motioncue/types.hpp"

namespace motioncue {

namespace detail {
/// Closest distance between segments [a0,a1] and [b0,b1].
inline double segment_distance(const Vector3& a0, const Vector3& a1, const Vector3& b0,
                               const Vector3& b1) {
  const Vector3 u = a1 - a0, v = b1 - b0, w = a0 - b0;
  const double a = u.dot(u), b = u.dot(v), c = v.dot(v), d = u.dot(w), e = v.dot(w);
  const double den = a * c - b * b;
  double sc = den > 1e-14 * a * c ? std::clamp((b * e - c * d) / den, 0.0, 1.0) : 0.0;
  double tc = (b * sc + e) / c;
  if (tc < 0.0) {
    tc = 0.0;
    sc = std::clamp(-d / a, 0.0, 1.0);
  } else if (tc > 1.0) {
    tc = 1.0;
    sc = std::clamp((b - d) / a, 0.0, 1.0);
  }
  return (w + sc * u - tc * v).norm();
}
}  // namespace detail

/// Validated platform with derived neutral-pose quantities. Immutable after construction.
class PlatformModel {
 public:
  /// Validates `p`; throws ConfigError naming the field on any violation.
  explicit PlatformModel(const PlatformParams& p) : params_(p) {
    if (auto e = validate(p)) throw ConfigError(*e);
    derive();
  }

  /// Checks every physical and geometric constraint; returns the first violation.
  static std::optional<ParamError> validate(const PlatformParams& p);

  const PlatformParams& params() const noexcept { return params_; }
  const PlatformLimits& limits() const noexcept { return params_.limits; }
  const Vector3& base_joint(std::size_t i) const noexcept { return params_.p_BoBi_B[i]; }
  const Vector3& platform_joint(std::size_t i) const noexcept { return params_.p_PoPi_P[i]; }
  const Vector3& universal_axis(std::size_t i) const noexcept { return k_B_[i]; }
  double neutral_height() const noexcept { return params_.neutral_height; }
  /// Translation of {P} in {B} at the neutral pose: (0, 0, neutral_height).
  Vector3 p_BoNo_B() const noexcept { return {0.0, 0.0, params_.neutral_height}; }
  /// Leg lengths at the neutral pose (m).
  const LegVector& neutral_lengths() const noexcept { return L0_; }
  /// Unit leg directions at the neutral pose, in {B} (= in {P} there, since R = I).
  const LegPoints& neutral_directions() const noexcept { return s0_; }
  /// Gravity vector in {B} (m/s²).
  Vector3 g_B() const noexcept { return {0.0, 0.0, -params_.gravity}; }
  /// Total moving mass: payload plus the upper parts plus the lower parts (kg).
  double moving_mass() const noexcept {
    return params_.payload.mass + double(kLegs) * (params_.upper.mass + params_.lower.mass);
  }

 private:
  void derive() {
    for (std::size_t i = 0; i < kLegs; ++i) {
      const Vector3 S = neutral_leg(params_, i);
      L0_[i] = S.norm();
      s0_[i] = S / L0_[i];
    }
    k_B_ = params_.k_B ? *params_.k_B : default_universal_axes(params_);
  }
  static LegPoints default_universal_axes(const PlatformParams& p) {
    LegPoints k;
    for (std::size_t i = 0; i < kLegs; ++i) {
      Vector3 r(p.p_BoBi_B[i].x(), p.p_BoBi_B[i].y(), 0.0);
      if (r.norm() < 1e-9) r = Vector3::UnitX();
      k[i] = Vector3::UnitZ().cross(r).normalized();  // horizontal, tangential
    }
    return k;
  }

  PlatformParams params_;
  LegVector L0_ = LegVector::Zero();
  LegPoints s0_{};
  LegPoints k_B_{};
};

inline std::optional<ParamError> PlatformModel::validate(const PlatformParams& p) {
  using detail::fmt;
  const auto finite = [](const Vector3& v) { return v.allFinite(); };
  for (std::size_t i = 0; i < kLegs; ++i) {
    if (!finite(p.p_BoBi_B[i]))
      return ParamError{"p_BoBi_B", "joint " + std::to_string(i + 1) + " is not finite"};
    if (!finite(p.p_PoPi_P[i]))
      return ParamError{"p_PoPi_P",
                        "joint " + std::to_string(i + 1) + " is not finite"};
  }
  for (std::size_t i = 0; i < kLegs; ++i)
    for (std::size_t j = i + 1; j < kLegs; ++j) {
      if ((p.p_BoBi_B[i] - p.p_BoBi_B[j]).norm() < 1e-3)
        return ParamError{"p_BoBi_B", "joints " + std::to_string(i + 1) + " and " +
                                                        std::to_string(j + 1) +
                                                        " coincide (closer than 1 mm); each leg needs its own joint"};
      if ((p.p_PoPi_P[i] - p.p_PoPi_P[j]).norm() < 1e-3)
        return ParamError{"p_PoPi_P",
                          "joints " + std::to_string(i + 1) + " and " + std::to_string(j + 1) +
                              " coincide (closer than 1 mm); each leg needs its own joint"};
    }
  if (!(std::isfinite(p.neutral_height) && p.neutral_height > 0.0))
    return ParamError{"neutral_height",
                      "is " + fmt(p.neutral_height) + "; must be a positive height in metres"};
  const auto& l = p.limits;
  if (!(std::isfinite(l.leg_length_min) && l.leg_length_min > 0.0))
    return ParamError{"limits.leg_length_min", "is " + fmt(l.leg_length_min) + "; must be > 0"};
  if (!(std::isfinite(l.leg_length_max) && l.leg_length_max > l.leg_length_min))
    return ParamError{"limits.leg_length_max",
                      "is " + fmt(l.leg_length_max) + "; must be greater than leg_length_min_m (" +
                          fmt(l.leg_length_min) + ")"};
  if (!(std::isfinite(l.leg_velocity_max) && l.leg_velocity_max > 0.0))
    return ParamError{"limits.leg_velocity_max", "is " + fmt(l.leg_velocity_max) + "; must be > 0"};
  if (!(std::isfinite(l.leg_acceleration_max) && l.leg_acceleration_max > 0.0))
    return ParamError{"limits.leg_acceleration_max",
                      "is " + fmt(l.leg_acceleration_max) + "; must be > 0"};
  const double kDeg = 180.0 / M_PI;
  if (!(l.base_joint_cone_max > 0.0 && l.base_joint_cone_max < M_PI / 2))
    return ParamError{"limits.base_joint_cone_max",
                      "is " + fmt(l.base_joint_cone_max * kDeg) + "; must be in (0, 90) deg"};
  if (!(l.platform_joint_cone_max > 0.0 && l.platform_joint_cone_max < M_PI / 2))
    return ParamError{"limits.platform_joint_cone_max",
                      "is " + fmt(l.platform_joint_cone_max * kDeg) + "; must be in (0, 90) deg"};
  // Payload.
  const auto& pl = p.payload;
  if (!(std::isfinite(pl.mass) && pl.mass > 0.0))
    return ParamError{"payload.mass", "is " + fmt(pl.mass) + "; must be > 0"};
  if (!finite(pl.p_PoPcm_P)) return ParamError{"payload.p_PoPcm_P", "is not finite"};
  const Matrix3& I = pl.I_Pcm_P;
  if (!I.allFinite()) return ParamError{"payload.I_Pcm_P", "is not finite"};
  if ((I - I.transpose()).cwiseAbs().maxCoeff() > 1e-9 * std::max(1.0, I.cwiseAbs().maxCoeff()))
    return ParamError{"payload.I_Pcm_P",
                      "is not symmetric (I[0][1]=" + fmt(I(0, 1)) + ", I[1][0]=" + fmt(I(1, 0)) +
                          ", ...); an inertia tensor must equal its transpose"};
  {
    Eigen::SelfAdjointEigenSolver<Matrix3> es(I);
    const Vector3 ev = es.eigenvalues();
    if (ev.minCoeff() <= 0.0)
      return ParamError{"payload.I_Pcm_P",
                        "is not positive definite (smallest principal moment " + fmt(ev.minCoeff()) +
                            " kg·m²); all principal moments must be > 0"};
    if (ev(0) + ev(1) < ev(2) * (1.0 - 1e-9))
      return ParamError{"payload.I_Pcm_P",
                        "violates the triangle inequality of principal moments (" + fmt(ev(0)) +
                            " + " + fmt(ev(1)) + " < " + fmt(ev(2)) + "); no rigid body has it"};
  }
  // Legs.
  const auto part = [&](const LegPartInertia& lp, const char* pre) -> std::optional<ParamError> {
    const std::string s(pre);
    if (!(std::isfinite(lp.mass) && lp.mass > 0.0))
      return ParamError{s + ".mass", "is " + fmt(lp.mass) + "; must be > 0"};
    // The part's centre of gravity lies on the leg between its joints, whose distance is at
    // least the shortest leg length.
    if (!(std::isfinite(lp.cg_distance) && lp.cg_distance >= 0.0 && lp.cg_distance <= p.limits.leg_length_min))
      return ParamError{s + ".cg_distance",
                        "is " + fmt(lp.cg_distance) + " m; must be in [0, leg_length_min_m = " +
                            fmt(p.limits.leg_length_min) + " m] (on the leg, between its joints)"};
    const Vector3& t = lp.inertia_tta;
    if (!t.allFinite() || t.minCoeff() <= 0.0)
      return ParamError{s + ".inertia_tta",
                        "must be three positive moments [transverse, transverse, axial] in kg·m²"};
    if (std::abs(t(0) - t(1)) > 1e-9 * t(0))
      return ParamError{s + ".inertia_tta",
                        "transverse moments differ (" + fmt(t(0)) + " vs " + fmt(t(1)) +
                            "); the model neglects leg spin and needs axisymmetric leg parts"};
    if (t(2) > 2.0 * t(0) * (1.0 + 1e-9))
      return ParamError{s + ".inertia_tta",
                        "axial moment " + fmt(t(2)) + " exceeds twice the transverse moment; no rigid body has it"};
    return std::nullopt;
  };
  if (auto e = part(p.lower, "lower")) return e;
  if (auto e = part(p.upper, "upper")) return e;
  const auto& f = p.friction;
  if (!(f.universal >= 0.0 && std::isfinite(f.universal)))
    return ParamError{"friction.universal", "is " + fmt(f.universal) + "; must be >= 0"};
  if (!(f.prismatic >= 0.0 && std::isfinite(f.prismatic)))
    return ParamError{"friction.prismatic", "is " + fmt(f.prismatic) + "; must be >= 0"};
  if (!(f.spherical >= 0.0 && std::isfinite(f.spherical)))
    return ParamError{"friction.spherical", "is " + fmt(f.spherical) + "; must be >= 0"};
  if (!(std::isfinite(p.gravity) && p.gravity >= 9.7 && p.gravity <= 9.9))
    return ParamError{"gravity",
                      "is " + fmt(p.gravity) + "; must be in [9.7, 9.9] (the Earth's, 9.78 at the equator to 9.83 at the poles)"};
  if (p.k_B) {
    for (std::size_t i = 0; i < kLegs; ++i)
      if (!(*p.k_B)[i].allFinite() || (*p.k_B)[i].norm() < 1e-9)
        return ParamError{"k_B",
                          "axis " + std::to_string(i + 1) + " must be a finite non-zero vector"};
  }
  // Legs must not cross (closest approach between the legs' segments, ends excluded,
  // below a leg's diameter). Checked first: crossed legs usually mean a wrong joint order,
  // which also puts the lengths out of stroke.
  LegPoints S;
  for (std::size_t i = 0; i < kLegs; ++i) S[i] = p.p_PoPi_P[i] + Vector3(0, 0, p.neutral_height) - p.p_BoBi_B[i];
  for (std::size_t i = 0; i < kLegs; ++i)
    for (std::size_t j = i + 1; j < kLegs; ++j) {
      const Vector3 ai = p.p_BoBi_B[i] + 0.02 * S[i], bi = p.p_BoBi_B[i] + 0.98 * S[i];
      const Vector3 aj = p.p_BoBi_B[j] + 0.02 * S[j], bj = p.p_BoBi_B[j] + 0.98 * S[j];
      const double d = detail::segment_distance(ai, bi, aj, bj);
      if (d < 0.05)
        return ParamError{"p_PoPi_P",
                          "legs " + std::to_string(i + 1) + " and " + std::to_string(j + 1) +
                              " cross at the neutral pose (closest approach " + fmt(d) +
                              " m); leg i joins base joint i to platform joint i, check the order"};
    }
  // The neutral pose itself must respect the limits.
  for (std::size_t i = 0; i < kLegs; ++i) {
    const double L = S[i].norm();
    if (L <= l.leg_length_min || L >= l.leg_length_max)
      return ParamError{"neutral_height",
                        "gives leg " + std::to_string(i + 1) + " a neutral length of " + fmt(L) +
                            " m, outside the stroke (" + fmt(l.leg_length_min) + ", " +
                            fmt(l.leg_length_max) + ") m"};
    if (p.k_B && (*p.k_B)[i].normalized().cross(S[i] / L).norm() < 1e-3)
      return ParamError{"k_B",
                        "axis " + std::to_string(i + 1) + " is parallel to its leg at the neutral pose"};
  }
  // Non-singular at neutral.
  Matrix6 J;
  for (std::size_t i = 0; i < kLegs; ++i) {
    const Vector3 s = S[i].normalized();
    J.row(static_cast<Eigen::Index>(i)) << s.transpose(), p.p_PoPi_P[i].cross(s).transpose();
  }
  Eigen::JacobiSVD<Matrix6> svd(J);
  const double cond = svd.singularValues()(0) / svd.singularValues()(5);
  if (!(cond < 1e4))
    return ParamError{"p_PoPi_P",
                      "the neutral pose is singular (Jacobian condition number " + fmt(cond) +
                          "); the joints cannot hold the platform in all six directions"};
  return std::nullopt;
}

}  // namespace motioncue
