#pragma once
/// \file
/// The workspace guard's parameters (workspace_guard.hpp): the stroke it keeps free, how
/// hard it brakes and how fast it tracks.

#include <optional>

#include "motioncue/param_error.hpp"
#include "motioncue/platform_params.hpp"

namespace motioncue {

struct GuardParams {
  double stroke_margin = 0.02;   ///< m kept free at each end of the stroke
  /// Fraction of a_max used for braking towards the stroke ends (the rest is headroom for
  /// tracking while braking).
  double braking_fraction = 0.8;
  double tracking_frequency = 40.0;  ///< rad/s of the correction towards the desired leg state
  double approach_frequency = 10.0;  ///< k (1/s): near a stroke end the leg slows as e^(−k t)

  /// The usable stroke [L_min + margin, L_max − margin] (m): the one definition, used by the
  /// guard and by everything that must know where the guard keeps the legs.
  double usable_stroke_min(const PlatformLimits& lim) const noexcept { return lim.leg_length_min + stroke_margin; }
  double usable_stroke_max(const PlatformLimits& lim) const noexcept { return lim.leg_length_max - stroke_margin; }

  static std::optional<ParamError> validate(const GuardParams& g, const PlatformLimits& lim) {
    const double half = 0.5 * (lim.leg_length_max - lim.leg_length_min);
    if (!(g.stroke_margin >= 0.0 && g.stroke_margin < 0.5 * half))
      return ParamError{"stroke_margin",
                        "is " + detail::fmt(g.stroke_margin) + "; must be in [0, " + detail::fmt(0.5 * half) +
                            ") m (a quarter of the stroke)"};
    if (!(g.braking_fraction > 0.1 && g.braking_fraction <= 1.0))
      return ParamError{"braking_fraction", "is " + detail::fmt(g.braking_fraction) + "; must be in (0.1, 1]"};
    if (!(g.tracking_frequency > 1.0 && g.tracking_frequency < 1000.0))
      return ParamError{"tracking_frequency",
                        "is " + detail::fmt(g.tracking_frequency) + "; must be in (1, 1000) rad/s"};
    if (!(g.approach_frequency > 0.1 && g.approach_frequency < 1000.0))
      return ParamError{"approach_frequency",
                        "is " + detail::fmt(g.approach_frequency) + "; must be in (0.1, 1000) rad/s"};
    return std::nullopt;
  }
};

}  // namespace motioncue
