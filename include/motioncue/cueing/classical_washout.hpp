#pragma once
/// \file
/// The classical washout filter (thesis 3.4, Fig. 3-3 to 3-8, after Reid & Nahon):
/// specific force and angular rate at the driver's head in the vehicle → motion of the
/// driver's head point on the simulator → platform pose, twist and acceleration.
///
///  high-pass specific force:  f₁ = scale(f − f_rest) → R_IS f₁ → 3rd-order HP → ∫∫ → head position
///  high-pass angular rate:    ω₁ = scale(ω) → T_s(β) ω₁ → 2nd-order HP → ∫ → β_HP
///  low-pass tilt coordination: f₁ → 2nd-order LP → θ_y = −asin(f_x/g), θ_x = asin(f_y/(g cos θ_y))
///                              → rate limit (3°/s) → critically damped smoothing → β_LP
///  attitude β = β_HP + β_LP (Euler angles, z-y-x)
///
/// Every filter is discretised exactly for a piecewise-linear input (lti_filter.hpp), so
/// the trajectory does not depend on the step size; pose, twist and acceleration come from
/// the same filter states and are exact derivatives of one another. docs/cueing.md gives
/// the choices made where the thesis is ambiguous.
/// Construction allocates (configuration time); step() is noexcept and allocation-free.

#include <cstdint>

#include "motioncue/cueing/washout_output.hpp"
#include "motioncue/cueing/head_input_gate.hpp"
#include "motioncue/cueing/lti_filter.hpp"
#include "motioncue/cueing/washout_params.hpp"
#include "motioncue/kinematics/pose.hpp"
#include "motioncue/vehicle/head_motion.hpp"

namespace motioncue {

class ClassicalWashout {
 public:
  /// Validates `p` (throws ConfigError naming the field) and discretises every filter
  /// for the step dt (s).
  ClassicalWashout(const WashoutParams& p, double dt);

  /// Back to neutral with the driver at rest (f = (0, 0, g), ω = 0).
  void reset() noexcept;

  /// One step with the head motion in the vehicle. Real-time safe.
  WashoutStatus step(const HeadMotion& in, WashoutOutput& out) noexcept;

  const WashoutParams& params() const noexcept { return p_; }
  double dt() const noexcept { return dt_; }
  const WashoutOutput& last() const noexcept { return out_; }

  /// The discrete filters, for frequency-response tests and the OMCT.
  const DiscreteLti<3, 3>& translational_filter(int axis) const { return hp_trans_[std::size_t(axis)]; }
  const DiscreteLti<2, 3>& rotational_filter(int axis) const { return hp_rot_[std::size_t(axis)]; }
  const DiscreteLti<2, 3>& tilt_lowpass(int axis) const { return lp_tilt_[std::size_t(axis)]; }
  const DiscreteLti<2, 3>& tilt_smoothing(int axis) const { return smooth_tilt_[std::size_t(axis)]; }

 private:
  WashoutParams p_;
  double dt_;
  std::array<DiscreteLti<3, 3>, 3> hp_trans_;   // outputs: position, velocity, acceleration
  std::array<DiscreteLti<2, 3>, 3> hp_rot_;     // outputs: angle, rate, angular acceleration (Euler)
  std::array<DiscreteLti<2, 3>, 2> lp_tilt_;    // low-passed scaled specific force (value used)
  std::array<DiscreteLti<2, 3>, 2> smooth_tilt_;  // tilt angle, rate, acceleration
  std::array<double, 2> tilt_limited_{};        // rate-limited tilt target (rad): [pitch, roll]
  HeadInputGate gate_;
  WashoutOutput out_;
};

}  // namespace motioncue
