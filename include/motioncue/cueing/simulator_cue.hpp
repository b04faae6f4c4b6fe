#pragma once
/// \file
/// What the driver feels on the simulator: specific force and angular motion at the head
/// point h (in {P}) for a platform motion, expressed in head (= {P}) axes, so that it can
/// be compared with the vehicle's HeadMotion. Works for the commanded motion (the washout's
/// output) and for the actual one (from the plant through forward kinematics).
///   a_H = a_Po + α × (R h) + ω × (ω × (R h)),  f = Rᵀ (a_H − g_B),  ω_P = Rᵀ ω,  ω̇_P = Rᵀ α.
/// Real-time safe.

#include "motioncue/cueing/euler_rates.hpp"
#include "motioncue/kinematics/pose.hpp"
#include "motioncue/vehicle/head_motion.hpp"

namespace motioncue {

inline HeadMotion simulator_head_motion(const PlatformMotion& m, const Vector3& p_PoH_P, double g) noexcept {
  const Matrix3& R = m.pose.R_BP;
  const Vector3 w = m.twist.tail<3>(), al = m.acceleration.tail<3>();
  const Vector3 Rh = R * p_PoH_P;
  const Vector3 a_H = m.acceleration.head<3>() + al.cross(Rh) + w.cross(w.cross(Rh));
  HeadMotion h;
  h.f_H = R.transpose() * (a_H + Vector3(0.0, 0.0, g));
  h.w_H = R.transpose() * w;
  h.dw_H = R.transpose() * al;
  return h;
}

/// The platform motion (the {P} origin in {B}) that moves the head point h (in {P}) by
/// p_head, v_head, a_head from its neutral position (m, m/s, m/s², in {B}) with the attitude
/// R (= rotation_from_rpy(rpy)) and z-y-x Euler angles rpy and their rates:
///   p_Po = p_H + h − R h,  v_Po = v_H − ω × (R h),  a_Po = a_H − α × (R h) − ω × (ω × (R h)).
/// The inverse of simulator_head_motion()'s kinematics. Real-time safe.
inline void platform_motion_from_head(const Vector3& p_head, const Vector3& v_head, const Vector3& a_head,
                                      const Matrix3& R, const Vector3& rpy, const Vector3& rpy_dot,
                                      const Vector3& rpy_ddot, const Vector3& p_PoH_P, PlatformMotion& pm) noexcept {
  pm.pose.R_BP = R;
  const Vector3 w = angular_velocity_from_euler(rpy, rpy_dot);
  const Vector3 al = angular_acceleration_from_euler(rpy, rpy_dot, rpy_ddot);
  const Vector3 Rh = R * p_PoH_P;
  pm.pose.p_NoPo_B = p_head + p_PoH_P - Rh;
  pm.twist << v_head - w.cross(Rh), w;
  pm.acceleration << a_head - al.cross(Rh) - w.cross(w.cross(Rh)), al;
}

}  // namespace motioncue
