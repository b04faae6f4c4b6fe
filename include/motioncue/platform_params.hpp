#pragma once
/// \file
/// The parameters of one Stewart platform as plain structs: joint geometry, limits,
/// inertia, friction (thesis chapter 2). PlatformModel (platform_model.hpp) validates them
/// and derives the neutral pose. Positions in m, angles in rad, SI throughout.

#include <optional>

#include "motioncue/types.hpp"

namespace motioncue {

/// Kinematic and actuator limits of the platform.
struct PlatformLimits {
  double leg_length_min = 0.0;        ///< m, joint centre to joint centre
  double leg_length_max = 0.0;        ///< m
  double leg_velocity_max = 0.0;      ///< m/s, |dL/dt|
  double leg_acceleration_max = 0.0;  ///< m/s², |d²L/dt²|
  double base_joint_cone_max = 0.0;   ///< rad, angle of the leg from its neutral direction, in {B}
  double platform_joint_cone_max = 0.0;  ///< rad, same, measured in {P}
};

/// Payload (moving platform with cabin and driver) as one rigid body.
struct PayloadInertia {
  double mass = 0.0;                           ///< kg
  Vector3 p_PoPcm_P = Vector3::Zero();         ///< m, centre of gravity in {P}
  Matrix3 I_Pcm_P = Matrix3::Zero();           ///< kg·m², about the CG, {P} axes
};

/// One part of a leg (lower = cylinder body, upper = piston and rod), axisymmetric.
struct LegPartInertia {
  double mass = 0.0;  ///< kg
  /// m, along the leg: lower part from the base joint; upper part from the platform
  /// joint towards the base.
  double cg_distance = 0.0;
  /// kg·m² about the part's CG: [transverse about the universal joint's moving axis,
  /// transverse about the third axis, axial] (thesis frame D/U: x along the leg).
  Vector3 inertia_tta = Vector3::Zero();
};

/// Viscous joint friction (thesis eqs. 2.25–2.37).
struct JointFriction {
  double universal = 0.0;  ///< C_u, N·m·s/rad, base joints
  double prismatic = 0.0;  ///< C_p, N·s/m, the actuator's sliding joint
  double spherical = 0.0;  ///< C_s, N·m·s/rad, platform joints
};

/// Raw parameters as read from a platform file. Positions in m, angles in rad.
struct PlatformParams {
  LegPoints p_BoBi_B{};  ///< base joint i, in {B}
  LegPoints p_PoPi_P{};  ///< platform joint i, in {P}
  /// Fixed axis k_i of each universal joint, in {B} (eq. 2.16). Default: horizontal and
  /// tangential to the base-joint circle.
  std::optional<LegPoints> k_B;
  double neutral_height = 0.0;  ///< m, height of the {P} origin above the {B} origin at neutral
  PlatformLimits limits;
  PayloadInertia payload;
  LegPartInertia lower;  ///< every leg's lower part (cylinder)
  LegPartInertia upper;  ///< every leg's upper part (rod)
  JointFriction friction;
  double gravity = 9.81;  ///< m/s², acts along -z of {B}
};

/// Leg i's vector B_i → P_i at the neutral pose, in {B} (m): its length is the neutral leg
/// length.
inline Vector3 neutral_leg(const PlatformParams& p, std::size_t i) noexcept {
  return p.p_PoPi_P[i] + Vector3(0.0, 0.0, p.neutral_height) - p.p_BoBi_B[i];
}

}  // namespace motioncue
