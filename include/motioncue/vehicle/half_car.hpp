#pragma once
/// \file
/// The thesis's half-car model (3.5, eqs. 3.11–3.36) as a built-in vehicle: from forward
/// acceleration a_x and yaw rate r (and an initial speed) it produces the speed V, the
/// lateral acceleration a_y = V·r (3.24), body pitch and roll from load transfer (3.18,
/// 3.30), heave (3.19, 3.31, 3.32), and their rates and accelerations.
///
/// Two deliberate departures (docs/vehicle.md):
///  - The heave s_z appears on both sides of its own definition (3.14–3.19, 3.26–3.32);
///    the loop is linear, s_z = c·(h + s_z), and is solved exactly: s_z = c·h / (1 − c).
///  - The model is quasi-static; differentiating it (3.34–3.36) turns steps and ramps into
///    impulses. The quasi-static pitch, roll and heave are therefore the targets of the
///    body's suspension modes, second-order low-passes at the ride frequency (config), whose
///    states give finite, consistent rates and accelerations independent of the step size.
///    A high mode frequency recovers the thesis's quasi-static behaviour.
/// Construction allocates; step() is real-time safe.

#include <array>
#include <optional>

#include "motioncue/cueing/lti_filter.hpp"
#include "motioncue/vehicle/half_car_params.hpp"
#include "motioncue/vehicle/vehicle_state.hpp"

namespace motioncue {

/// The quasi-static body attitude and heave for one (a_x, a_y).
struct HalfCarQuasiStatic {
  double pitch = 0.0;   ///< θ_y (rad), negative = nose up (under acceleration)
  double roll = 0.0;    ///< θ_x (rad), positive = left side up (in a left turn)
  double heave = 0.0;   ///< s_z (m), CG height change
  double coupling = 0.0;  ///< c of s_z = c (h + s_z); |c| ≥ 0.5 is clamped (no static equilibrium near 1)
  std::array<double, 4> wheel_loads{};  ///< N: front, rear (3.14, 3.15), left, right (3.26, 3.27)
};

class HalfCar {
 public:
  HalfCar(const HalfCarParams& p, double dt);

  /// At rest (or cruising) at `speed` (m/s), body at its static attitude.
  void reset(double speed) noexcept;

  /// Advances one step with the new input sample; returns the CG motion.
  /// a_x: forward acceleration (m/s²), yaw_rate: r (rad/s, positive turns left).
  const VehicleState& step(double a_x, double yaw_rate) noexcept;

  /// Eqs. 3.14–3.32 with the algebraic loop solved exactly.
  HalfCarQuasiStatic quasi_static(double a_x, double a_y) const noexcept;

  const VehicleState& state() const noexcept { return state_; }
  const HalfCarParams& params() const noexcept { return p_; }

 private:
  HalfCarParams p_;
  double dt_;
  std::array<DiscreteLti<2, 3>, 3> modes_;  // pitch, roll, heave
  double a_x_prev_ = 0.0, r_prev_ = 0.0;
  VehicleState state_;
};

}  // namespace motioncue
