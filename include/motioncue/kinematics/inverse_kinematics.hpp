#pragma once
/// \file
/// Inverse kinematics (thesis 2.2, eqs. 2.1–2.3 and 2.7–2.15): leg vectors, lengths,
/// rates and accelerations from the platform pose, twist and acceleration.
/// Real-time safe: no allocation, no throw.

#include "motioncue/kinematics/leg_state.hpp"
#include "motioncue/kinematics/pose.hpp"
#include "motioncue/platform_model.hpp"

namespace motioncue {

/// Leg vectors and lengths (eqs. 2.1–2.3, 2.7–2.9).
inline void leg_geometry(const PlatformModel& model, const PlatformPose& pose,
                         LegGeometry& out) noexcept {
  const Vector3 t = pose.p_NoPo_B + model.p_BoNo_B();
  for (std::size_t i = 0; i < kLegs; ++i) {
    out.q_B[i] = pose.R_BP * model.platform_joint(i);
    out.S_B[i] = out.q_B[i] + t - model.base_joint(i);
    const double L = out.S_B[i].norm();
    out.length[static_cast<Eigen::Index>(i)] = L;
    out.s_B[i] = out.S_B[i] / L;
  }
}

/// Leg lengths only (eq. 2.3).
inline LegVector leg_lengths(const PlatformModel& model, const PlatformPose& pose) noexcept {
  const Vector3 t = pose.p_NoPo_B + model.p_BoNo_B();
  LegVector L;
  for (std::size_t i = 0; i < kLegs; ++i)
    L[static_cast<Eigen::Index>(i)] = (pose.R_BP * model.platform_joint(i) + t - model.base_joint(i)).norm();
  return L;
}

/// Leg lengths, rates (eqs. 2.10–2.11) and accelerations (eqs. 2.14–2.15).
/// L̈ = s·S̈ + L·W·W with W = s × Ṡ / L, i.e. L̈ = s·S̈ + (|Ṡ|² − L̇²)/L.
inline void leg_state(const PlatformModel& model, const PlatformMotion& m, LegGeometry& geo,
                      LegState& out) noexcept {
  leg_geometry(model, m.pose, geo);
  const Vector3 v = m.twist.head<3>(), w = m.twist.tail<3>();
  const Vector3 a = m.acceleration.head<3>(), al = m.acceleration.tail<3>();
  for (std::size_t i = 0; i < kLegs; ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    const Vector3& q = geo.q_B[i];
    const Vector3& s = geo.s_B[i];
    const double L = geo.length[k];
    const Vector3 wq = w.cross(q);
    const Vector3 Sd = wq + v;                          // 2.10
    const Vector3 Sdd = al.cross(q) + w.cross(wq) + a;  // 2.14
    const double Ld = s.dot(Sd);                        // 2.11
    out.length[k] = L;
    out.velocity[k] = Ld;
    out.acceleration[k] = s.dot(Sdd) + (Sd.squaredNorm() - Ld * Ld) / L;  // 2.15
  }
}

}  // namespace motioncue
