#pragma once
/// \file
/// Parameters of the model-predictive cueing (mpc_cueing.hpp; docs/cueing.md, "MPC"). Units:
/// s, m, rad; weights are dimensionless multipliers of normalised terms (a perception error
/// is measured in multiples of its threshold, a leg excursion in multiples of a quarter
/// metre). Loaded from a cueing file with an [mpc] table (config/cueing/mpc.toml,
/// config/cueing_config.hpp). validate() names the offending field.

#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "motioncue/param_error.hpp"
#include "motioncue/types.hpp"

namespace motioncue {

/// How the MPC predicts the vehicle over its horizon.
enum class MpcPrediction {
  Hold,     ///< the current sample, constant
  Decay,    ///< the current sample fading as e^(−t/τ)
  Preview,  ///< the recorded future (offline only: the caller provides it)
};

struct MpcParams {
  double step = 0.01;  ///< s, the MPC's step Ts (a whole number of engine ticks)
  /// Move blocking: the jerk is held over each block, whose lengths (steps) add up to the
  /// horizon. The default: 16 blocks, 200 steps = 2 s.
  std::vector<int> blocks{1, 1, 1, 1, 1, 2, 2, 3, 4, 6, 8, 12, 16, 32, 50, 60};
  MpcPrediction prediction = MpcPrediction::Decay;
  double decay_time = 1.0;  ///< s, τ of MpcPrediction::Decay
  /// Trend of the held sample (Hold and Decay; never with Preview), per axis f_x, f_y, f_z, ω_x,
  /// ω_y, ω_z (s; 0: none): the prediction adds the sample's rate of change r, extrapolated
  /// and levelling off, so that u(t) = w(t)·(u₀ + r·T·(1 − e^(−t/T))) with w the hold or the
  /// decay. r is the step-to-step difference of the sample through two first-order low-passes
  /// of `trend_filter_time` each (a derivative of a noisy sample is noisier still).
  std::array<double, 6> trend_time{0, 0, 0, 0, 0, 0};
  double trend_filter_time = 0.1;  ///< s, τ of each of the trend's two low-passes

  // ---- cost -----------------------------------------------------------------------------
  /// Weights of the perceived error per axis: f_x, f_y, f_z, ω_x, ω_y, ω_z (each divided by
  /// its perception threshold, as the error index does).
  std::array<double, 6> perception_weight{1, 1, 1, 1, 1, 1};
  double neutral_position_weight = 0.05;  ///< on the legs' excursion from neutral, per 0.25 m
  double neutral_velocity_weight = 0.05;  ///< on the legs' rates, per 0.5 m/s
  double acceleration_weight = 0.0;       ///< on the head's acceleration and angular acceleration
  /// On the jerk (m/s³ for x, y, z; rad/s³ for roll, pitch, yaw).
  std::array<double, 6> jerk_weight{1e-4, 1e-4, 1e-4, 1e-3, 1e-3, 1e-3};
  double terminal_position_weight = 1.0;  ///< the legs' excursion at the horizon's end
  double terminal_velocity_weight = 10.0; ///< the legs' rates at the horizon's end
  /// Dead-zone ("false cue") weights per axis f_x, f_y, f_z, ω_x, ω_y, ω_z (0: off). Where
  /// on: at the end of every block from the second step on, what the driver perceives on the
  /// simulator may go beyond `false_cue_margin` × the axis's threshold only on the side of
  /// the vehicle's predicted perception (the error index's false-cue test, perception_error
  /// .hpp); beyond that band a soft row's slack costs this weight × (excess / threshold)²
  /// per step of the block, on the scale of the perception weight (1e4: nearly a constraint).
  std::array<double, 6> false_cue_weight{0, 0, 0, 0, 0, 0};
  double false_cue_margin = 0.9;  ///< the band's half width, in multiples of each threshold
  /// Weights of an excess beyond the perceived angular-rate caps (`perceived_rate_error_max`)
  /// about x, y, z, as the false-cue weights: weight × (excess / threshold)² per step; 0: that
  /// cap is as hard as the plan's other limits (a cap that cannot be kept then competes with
  /// the stroke's rows).
  std::array<double, 3> perceived_rate_error_weight{0, 0, 0};

  // ---- constraints ------------------------------------------------------------------------
  /// The plan keeps every leg this far inside the guard's usable stroke (m), its speed and
  /// acceleration below these (m/s, m/s²: a little under the platform's, so that the guard
  /// behind it never acts), and below the approach line L̇ ≤ κ·d towards a stroke end.
  double stroke_margin = 0.004;
  double leg_velocity_max = 0.47;
  double leg_acceleration_max = 9.0;
  double approach_rate = 7.0;             ///< κ, 1/s (below the guard's approach curve)
  /// Fraction of each leg's stroke on either side of neutral the plan may use (≤ 1).
  double stroke_use_max = 0.72;
  /// The lateral stroke budget (0: none): the part of each leg's excursion that the head's
  /// sway and roll cause (linearised through the leg Jacobian, Σ ∂L/∂q_c·q_c over c = y,
  /// roll) stays within this fraction of the leg's stroke on either side of neutral, at the
  /// same knots as the stroke rows. It keeps the rest of the stroke for surge, pitch, heave and
  /// yaw: a lane change then uses about what the washout uses (docs/cueing.md).
  double lateral_stroke_use_max = 0.0;
  /// Roll and pitch rate limits of the plan (rad/s): perception thresholds for tilt.
  double roll_rate_max = 3.5 * M_PI / 180.0;
  double pitch_rate_max = 7.0 * M_PI / 180.0;
  /// Caps on the perceived angular-rate error about x, y, z (rad/s; 0: none): at the end of
  /// every block from the second step on, what the driver perceives on the simulator (the
  /// canal model along the plan) stays within this of the vehicle's predicted perception.
  /// This bounds the error the evaluation's guardrail measures (peak perceived angular-rate
  /// error) where the tilt rates above bound only its cause.
  std::array<double, 3> perceived_rate_error_max{0, 0, 0};

  // ---- execution --------------------------------------------------------------------------
  /// Iteration cap of one QP solve; a solve that reaches it has failed.
  int max_iterations = 1000;

  bool has_trend() const noexcept {
    if (prediction == MpcPrediction::Preview) return false;
    for (double t : trend_time)
      if (t > 0.0) return true;
    return false;
  }
  /// The trend's reach at step k of the horizon on `axis`, T·(1 − e^(−k·step/T)) (s; 0
  /// without a trend there): the predicted input is w_k·(u₀ + r·trend_gain).
  double trend_gain(int axis, int k) const noexcept {
    const double T = trend_time[std::size_t(axis)];
    return has_trend() && T > 0.0 ? T * -std::expm1(-k * step / T) : 0.0;
  }

  /// The gain of each of the trend's two low-passes per MPC step, 1 − e^(−step/τ_f).
  double trend_filter_gain() const noexcept { return -std::expm1(-step / trend_filter_time); }

  int horizon_steps() const noexcept {
    int n = 0;
    for (int b : blocks) n += b;
    return n;
  }

  static std::optional<ParamError> validate(const MpcParams& p, double dt) {
    using detail::fmt;
    const double ticks = p.step / dt;
    if (!(p.step > 0.0 && p.step <= 0.1 && std::abs(ticks - std::round(ticks)) < 1e-9 && ticks >= 1.0))
      return ParamError{"step", "is " + fmt(p.step) + " s; must be a whole number of engine ticks (" + fmt(dt) +
                                    " s), at most 0.1 s"};
    if (p.blocks.empty() || p.blocks.size() > 64)
      return ParamError{"blocks", "has " + std::to_string(p.blocks.size()) + " blocks; must have 1 to 64"};
    for (int b : p.blocks)
      if (b < 1 || b > 1000) return ParamError{"blocks", "has a block of " + std::to_string(b) + " steps; each must be 1 to 1000"};
    const double horizon = p.horizon_steps() * p.step;
    if (!(horizon >= 0.2 && horizon <= 10.0))
      return ParamError{"blocks", "span " + fmt(horizon) + " s; the horizon must be 0.2 to 10 s"};
    if (!(p.decay_time > 0.0 && p.decay_time <= 100.0))
      return ParamError{"decay_time", "is " + fmt(p.decay_time) + " s; must be in (0, 100]"};
    for (double t : p.trend_time)
      if (!(t == 0.0 || (t >= 0.01 && t <= 10.0)))
        return ParamError{"trend_time", "has " + fmt(t) + " s; each must be 0 (no trend) or in [0.01, 10]"};
    if (!(p.trend_filter_time >= p.step && p.trend_filter_time <= 5.0))
      return ParamError{"trend_filter_time", "is " + fmt(p.trend_filter_time) + " s; must be at least the MPC's step (" +
                                                fmt(p.step) + " s) and at most 5 s"};
    for (int k = 0; k < 6; ++k) {
      if (!(p.perception_weight[std::size_t(k)] >= 0.0 && p.perception_weight[std::size_t(k)] <= 1e3))
        return ParamError{"perception_weight", "has " + fmt(p.perception_weight[std::size_t(k)]) + "; each must be in [0, 1000]"};
      if (!(p.false_cue_weight[std::size_t(k)] >= 0.0 && p.false_cue_weight[std::size_t(k)] <= 1e6))
        return ParamError{"false_cue_weight", "has " + fmt(p.false_cue_weight[std::size_t(k)]) + "; each must be in [0, 1e6]"};
      if (!(p.jerk_weight[std::size_t(k)] > 0.0 && p.jerk_weight[std::size_t(k)] <= 1e3))
        return ParamError{"jerk_weight", "has " + fmt(p.jerk_weight[std::size_t(k)]) +
                                             "; each must be in (0, 1000] (a zero jerk weight leaves the QP without a unique solution)"};
    }
    double perception = 0.0;
    for (double w : p.perception_weight) perception += w;
    if (!(perception > 0.0)) return ParamError{"perception_weight", "are all 0: the MPC would have nothing to cue"};
    for (const auto& [name, v] : {std::pair<const char*, double>{"neutral_position_weight", p.neutral_position_weight},
                                  {"neutral_velocity_weight", p.neutral_velocity_weight},
                                  {"acceleration_weight", p.acceleration_weight},
                                  {"terminal_position_weight", p.terminal_position_weight},
                                  {"terminal_velocity_weight", p.terminal_velocity_weight}})
      if (!(v >= 0.0 && v <= 1e4)) return ParamError{name, "is " + fmt(v) + "; must be in [0, 10000]"};
    if (!(p.neutral_position_weight + p.terminal_position_weight > 0.0))
      return ParamError{"neutral_position_weight", "and terminal_position_weight are both 0: nothing returns the platform to neutral"};
    for (double w : p.perceived_rate_error_weight)
      if (!(w >= 0.0 && w <= 1e6)) return ParamError{"perceived_rate_error_weight", "has " + fmt(w) + "; each must be in [0, 1e6]"};
    if (!(p.false_cue_margin >= 0.1 && p.false_cue_margin <= 1.0))
      return ParamError{"false_cue_margin", "is " + fmt(p.false_cue_margin) + " thresholds; must be in [0.1, 1]"};
    if (!(p.stroke_margin >= 0.0 && p.stroke_margin <= 0.05))
      return ParamError{"stroke_margin", "is " + fmt(p.stroke_margin) + " m; must be in [0, 0.05]"};
    if (!(p.leg_velocity_max > 0.0 && std::isfinite(p.leg_velocity_max)))
      return ParamError{"leg_velocity_max", "is " + fmt(p.leg_velocity_max) + " m/s; must be > 0"};
    if (!(p.leg_acceleration_max > 0.0 && std::isfinite(p.leg_acceleration_max)))
      return ParamError{"leg_acceleration_max", "is " + fmt(p.leg_acceleration_max) + " m/s²; must be > 0"};
    if (!(p.approach_rate > 0.0 && p.approach_rate <= 100.0))
      return ParamError{"approach_rate", "is " + fmt(p.approach_rate) + " 1/s; must be in (0, 100]"};
    if (!(p.stroke_use_max > 0.05 && p.stroke_use_max <= 1.0))
      return ParamError{"stroke_use_max", "is " + fmt(p.stroke_use_max) + "; must be in (0.05, 1]"};
    if (!(p.lateral_stroke_use_max == 0.0 || (p.lateral_stroke_use_max >= 0.02 && p.lateral_stroke_use_max <= p.stroke_use_max)))
      return ParamError{"lateral_stroke_use_max", "is " + fmt(p.lateral_stroke_use_max) +
                                                      "; must be 0 (no budget) or in [0.02, stroke_use_max = " + fmt(p.stroke_use_max) + "]"};
    if (!(p.roll_rate_max > 0.0 && p.roll_rate_max <= 1.0))
      return ParamError{"roll_rate_max", "is " + fmt(p.roll_rate_max * 180 / M_PI) + " deg/s; must be in (0, 57.3]"};
    if (!(p.pitch_rate_max > 0.0 && p.pitch_rate_max <= 1.0))
      return ParamError{"pitch_rate_max", "is " + fmt(p.pitch_rate_max * 180 / M_PI) + " deg/s; must be in (0, 57.3]"};
    for (int k = 0; k < 3; ++k)
      if (!(p.perceived_rate_error_max[std::size_t(k)] == 0.0 ||
            (p.perceived_rate_error_max[std::size_t(k)] >= 0.5 * M_PI / 180.0 && p.perceived_rate_error_max[std::size_t(k)] <= 1.0)))
        return ParamError{"perceived_rate_error_max", "has " + fmt(p.perceived_rate_error_max[std::size_t(k)] * 180 / M_PI) +
                                                          " deg/s; each must be 0 (no cap) or in [0.5, 57.3]"};
    if (!(p.max_iterations >= 10 && p.max_iterations <= 100000))
      return ParamError{"max_iterations", "is " + std::to_string(p.max_iterations) + "; must be in [10, 100000]"};
    return std::nullopt;
  }
};

}  // namespace motioncue
