#pragma once
/// \file
/// The CG's linear acceleration and its specific force, each from the other (thesis eq. 3.1,
/// f = a − g): with g_V = gravity_in_vehicle(roll, pitch, g) = R_IVᵀ·(0, 0, −g),
///   f_V = a_IVo_V − g_V,    a_IVo_V = f_V + g_V.
/// At rest on level ground f_V = (0, 0, +g). At rest at pitch θ (x forward, y left, z up, so
/// nose-up is θ < 0) f_V = g·(−sin θ, 0, cos θ): nose-up presses the driver into the seat
/// back as a forward acceleration would. Vehicle axes at the CG, SI. Real-time safe: no
/// allocation, no throw.

#include "motioncue/vehicle/head_motion.hpp"

namespace motioncue {

/// m/s², vehicle axes: the CG acceleration (gravity excluded) from the specific force `f_V`
/// (m/s², vehicle axes) of a vehicle at `roll`, `pitch` (rad), gravity `g` (m/s²).
inline Vector3 acceleration_from_specific_force(const Vector3& f_V, double roll, double pitch, double g) noexcept {
  return f_V + gravity_in_vehicle(roll, pitch, g);
}

/// m/s², vehicle axes: the specific force from the CG acceleration `a_V` (the inverse).
inline Vector3 specific_force_from_acceleration(const Vector3& a_V, double roll, double pitch, double g) noexcept {
  return a_V - gravity_in_vehicle(roll, pitch, g);
}

}  // namespace motioncue
