#include "motioncue/vehicle/half_car.hpp"

#include <algorithm>
#include <cmath>

namespace motioncue {

using detail::fmt;

std::optional<ParamError> HalfCarParams::validate(const HalfCarParams& p) {
  const auto pos = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!pos(p.sprung_mass)) return ParamError{"sprung_mass", "is " + fmt(p.sprung_mass) + "; must be > 0"};
  if (!(std::isfinite(p.unsprung_mass) && p.unsprung_mass >= 0.0))
    return ParamError{"unsprung_mass", "is " + fmt(p.unsprung_mass) + "; must be >= 0"};
  if (!pos(p.wheelbase)) return ParamError{"wheelbase", "is " + fmt(p.wheelbase) + "; must be > 0"};
  if (!(p.cg_to_front_axle > 0.0 && p.cg_to_front_axle < p.wheelbase))
    return ParamError{"cg_to_front_axle",
                      "is " + fmt(p.cg_to_front_axle) + "; must be in (0, wheelbase_m = " + fmt(p.wheelbase) + ")"};
  if (!pos(p.track)) return ParamError{"track", "is " + fmt(p.track) + "; must be > 0"};
  if (!(p.cg_to_left_wheels > 0.0 && p.cg_to_left_wheels < p.track))
    return ParamError{"cg_to_left_wheels",
                      "is " + fmt(p.cg_to_left_wheels) + "; must be in (0, track_m = " + fmt(p.track) + ")"};
  if (!pos(p.cg_height)) return ParamError{"cg_height", "is " + fmt(p.cg_height) + "; must be > 0"};
  if (!pos(p.front_axle_rate))
    return ParamError{"front_axle_rate", "is " + fmt(p.front_axle_rate) + "; must be > 0"};
  if (!pos(p.rear_axle_rate))
    return ParamError{"rear_axle_rate", "is " + fmt(p.rear_axle_rate) + "; must be > 0"};
  if (!pos(p.left_side_rate))
    return ParamError{"left_side_rate", "is " + fmt(p.left_side_rate) + "; must be > 0"};
  if (!pos(p.right_side_rate))
    return ParamError{"right_side_rate", "is " + fmt(p.right_side_rate) + "; must be > 0"};
  if (!(p.body_mode_frequency > 0.0 && p.body_mode_frequency < 2 * M_PI * 100))
    return ParamError{"body_mode_frequency",
                      "is " + fmt(p.body_mode_frequency / (2 * M_PI)) + "; must be in (0, 100) Hz"};
  if (!(p.body_mode_damping >= 0.05 && p.body_mode_damping <= 5.0))
    return ParamError{"body_mode_damping", "is " + fmt(p.body_mode_damping) + "; must be in [0.05, 5]"};
  return std::nullopt;
}

HalfCar::HalfCar(const HalfCarParams& p, double dt) : p_(p), dt_(dt) {
  if (auto e = HalfCarParams::validate(p)) throw ConfigError(*e);
  for (auto& m : modes_) m = DiscreteLti<2, 3>(lowpass2(p.body_mode_frequency, p.body_mode_damping), dt);
  reset(0.0);
}

HalfCarQuasiStatic HalfCar::quasi_static(double a, double a_y) const noexcept {
  const auto& p = p_;
  const double L = p.wheelbase, lf = p.cg_to_front_axle, lr = L - lf;
  const double D = p.track, dl = p.cg_to_left_wheels, dr = D - dl;
  const double Ms = p.sprung_mass, h = p.cg_height;
  // s_z = c (h + s_z), from 3.16–3.19 and 3.28–3.32.
  double c = Ms * a / (L * L) * (lr / p.front_axle_rate - lf / p.rear_axle_rate) +
             Ms * a_y / (D * D) * (dr / p.left_side_rate - dl / p.right_side_rate);
  c = std::clamp(c, -0.5, 0.5);
  HalfCarQuasiStatic q;
  q.coupling = c;
  q.heave = c * h / (1.0 - c);
  const double lever = h + q.heave;
  const double df = Ms * a * lever / (L * p.front_axle_rate);   // 3.16: front rises
  const double drr = Ms * a * lever / (L * p.rear_axle_rate);   // 3.17: rear squats
  const double dlft = Ms * a_y * lever / (D * p.left_side_rate);   // 3.28: left rises
  const double drt = Ms * a_y * lever / (D * p.right_side_rate);   // 3.29: right sinks
  q.pitch = -(df + drr) / L;    // 3.18
  q.roll = (dlft + drt) / D;    // 3.30
  const double g = p.gravity, Mu = p.unsprung_mass;
  q.wheel_loads = {Mu * g + Ms * g * lr / L - Ms * a * lever / L,   // 3.14
                   Mu * g + Ms * g * lf / L + Ms * a * lever / L,   // 3.15
                   Mu * g + Ms * g * dr / D - Ms * a_y * lever / D,  // 3.26
                   Mu * g + Ms * g * dl / D + Ms * a_y * lever / D};  // 3.27
  return q;
}

void HalfCar::reset(double speed) noexcept {
  const HalfCarQuasiStatic q = quasi_static(0.0, 0.0);
  modes_[0].reset(q.pitch);
  modes_[1].reset(q.roll);
  modes_[2].reset(q.heave);
  a_x_prev_ = r_prev_ = 0.0;
  state_ = VehicleState{};
  state_.speed = std::max(0.0, speed);
  state_.has_angular_acceleration = true;
}

const VehicleState& HalfCar::step(double a_x, double yaw_rate) noexcept {
  if (!std::isfinite(a_x)) a_x = a_x_prev_;
  if (!std::isfinite(yaw_rate)) yaw_rate = r_prev_;
  // Speed: exact for a piecewise-linear acceleration; a vehicle brought to rest stays there.
  double V = state_.speed + 0.5 * dt_ * (a_x_prev_ + a_x);
  if (V <= 0.0) {
    V = 0.0;
    a_x = std::max(a_x, 0.0);
  }
  const double a_y = V * yaw_rate;  // 3.24
  const HalfCarQuasiStatic q = quasi_static(a_x, a_y);
  const auto& pitch = modes_[0].step(q.pitch);
  const auto& roll = modes_[1].step(q.roll);
  const auto& heave = modes_[2].step(q.heave);
  VehicleState& s = state_;
  s.time += dt_;
  s.speed = V;
  s.a_IVo_V = Vector3(a_x, a_y, heave(2));                      // a_z = s̈_z (3.34)
  s.w_IV_V = Vector3(roll(1), pitch(1), yaw_rate);              // 3.35, 3.36
  s.dw_IV_V = Vector3(roll(2), pitch(2), (yaw_rate - r_prev_) / dt_);
  s.has_angular_acceleration = true;
  s.roll = roll(0);
  s.pitch = pitch(0);
  a_x_prev_ = a_x;
  r_prev_ = yaw_rate;
  return s;
}

}  // namespace motioncue
