#pragma once
/// \file
/// Parameters of the classical washout (thesis 3.4, after Reid & Nahon), per axis.
/// Units: rad/s for break frequencies, m/s² for specific force, rad/s for angular rates,
/// rad for angles. Loaded from config/cueing/*.toml (config/cueing_config.hpp; keys in
/// docs/config.md). validate() names the offending key.

#include <array>
#include <optional>
#include <string>

#include "motioncue/cueing/scaling.hpp"
#include "motioncue/param_error.hpp"
#include "motioncue/types.hpp"

namespace motioncue {

/// High-pass specific-force channel of one axis (x, y or z of the driver's head).
struct TranslationalChannelParams {
  ScalingParams scaling{0.5, 0.0, 6.0};   ///< on the deviation from the at-rest specific force (m/s²)
  double hp_frequency = 2.5;              ///< ω_n (rad/s) of the second-order part
  double hp_damping = 1.0;                ///< ζ
  /// ω_b (rad/s) of the extra first-order high-pass (third-order filter, Reid & Nahon),
  /// which brings the platform back to neutral after a sustained acceleration. 0 selects
  /// the plain second-order filter (the position then settles away from neutral).
  double hp_first_order_frequency = 0.5;
};

/// High-pass angular-rate channel of one axis (roll, pitch or yaw).
struct RotationalChannelParams {
  ScalingParams scaling{0.6, 0.0, 0.5};  ///< on the angular rate (rad/s)
  int hp_order = 2;                      ///< 1: s/(s+ω) on the rate; 2: s²/(s²+2ζωs+ω²)
  double hp_frequency = 1.0;             ///< rad/s
  double hp_damping = 1.0;               ///< ζ (order 2 only)
};

/// Low-pass (tilt-coordination) channel of one axis: surge → pitch (x), sway → roll (y).
struct TiltChannelParams {
  double gain = 1.0;           ///< on the scaled specific force, in [0, 1]
  double lp_frequency = 3.0;   ///< rad/s
  double lp_damping = 1.0;     ///< ζ
  double rate_limit = 3.0 * M_PI / 180.0;  ///< rad/s; 3°/s, the rotation threshold (thesis 3.3)
  double max_angle = 15.0 * M_PI / 180.0;  ///< rad
};

/// How the scaled specific force enters the inertial frame (docs/cueing.md).
enum class TranslationalFrame {
  /// a_I = R_IS·f₁: the deviation is rotated with the full simulator attitude, gravity's
  /// share in the tilted cabin is left to the tilt channel (default).
  SimulatorAttitude,
  /// a_I = R_IS·(f₁ + f_rest) + g_I, as Reid & Nahon: the tilt's own gravity component
  /// also drives the high-pass translational filters (couples tilt into surge and sway).
  ReidNahon,
};

/// Magnitudes beyond these are clamped before they reach any filter.
struct WashoutInputLimits {
  double specific_force = 30.0;    ///< m/s² per axis, deviation from rest
  double angular_rate = 3.0;       ///< rad/s per axis
  double angular_acceleration = 30.0;  ///< rad/s² per axis
};

struct WashoutParams {
  std::array<TranslationalChannelParams, 3> translational{};  ///< x, y, z
  std::array<RotationalChannelParams, 3> rotational{};        ///< roll, pitch, yaw
  std::array<TiltChannelParams, 2> tilt{};                    ///< x → pitch, y → roll
  /// Critically damped second-order smoothing after the tilt rate limiter (rad/s): makes
  /// the tilt's angular acceleration finite without exceeding the rate limit.
  double tilt_smoothing_frequency = 12.0;
  TranslationalFrame translational_frame = TranslationalFrame::SimulatorAttitude;
  WashoutInputLimits input_limits{};
  /// The reference point on the simulator: the driver's head, in {P} (m).
  Vector3 p_PoH_P = Vector3(0.0, 0.0, 1.0);
  double gravity = 9.81;  ///< m/s²

  /// First violation, with its config key ("translational.x.hp_frequency_radps", …).
  static std::optional<ParamError> validate(const WashoutParams& p);
};

}  // namespace motioncue
