#include "motioncue/cueing/classical_washout.hpp"

#include <algorithm>
#include <cmath>

#include "motioncue/cueing/euler_rates.hpp"
#include "motioncue/cueing/simulator_cue.hpp"

namespace motioncue {
namespace {

using detail::fmt;

std::optional<ParamError> check_scaling(const ScalingParams& s, const std::string& pre) {
  if (!(s.gain >= 0.0 && s.gain <= 1.0))
    return ParamError{pre + ".gain", "is " + fmt(s.gain) + "; must be in [0, 1]"};
  if (!(s.deadband >= 0.0 && std::isfinite(s.deadband)))
    return ParamError{pre + ".deadband", "is " + fmt(s.deadband) + "; must be >= 0"};
  if (!(s.limit > 0.0 && std::isfinite(s.limit)))
    return ParamError{pre + ".limit", "is " + fmt(s.limit) + "; must be > 0"};
  return std::nullopt;
}

std::optional<ParamError> check_freq(double w, const std::string& key, bool allow_zero = false) {
  if (!(std::isfinite(w) && (allow_zero ? w >= 0.0 : w > 0.0) && w < 1000.0))
    return ParamError{key, "is " + fmt(w) + "; must be " + (allow_zero ? ">= 0" : "> 0") + " and < 1000 rad/s"};
  return std::nullopt;
}

std::optional<ParamError> check_damping(double z, const std::string& key) {
  if (!(z >= 0.05 && z <= 5.0))
    return ParamError{key, "is " + fmt(z) + "; must be in [0.05, 5] (0.7-1 is usual)"};
  return std::nullopt;
}

constexpr const char* kTrans[3] = {"x", "y", "z"};
constexpr const char* kRot[3] = {"roll", "pitch", "yaw"};
constexpr const char* kTilt[2] = {"x", "y"};

// Third-order HP then double integration: G(s) = s / ((s² + 2ζω s + ω²)(s + ω_b)).
// Outputs position (s/D), velocity (s²/D), acceleration (s³/D). With ω_b = 0 the filter is
// second-order: G(s) = 1 / (s² + 2ζω s + ω²) (a pole at 0 would cancel the zero).
ContinuousLti<3, 3> translational_lti(const TranslationalChannelParams& c) {
  const double w = c.hp_frequency, z = c.hp_damping, wb = c.hp_first_order_frequency;
  Eigen::Matrix<double, 3, 1> den;
  Eigen::Matrix<double, 3, 5> num = Eigen::Matrix<double, 3, 5>::Zero();
  if (wb > 0.0) {
    // (s² + a s + b)(s + wb) = s³ + (a + wb) s² + (b + a wb) s + b wb
    const double a = 2 * z * w, b = w * w;
    den << b * wb, b + a * wb, a + wb;
    num(0, 1) = 1.0;  // s
    num(1, 2) = 1.0;  // s²
    num(2, 3) = 1.0;  // s³
  } else {
    // Embed the second-order filter in three states with a fast, unobservable third pole:
    // D(s) = (s² + a s + b)(s + p); numerators multiplied by (s + p) cancel it exactly.
    const double a = 2 * z * w, b = w * w, p = 100.0 * w;
    den << b * p, b + a * p, a + p;
    num(0, 0) = p;   num(0, 1) = 1.0;   // (s + p)
    num(1, 1) = p;   num(1, 2) = 1.0;   // s (s + p)
    num(2, 2) = p;   num(2, 3) = 1.0;   // s² (s + p)
  }
  return phase_variable_lti<3, 3>(den, num);
}

// Rotational HP on the Euler rate, integrated: angle = HP(s)/s · u.
// Order 2: angle s/(s² + 2ζωs + ω²), rate s², acceleration s³ (one input derivative).
// Order 1: angle 1/(s + ω) (embedded in two states with a cancelled pole).
ContinuousLti<2, 3> rotational_lti(const RotationalChannelParams& c) {
  const double w = c.hp_frequency, z = c.hp_damping;
  Eigen::Matrix<double, 2, 1> den;
  Eigen::Matrix<double, 3, 4> num = Eigen::Matrix<double, 3, 4>::Zero();
  if (c.hp_order == 2) {
    den << w * w, 2 * z * w;
    num(0, 1) = 1.0;
    num(1, 2) = 1.0;
    num(2, 3) = 1.0;
  } else {
    const double p = 100.0 * w;  // (s + w)(s + p), numerators × (s + p)
    den << w * p, w + p;
    num(0, 0) = p;  num(0, 1) = 1.0;
    num(1, 1) = p;  num(1, 2) = 1.0;
    num(2, 2) = p;  num(2, 3) = 1.0;
  }
  return phase_variable_lti<2, 3>(den, num);
}

double clampd(double v, double lim) { return std::max(-lim, std::min(lim, v)); }

}  // namespace

std::optional<ParamError> WashoutParams::validate(const WashoutParams& p) {
  for (int k = 0; k < 3; ++k) {
    const std::string pre = std::string("translational.") + kTrans[k];
    const auto& c = p.translational[std::size_t(k)];
    if (auto e = check_scaling(c.scaling, pre)) return e;
    if (auto e = check_freq(c.hp_frequency, pre + ".hp_frequency")) return e;
    if (auto e = check_damping(c.hp_damping, pre + ".hp_damping")) return e;
    if (auto e = check_freq(c.hp_first_order_frequency, pre + ".hp_first_order_frequency", true)) return e;
  }
  for (int k = 0; k < 3; ++k) {
    const std::string pre = std::string("rotational.") + kRot[k];
    const auto& c = p.rotational[std::size_t(k)];
    if (auto e = check_scaling(c.scaling, pre)) return e;
    if (c.hp_order != 1 && c.hp_order != 2)
      return ParamError{pre + ".hp_order", "is " + std::to_string(c.hp_order) + "; must be 1 or 2"};
    if (auto e = check_freq(c.hp_frequency, pre + ".hp_frequency")) return e;
    if (c.hp_order == 2)
      if (auto e = check_damping(c.hp_damping, pre + ".hp_damping")) return e;
  }
  for (int k = 0; k < 2; ++k) {
    const std::string pre = std::string("tilt.") + kTilt[k];
    const auto& c = p.tilt[std::size_t(k)];
    if (!(c.gain >= 0.0 && c.gain <= 1.0)) return ParamError{pre + ".gain", "is " + fmt(c.gain) + "; must be in [0, 1]"};
    if (auto e = check_freq(c.lp_frequency, pre + ".lp_frequency")) return e;
    if (auto e = check_damping(c.lp_damping, pre + ".lp_damping")) return e;
    if (!(c.rate_limit > 0.0 && c.rate_limit <= 1.0))
      return ParamError{pre + ".rate_limit",
                        "is " + fmt(c.rate_limit * 180 / M_PI) + "; must be in (0, 57.3] deg/s (3 is the perception threshold)"};
    if (!(c.max_angle > 0.0 && c.max_angle <= 30.0 * M_PI / 180))
      return ParamError{pre + ".max_angle", "is " + fmt(c.max_angle * 180 / M_PI) + "; must be in (0, 30] deg"};
  }
  if (auto e = check_freq(p.tilt_smoothing_frequency, "tilt.smoothing_frequency")) return e;
  const auto& l = p.input_limits;
  if (!(l.specific_force > 0.0 && std::isfinite(l.specific_force)))
    return ParamError{"input_limits.specific_force", "is " + fmt(l.specific_force) + "; must be > 0"};
  if (!(l.angular_rate > 0.0 && std::isfinite(l.angular_rate)))
    return ParamError{"input_limits.angular_rate", "is " + fmt(l.angular_rate) + "; must be > 0"};
  if (!(l.angular_acceleration > 0.0 && std::isfinite(l.angular_acceleration)))
    return ParamError{"input_limits.angular_acceleration", "is " + fmt(l.angular_acceleration) + "; must be > 0"};
  if (!p.p_PoH_P.allFinite() || p.p_PoH_P.norm() > 5.0)
    return ParamError{"reference.head_in_platform", "must be a finite point within 5 m of the {P} origin"};
  if (!(p.gravity >= 9.7 && p.gravity <= 9.9))
    return ParamError{"reference.gravity",
                      "is " + fmt(p.gravity) + "; must be in [9.7, 9.9] (the Earth's, 9.78 at the equator to 9.83 at the poles)"};
  return std::nullopt;
}

ClassicalWashout::ClassicalWashout(const WashoutParams& p, double dt) : p_(p), dt_(dt), gate_(p.input_limits, p.gravity) {
  if (auto e = WashoutParams::validate(p)) throw ConfigError(*e);
  if (!(dt > 0.0 && dt <= 0.1))
    throw ConfigError(ParamError{"dt", "is " + detail::fmt(dt) + " s; must be in (0, 0.1]"});
  for (int k = 0; k < 3; ++k) {
    hp_trans_[std::size_t(k)] = DiscreteLti<3, 3>(translational_lti(p.translational[std::size_t(k)]), dt);
    hp_rot_[std::size_t(k)] = DiscreteLti<2, 3>(rotational_lti(p.rotational[std::size_t(k)]), dt);
  }
  for (int k = 0; k < 2; ++k) {
    const auto& t = p.tilt[std::size_t(k)];
    lp_tilt_[std::size_t(k)] = DiscreteLti<2, 3>(lowpass2(t.lp_frequency, t.lp_damping), dt);
    smooth_tilt_[std::size_t(k)] = DiscreteLti<2, 3>(lowpass2(p.tilt_smoothing_frequency, 1.0), dt);
  }
  reset();
}

void ClassicalWashout::reset() noexcept {
  for (auto& f : hp_trans_) f.reset(0.0);
  for (auto& f : hp_rot_) f.reset(0.0);
  for (auto& f : lp_tilt_) f.reset(0.0);
  for (auto& f : smooth_tilt_) f.reset(0.0);
  tilt_limited_ = {0.0, 0.0};
  gate_.reset();
  out_ = WashoutOutput{};
}

WashoutStatus ClassicalWashout::step(const HeadMotion& raw, WashoutOutput& out) noexcept {
  HeadMotion in;
  Vector3 f_dev;
  const WashoutStatus status = gate_.check(raw, in, f_dev);
  const Vector3 f_rest(0.0, 0.0, p_.gravity);

  // Scaling and limiting (eq. 3.4, made C¹) of the specific-force deviation and the rates.
  Vector3 f1, w1;
  for (int k = 0; k < 3; ++k) {
    f1(k) = scale_and_limit(f_dev(k), p_.translational[std::size_t(k)].scaling);
    w1(k) = scale_and_limit(in.w_H(k), p_.rotational[std::size_t(k)].scaling);
  }

  // The angular channels first: only T_s needs the previous step's attitude (it closes an
  // algebraic loop through the Euler rates); the translational channel then rotates with
  // this step's attitude.
  const Vector3 rpy_prev = out_.rpy;

  // High-pass angular-rate channel: Euler rates T_s·ω₁, HP, ∫.
  const Vector3 euler_rate_in = body_rate_to_euler_rate(rpy_prev.x(), rpy_prev.y()) * w1;
  Vector3 rpy_hp, rpy_hp_d, rpy_hp_dd;
  for (int k = 0; k < 3; ++k) {
    const auto& y = hp_rot_[std::size_t(k)].step(euler_rate_in(k));
    rpy_hp(k) = y(0);
    rpy_hp_d(k) = y(1);
    rpy_hp_dd(k) = y(2);
  }

  // Low-pass channel and tilt coordination (eqs. 3.6–3.10), rate-limited and smoothed.
  const double g = p_.gravity;
  const double fLx = lp_tilt_[0].step(p_.tilt[0].gain * f1.x())(0);
  const double fLy = lp_tilt_[1].step(p_.tilt[1].gain * f1.y())(0);
  const double sx = std::sin(p_.tilt[0].max_angle), sy = std::sin(p_.tilt[1].max_angle);
  const double pitch_t = -std::asin(clampd(fLx / g, sx));                        // eq. 3.9
  const double roll_t = std::asin(clampd(fLy / (g * std::cos(pitch_t)), sy));    // eq. 3.8, exact for z-y-x
  const std::array<double, 2> target{pitch_t, roll_t};
  out.tilt_rate_limited = false;
  std::array<Vector3, 2> tilt{};  // [angle, rate, acceleration] of pitch (0) and roll (1)
  for (int k = 0; k < 2; ++k) {
    const double max_step = p_.tilt[std::size_t(k)].rate_limit * dt_;
    const double d = target[std::size_t(k)] - tilt_limited_[std::size_t(k)];
    if (std::abs(d) > max_step) out.tilt_rate_limited = true;
    tilt_limited_[std::size_t(k)] += clampd(d, max_step);
    tilt[std::size_t(k)] = smooth_tilt_[std::size_t(k)].step(tilt_limited_[std::size_t(k)]);
  }

  // Attitude = tilt + high-pass angle (Euler angles, z-y-x).
  out.rpy_hp = rpy_hp;
  out.rpy_tilt = Vector3(tilt[1](0), tilt[0](0), 0.0);
  out.rpy = rpy_hp + out.rpy_tilt;
  out.rpy_dot = rpy_hp_d + Vector3(tilt[1](1), tilt[0](1), 0.0);
  out.rpy_ddot = rpy_hp_dd + Vector3(tilt[1](2), tilt[0](2), 0.0);
  out.f_scaled = f1;
  out.w_scaled = w1;

  // High-pass specific-force channel (eq. 3.5): into the inertial frame with this step's
  // simulator attitude, HP, ∫∫.
  PlatformMotion& pm = out.platform;
  const Matrix3 R_IS = rotation_from_rpy(out.rpy);
  Vector3 a_in = R_IS * f1;
  if (p_.translational_frame == TranslationalFrame::ReidNahon) a_in += R_IS * f_rest - f_rest;
  for (int k = 0; k < 3; ++k) {
    const auto& y = hp_trans_[std::size_t(k)].step(a_in(k));
    out.p_head(k) = y(0);
    out.v_head(k) = y(1);
    out.a_head(k) = y(2);
  }

  // From the head point to the {P} origin.
  platform_motion_from_head(out.p_head, out.v_head, out.a_head, R_IS, out.rpy, out.rpy_dot, out.rpy_ddot, p_.p_PoH_P, pm);
  out_ = out;
  return status;
}

}  // namespace motioncue
