#pragma once
/// \file
/// The half-car's parameters (thesis 3.5; half_car.hpp runs the model).

#include <cmath>
#include <optional>

#include "motioncue/param_error.hpp"

namespace motioncue {

struct HalfCarParams {
  double sprung_mass = 1350.0;        ///< M_s (kg)
  double unsprung_mass = 40.0;        ///< M_u per wheel (kg), static wheel loads only
  double wheelbase = 2.70;            ///< L (m)
  double cg_to_front_axle = 1.15;     ///< l_f (m); l_r = L − l_f
  double track = 1.55;                ///< D (m)
  double cg_to_left_wheels = 0.775;   ///< d_l (m); d_r = D − d_l
  double cg_height = 0.55;            ///< h (m)
  double front_axle_rate = 64000.0;   ///< K_f (N/m), both front springs
  double rear_axle_rate = 56000.0;    ///< K_r (N/m)
  double left_side_rate = 80000.0;    ///< K_l (N/m), incl. the anti-roll bars' share
  double right_side_rate = 80000.0;   ///< K_rt (N/m)
  double body_mode_frequency = 2.0 * M_PI * 1.5;  ///< rad/s, ride frequency of the body modes
  double body_mode_damping = 0.4;     ///< ζ of the body modes
  double gravity = 9.81;              ///< m/s²

  static std::optional<ParamError> validate(const HalfCarParams& p);
};

}  // namespace motioncue
