#pragma once
/// \file
/// The quintic smoothstep S(u) = 10u³ − 15u⁴ + 6u⁵ (u ∈ [0, 1]; 0 before, 1 after): the
/// minimum-jerk rest-to-rest profile, C² and with zero rate and acceleration at both ends.
/// Used wherever something must start or stop without a jerk: the daemon's engage and park
/// ramps, the OMCT's fade-in, the scripted profiles' rounded steps, the lane change's path.
/// Real-time safe.

namespace motioncue {

struct SmoothstepPoint {
  double value = 0.0;         ///< S(t/T)
  double rate = 0.0;          ///< dS/dt (1/s)
  double acceleration = 0.0;  ///< d²S/dt² (1/s²)
};

/// S at time t of a smoothstep of duration T > 0 that starts at t = 0.
inline SmoothstepPoint quintic_smoothstep(double t, double T) noexcept {
  const double u = t / T;
  if (u <= 0.0) return {0.0, 0.0, 0.0};
  if (u >= 1.0) return {1.0, 0.0, 0.0};
  return {u * u * u * (10.0 + u * (-15.0 + 6.0 * u)), 30.0 * u * u * (1.0 - u) * (1.0 - u) / T,
          60.0 * u * (1.0 - u) * (1.0 - 2.0 * u) / (T * T)};
}

}  // namespace motioncue
