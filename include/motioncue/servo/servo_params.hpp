#pragma once
/// \file
/// Gains and switches of the per-leg position servo (thesis 4.1, Fig. 4-1, chapter 5):
/// PID on the leg length with anti-windup, a filtered derivative and current saturation,
/// plus the velocity and load (force) feedforward this project adds. SI inside; the
/// config keys carry the units (config/servo/default.toml, docs/config.md).

#include <cmath>
#include <optional>
#include <string>

#include "motioncue/param_error.hpp"

namespace motioncue {

struct ServoParams {
  double kp = 0.0;  ///< A/m, proportional gain on the leg-length error
  double ki = 0.0;  ///< A/(m·s), integral gain
  double kd = 0.0;  ///< A·s/m, derivative gain
  /// s, time constant T_f of the derivative filter kd·s/(1 + T_f·s).
  double derivative_filter_time = 0.0;
  /// A·(L̇_ref + L̈_ref·dt/2) of flow, turned into current through the valve gain.
  bool velocity_feedforward = false;
  /// The inverse-dynamics force F_ID → load pressure P_ref = F_ID/A: the flow to hold and
  /// build it (C_l·P_ref + V_t/(4β)·Ṗ_ref) and the load-dependent valve gain
  /// K·√(P_s − sgn·P_ref) of eq. 4.1 in the feedforward's flow-to-current inversion.
  bool force_feedforward = false;

  /// Checks every value; returns the first violation (key as "<table>.<key>").
  static std::optional<ParamError> validate(const ServoParams& p) {
    using detail::fmt;
    const auto ok = [](double v) { return std::isfinite(v) && v >= 0.0; };
    if (!(std::isfinite(p.kp) && p.kp > 0.0))
      return ParamError{"kp",
                        "is " + fmt(p.kp) + " A/m; must be > 0 (a position servo needs a proportional gain)"};
    if (!ok(p.ki)) return ParamError{"ki", "is " + fmt(p.ki) + " A/(m·s); must be >= 0"};
    if (!ok(p.kd)) return ParamError{"kd", "is " + fmt(p.kd) + " A·s/m; must be >= 0"};
    if (!(std::isfinite(p.derivative_filter_time) && p.derivative_filter_time > 0.0 &&
          p.derivative_filter_time <= 1.0))
      return ParamError{"derivative_filter_time",
                        "is " + fmt(p.derivative_filter_time * 1e3) + " ms; must be in (0, 1000] ms"};
    return std::nullopt;
  }
};

}  // namespace motioncue
