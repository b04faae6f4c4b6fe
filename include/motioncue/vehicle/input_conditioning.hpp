#pragma once
/// \file
/// Input conditioning: what of a real vehicle's signal reaches the cueing. Between the vehicle
/// sample (at the CG, vehicle axes) and the head motion, per tick:
///  1. the specific force f = a − g_V(roll, pitch) and the angular rate ω of the sample;
///  2. isolated spikes rejected: on a new sample (a new time stamp), an axis departing from
///     its last accepted value by more than the spike rate times the interval since the
///     sample before is held at the accepted value, for at most spike_hold (a departure that
///     lasts longer is a real change and is accepted);
///  3. a low-pass per axis (order 0, 1 or 2, exact first-order-hold discretisation as the
///     washout's filters); the angular acceleration is the exact derivative of the filtered
///     rate (the lever arm to the head then sees no differentiated noise);
///  4. a fade from rest f = (0, 0, g), ω = 0 (never f = 0: a 1 g drop): the gain is the fade-
///     in after a reset (a quintic smoothstep over fade_in) times the caller's cue gain (the
///     daemon's fades on lost input and sender restarts): f = f_rest + G (f_c − f_rest),
///     ω = G ω_c, ω̇ = G ω̇_c + Ġ ω_c, roll and pitch scaled by G.
/// The result is a VehicleState again (a = f + g_V at the faded attitude). Order 0 on every
/// axis, no spike rates and no fade pass a sample through (to rounding).
/// A non-finite sample passes unchanged (the cueing rejects it and holds its last good one);
/// the filters never see it. Construction allocates nothing either; step() is real-time
/// safe: no allocation, no throw.

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>

#include "motioncue/cueing/lti_filter.hpp"
#include "motioncue/smoothstep.hpp"
#include "motioncue/vehicle/input_conditioning_params.hpp"
#include "motioncue/vehicle/specific_force.hpp"

namespace motioncue {

/// One axis's low-pass of order 0, 1 or 2 with outputs value and rate (its derivative).
class InputAxisFilter {
 public:
  InputAxisFilter() = default;
  InputAxisFilter(const InputLowpass& p, double dt) : order_(p.order) {
    const double w = 2.0 * M_PI * p.cutoff_hz;
    if (order_ == 1) {
      Eigen::Matrix<double, 1, 1> den;
      den << w;
      Eigen::Matrix<double, 2, 3> num = Eigen::Matrix<double, 2, 3>::Zero();
      num(0, 0) = w;  // value: w/(s + w)
      num(1, 1) = w;  // rate:  w s/(s + w)
      first_ = DiscreteLti<1, 2>(phase_variable_lti<1, 2>(den, num), dt);
    } else if (order_ == 2) {
      const ContinuousLti<2, 3> c3 = lowpass2(w, M_SQRT1_2);  // value, rate, acceleration
      ContinuousLti<2, 2> c;
      c.A = c3.A, c.B = c3.B, c.C = c3.C.topRows<2>(), c.D = c3.D.head<2>(), c.E = c3.E.head<2>();
      second_ = DiscreteLti<2, 2>(c, dt);
    }
  }

  int order() const noexcept { return order_; }
  void reset(double u) noexcept {
    if (order_ == 1) first_.reset(u);
    if (order_ == 2) second_.reset(u);
    value_ = u;
    rate_ = 0.0;
  }
  /// One tick to input u; `raw_rate` is the derivative used when the order is 0.
  void step(double u, double raw_rate) noexcept {
    if (order_ == 1) {
      const auto& y = first_.step(u);
      value_ = y(0), rate_ = y(1);
    } else if (order_ == 2) {
      const auto& y = second_.step(u);
      value_ = y(0), rate_ = y(1);
    } else {
      value_ = u, rate_ = raw_rate;
    }
  }
  double value() const noexcept { return value_; }
  double rate() const noexcept { return rate_; }
  /// The discrete filter's exact response at ω (rad/s) (1 for order 0).
  std::complex<double> response(double omega) const {
    if (order_ == 1) return first_.response(0, omega);
    if (order_ == 2) return second_.response(0, omega);
    return 1.0;
  }

 private:
  int order_ = 0;
  DiscreteLti<1, 2> first_;
  DiscreteLti<2, 2> second_;
  double value_ = 0.0, rate_ = 0.0;
};

/// Holds an axis at its last accepted value while new samples depart from it by more than
/// `rate` (units/s) times the interval since the sample before (an isolated spike), for at
/// most `hold` s since the accepted sample: a departure that lasts longer is a real change and
/// is accepted (the low-pass then smooths it).
class SpikeGate {
 public:
  SpikeGate() = default;
  SpikeGate(double rate, double hold) : rate_(rate), hold_(hold) {}
  void reset() noexcept { have_ = holding_ = false; }
  /// `fresh`: `time` is a new sample's time stamp. Returns the value to use; sets `spike`
  /// when a new sample is held.
  double step(double x, double time, bool fresh, bool& spike) noexcept {
    if (rate_ <= 0.0) return x;
    if (!fresh) {  // the same sample again (a held input; the daemon's between arrivals)
      if (!holding_) accepted_ = x;
      return holding_ ? accepted_ : x;
    }
    const double interval = time - last_time_;
    last_time_ = time;
    // The first sample, a clock that stepped back or a gap of more than a second: a new
    // reference (the fade and the low-pass smooth whatever step this is).
    const bool accept = !have_ || !(interval > 0.0) || interval > 1.0 ||
                        std::abs(x - accepted_) <= rate_ * interval || time - accepted_time_ >= hold_;
    if (accept) {
      accepted_ = x;
      accepted_time_ = time;
      have_ = true;
      holding_ = false;
      return x;
    }
    holding_ = true;
    spike = true;
    return accepted_;
  }

 private:
  double rate_ = 0.0, hold_ = 0.05, accepted_ = 0.0, accepted_time_ = 0.0, last_time_ = 0.0;
  bool have_ = false, holding_ = false;
};

class InputConditioning {
 public:
  InputConditioning(const InputConditioningParams& p, double dt, double gravity) : p_(p), dt_(dt), g_(gravity) {
    for (int k = 0; k < 3; ++k) {
      force_[k] = InputAxisFilter(p.specific_force[std::size_t(k)], dt);
      rate_[k] = InputAxisFilter(p.angular_rate[std::size_t(k)], dt);
      force_gate_[k] = SpikeGate(p.force_spike_rate, p.spike_hold);
      rate_gate_[k] = SpikeGate(p.rate_spike_rate, p.spike_hold);
    }
    reset();
  }

  /// At rest, the fade-in from its start.
  void reset() noexcept {
    for (int k = 0; k < 3; ++k) {
      force_[k].reset(k == 2 ? g_ : 0.0);
      rate_[k].reset(0.0);
      force_gate_[k].reset();
      rate_gate_[k].reset();
    }
    have_time_ = false;
    elapsed_ = 0.0;
    last_gain_ = -1.0;  // none yet: the first tick's gain has no rate
    spike_ = false;
    spikes_ = 0;
    out_ = VehicleState{};
    out_.a_IVo_V.setZero();
  }

  /// One tick: the raw sample `v` (its dw_IV_V: given or estimated, used by order-0 axes)
  /// and the caller's cue gain ∈ [0, 1]. Returns the sample the cueing is to use.
  const VehicleState& step(const VehicleState& v, double cue_gain = 1.0) noexcept {
    spike_ = false;
    if (!v.finite()) {
      out_ = v;
      return out_;
    }
    const bool fresh = !have_time_ || v.time != last_time_;
    last_time_ = v.time;
    have_time_ = true;
    const Vector3 f = specific_force_from_acceleration(v.a_IVo_V, v.roll, v.pitch, g_);
    for (int k = 0; k < 3; ++k) {
      const double fk = force_gate_[k].step(std::clamp(f[k], -kBound, kBound), v.time, fresh, spike_);
      const double wk = rate_gate_[k].step(std::clamp(v.w_IV_V[k], -kBound, kBound), v.time, fresh, spike_);
      force_[k].step(fk, 0.0);
      rate_[k].step(wk, v.dw_IV_V[k]);
    }
    if (spike_) ++spikes_;
    // The gain: fade-in × the caller's, its rate over this tick.
    elapsed_ = std::min(elapsed_ + dt_, p_.fade_in + dt_);
    const double fade = p_.fade_in > 0.0 ? quintic_smoothstep(elapsed_, p_.fade_in).value : 1.0;
    const double G = fade * std::clamp(cue_gain, 0.0, 1.0);
    const double dG = last_gain_ < 0.0 ? 0.0 : (G - last_gain_) / dt_;
    last_gain_ = G;
    const Vector3 f_rest(0.0, 0.0, g_);
    Vector3 fc, wc, dwc;
    for (int k = 0; k < 3; ++k) fc[k] = force_[k].value(), wc[k] = rate_[k].value(), dwc[k] = rate_[k].rate();
    out_ = v;
    out_.roll = G * v.roll;
    out_.pitch = G * v.pitch;
    out_.w_IV_V = G * wc;
    out_.dw_IV_V = G * dwc + dG * wc;
    out_.has_angular_acceleration = true;
    out_.a_IVo_V = acceleration_from_specific_force(f_rest + G * (fc - f_rest), out_.roll, out_.pitch, g_);
    return out_;
  }

  const VehicleState& output() const noexcept { return out_; }
  bool spike_this_tick() const noexcept { return spike_; }
  long spikes() const noexcept { return spikes_; }   ///< ticks with a new sample held on some axis
  double gain() const noexcept { return std::max(last_gain_, 0.0); }
  const InputConditioningParams& params() const noexcept { return p_; }
  /// Exact discrete responses of the low-passes, axis k (vehicle axes), at ω (rad/s).
  std::complex<double> force_response(int k, double omega) const { return force_[k].response(omega); }
  std::complex<double> rate_response(int k, double omega) const { return rate_[k].response(omega); }

 private:
  static constexpr double kBound = 1e4;  // the filters' input, per axis (m/s², rad/s): finite arithmetic
  InputConditioningParams p_;
  double dt_, g_;
  std::array<InputAxisFilter, 3> force_, rate_;
  std::array<SpikeGate, 3> force_gate_, rate_gate_;
  bool have_time_ = false, spike_ = false;
  double last_time_ = 0.0, elapsed_ = 0.0, last_gain_ = 0.0;
  long spikes_ = 0;
  VehicleState out_;
};

}  // namespace motioncue
