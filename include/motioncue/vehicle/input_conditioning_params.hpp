#pragma once
/// \file
/// The input conditioning's parameters (input_conditioning.hpp; the engine file's
/// [input_conditioning] table, docs/config.md): what of a real vehicle's signal the platform
/// is asked to render. Defaults chosen for the shipped platform (docs/cueing.md, Input
/// conditioning): a second-order Butterworth low-pass at 15 Hz on every axis (3.4° of phase at
/// 3.98 rad/s), isolated spikes beyond 400 m/s³ and 40 rad/s² held, a 1 s fade-in.

#include <array>
#include <optional>
#include <string>

#include "motioncue/param_error.hpp"

namespace motioncue {

/// One axis's low-pass: order 0 (none), 1 (ωc/(s + ωc)) or 2 (Butterworth,
/// ωc²/(s² + √2 ωc s + ωc²)), cut-off frequency in Hz.
struct InputLowpass {
  int order = 2;
  double cutoff_hz = 15.0;
};

struct InputConditioningParams {
  /// s: after a reset (replay's start, the daemon's ENGAGED) the cue fades in from rest,
  /// f = (0, 0, g), ω = 0, by a quintic smoothstep of this duration (0: no fade).
  double fade_in = 1.0;
  std::array<InputLowpass, 3> specific_force{};  ///< x, y, z (vehicle axes)
  std::array<InputLowpass, 3> angular_rate{};    ///< x, y, z (vehicle axes)
  /// m/s³: a new sample whose specific force departs from the last accepted one by more than
  /// this times the interval since the sample before (per axis) is an isolated spike and is
  /// held at the accepted value (a road's vibration at 100 Hz changes by < 150 m/s³, a hard
  /// braking's onset by < 50 m/s³). 0: no spike rejection.
  double force_spike_rate = 400.0;
  double rate_spike_rate = 40.0;  ///< rad/s² the same for the angular rate (0: none)
  /// s: the longest a sample is held as a spike; a departure lasting longer is a real change
  /// (a step in the recording) and is accepted.
  double spike_hold = 0.05;
  /// s: a recorded drive (replay) whose time stamps leave a longer gap is refused, naming
  /// the line (interpolating across it would invent a motion).
  double max_sample_gap = 0.25;

  /// The tick `dt` (s) bounds the cut-off (below a quarter of the tick rate).
  static std::optional<ParamError> validate(const InputConditioningParams& p, double dt) {
    using detail::fmt;
    if (!(p.fade_in >= 0.0 && p.fade_in <= 60.0))
      return ParamError{"fade_in", "is " + fmt(p.fade_in) + "; must be in [0, 60] s"};
    const double fmax = 0.25 / dt;
    for (const auto* set : {&p.specific_force, &p.angular_rate})
      for (std::size_t k = 0; k < 3; ++k) {
        const std::string which = std::string(set == &p.specific_force ? "force" : "rate");
        const InputLowpass& l = (*set)[k];
        if (l.order < 0 || l.order > 2)
          return ParamError{which + "_lowpass_order", "is " + std::to_string(l.order) + "; must be 0 (none), 1 or 2"};
        if (l.order > 0 && !(l.cutoff_hz > 0.0 && l.cutoff_hz <= fmax))
          return ParamError{which + "_cutoff",
                            "has " + fmt(l.cutoff_hz) + " Hz on axis " + "xyz"[k] + "; must be in (0, " + fmt(fmax) +
                                "] Hz (a quarter of the tick rate)"};
      }
    if (!(p.force_spike_rate >= 0.0 && p.force_spike_rate < 1e9))
      return ParamError{"force_spike_rate", "is " + fmt(p.force_spike_rate) + "; must be >= 0 m/s³ (0: off)"};
    if (!(p.rate_spike_rate >= 0.0 && p.rate_spike_rate < 1e9))
      return ParamError{"rate_spike_rate", "is " + fmt(p.rate_spike_rate) + "; must be >= 0 rad/s² (0: off)"};
    if (!(p.spike_hold > 0.0 && p.spike_hold <= 1.0))
      return ParamError{"spike_hold", "is " + fmt(p.spike_hold) + "; must be in (0, 1] s"};
    if (!(p.max_sample_gap > 0.0 && p.max_sample_gap <= 3600.0))
      return ParamError{"max_sample_gap", "is " + fmt(p.max_sample_gap) + "; must be in (0, 3600] s"};
    return std::nullopt;
  }
};

}  // namespace motioncue
