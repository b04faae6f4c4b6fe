#pragma once
/// \file
/// The legs' geometry at one pose and their lengths with two time derivatives (what the
/// inverse kinematics produce, inverse_kinematics.hpp).

#include "motioncue/types.hpp"

namespace motioncue {

/// Leg geometry at one pose. Leg i runs from base joint B_i to platform joint P_i.
struct LegGeometry {
  LegPoints q_B{};   ///< R_BP·p_PoPi_P: platform joint relative to the {P} origin, in {B} (m)
  LegPoints S_B{};   ///< leg vector B_i → P_i, in {B} (m), eq. 2.7
  LegPoints s_B{};   ///< unit leg direction, eq. 2.9
  LegVector length = LegVector::Zero();  ///< |S_i| (m), eq. 2.3
};

/// Leg lengths and their first two time derivatives.
struct LegState {
  LegVector length = LegVector::Zero();        ///< m
  LegVector velocity = LegVector::Zero();      ///< m/s, eq. 2.11
  LegVector acceleration = LegVector::Zero();  ///< m/s², eq. 2.15
};

}  // namespace motioncue
