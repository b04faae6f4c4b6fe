#pragma once
/// \file
/// The external load F of eq. 4.4 from the inverse dynamics, without counting the
/// actuator's own moving mass or damping twice (docs/hydraulics.md, "Load accounting").
///
/// The inverse dynamics force F_ID is the whole force the actuator must produce, A·P_L,
/// and it already contains the rod's axial inertia and weight and the prismatic friction.
/// The plant models M·ẍ + B·ẋ itself, so the load it receives is what remains:
///
///   reference model (thesis):  F = F_ID(reference) − M·L̈_ref − B·L̇_ref
///   coupled model:             F = M_e·ẍ + h_e,  M_e = M_J − M·I,  h_e = F_ID|ẍ=0 − M_J·b − B·L̇
///
/// where F_ID = M_J(q)·L̈ + F_ID|L̈=0 is the inverse dynamics written in joint space at the
/// actual pose and leg velocities (M_J the 6×6 joint-space inertia, b the velocity part
/// of L̈). Either way A·P_L = F_ID when the actuators follow the motion exactly.
/// Real-time safe: no allocation, no throw.

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "motioncue/dynamics/inverse_dynamics.hpp"
#include "motioncue/hydraulics/hydraulic_params.hpp"

namespace motioncue {

/// The plant's load in the reference model: F_ID − M·L̈_ref − B·L̇_ref (N per leg).
inline LegVector reference_actuator_load(const LegVector& inverse_dynamics_force, const LegState& reference,
                                         const HydraulicParams& p) noexcept {
  return inverse_dynamics_force - p.moving_mass * reference.acceleration - p.viscous_damping * reference.velocity;
}

/// The platform seen by the six actuators at the actual state: F = inertia·ẍ + bias,
/// held constant over one servo period (the inertia is integrated implicitly with the
/// actuators, so no lagged acceleration enters).
struct CoupledLoad {
  Matrix6 inertia = Matrix6::Zero();  ///< M_e (kg): symmetric, M·I + M_e positive definite
  LegVector bias = LegVector::Zero(); ///< h_e (N): gravity, velocity terms, friction, external wrench
};

/// Preallocated workspace of coupled_actuator_load.
struct CoupledLoadData {
  InverseDynamicsData id;
  InverseDynamicsResult result;
  LegGeometry geo;
  LegState legs;
  Matrix6 J = Matrix6::Zero();
  Matrix6 Mx = Matrix6::Zero();  ///< ∂F_ID/∂(platform acceleration) (mixed units)
  Matrix6 MJ = Matrix6::Zero();  ///< joint-space inertia M_J (kg)
  LegVector b = LegVector::Zero();
  Eigen::PartialPivLU<Matrix6> lu{Matrix6::Identity()};
};

/// Joint-space inertia and bias at the actual pose and leg velocities (e.g. from the
/// forward kinematics of the plant's leg lengths and the plant's leg velocities), from
/// seven evaluations of inverse_dynamics() (F_ID is affine in the platform acceleration).
/// Returns false (and leaves `out` unchanged) at a singular pose.
inline bool coupled_actuator_load(const PlatformModel& model, const PlatformPose& pose,
                                  const LegVector& leg_velocity, const HydraulicParams& p,
                                  CoupledLoadData& d, CoupledLoad& out,
                                  const ExternalWrench& ext = {}) noexcept {
  leg_geometry(model, pose, d.geo);
  d.J = jacobian(d.geo);
  d.lu.compute(d.J);
  if (!(std::abs(d.lu.determinant()) > 1e-12)) return false;
  PlatformMotion m;
  m.pose = pose;
  m.twist = d.lu.solve(leg_velocity);  // L̇ = J·twist
  m.acceleration.setZero();
  if (!inverse_dynamics(model, m, ext, d.id, d.result)) return false;
  const LegVector F0 = d.result.force;
  leg_state(model, m, d.geo, d.legs);
  d.b = d.legs.acceleration;  // L̈ at zero platform acceleration: L̈ = J·a + b
  for (Eigen::Index k = 0; k < Eigen::Index(kLegs); ++k) {
    m.acceleration.setZero();
    m.acceleration[k] = 1.0;
    if (!inverse_dynamics(model, m, ext, d.id, d.result)) return false;
    d.Mx.col(k) = d.result.force - F0;
  }
  // F = Mx·a + F0 and a = J⁻¹(L̈ − b): M_J = Mx·J⁻¹.
  d.MJ = d.Mx * d.lu.inverse();
  d.MJ = 0.5 * (d.MJ + d.MJ.transpose()).eval();  // symmetric up to rounding (tested)
  out.inertia = d.MJ - p.moving_mass * Matrix6::Identity();
  out.bias = F0 - d.MJ * d.b - p.viscous_damping * leg_velocity;
  return true;
}

}  // namespace motioncue
