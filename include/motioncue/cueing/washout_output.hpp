#pragma once
/// \file
/// What one washout step produces and reports (classical_washout.hpp runs it).

#include <cstdint>

#include "motioncue/detail/enum_name.hpp"
#include "motioncue/kinematics/pose.hpp"

namespace motioncue {

enum class WashoutStatus : std::uint8_t {
  Ok = 0,
  /// The sample had a non-finite field: it was replaced by the last good sample (the
  /// filters keep running on it, so the command stays smooth). Nothing non-finite enters
  /// a filter state.
  InputRejected,
  /// A field exceeded WashoutInputLimits and was clamped.
  InputLimited,
};

inline const char* to_string(WashoutStatus s) noexcept {
  return detail::enum_name(s, {"ok", "input_rejected", "input_limited"});
}

/// Everything one step produces. Positions are displacements from neutral, in {B}.
struct WashoutOutput {
  PlatformMotion platform;            ///< the {P} origin: pose, twist, acceleration (in {B})
  Vector3 p_head = Vector3::Zero();   ///< head displacement from its neutral position (m)
  Vector3 v_head = Vector3::Zero();   ///< m/s
  Vector3 a_head = Vector3::Zero();   ///< m/s², the translational acceleration commanded
  Vector3 rpy = Vector3::Zero();      ///< total attitude (rad)
  Vector3 rpy_dot = Vector3::Zero();  ///< rad/s
  Vector3 rpy_ddot = Vector3::Zero(); ///< rad/s²
  Vector3 rpy_hp = Vector3::Zero();   ///< high-pass angular channel's share (rad)
  Vector3 rpy_tilt = Vector3::Zero(); ///< tilt coordination's share (rad): [roll, pitch, 0]
  Vector3 f_scaled = Vector3::Zero(); ///< f₁, the scaled specific-force deviation (m/s², head axes)
  Vector3 w_scaled = Vector3::Zero(); ///< ω₁, the scaled angular rate (rad/s)
  bool tilt_rate_limited = false;     ///< the tilt rate limiter acted this step
};

}  // namespace motioncue
