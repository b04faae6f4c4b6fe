#pragma once
/// \file
/// Six per-leg position servos (thesis 4.1, Fig. 4-1; chapter 5): each turns the leg-length
/// error into a valve current with a PID (anti-windup by conditional integration, a
/// first-order filtered derivative, saturation at the rated current i_max of eq. 4.2),
/// plus optional velocity and load (force) feedforward built on the valve's orifice law.
/// Runs once per servo period (1 kHz). Real-time safe: no allocation, no throw.
///
///   e = L_ref − L_measured
///   i = i_ff + kp·e + I + D,  I ← I + ki·e·dt (not while saturated in the same direction),
///   D ← (T_f·D + kd·(e − e_prev))/(T_f + dt)
///   i_ff = Q_ff / (K·√(P_s − sgn(Q_ff)·P_ref))   (inverse of eq. 4.1)
///   Q_ff = [velocity] A·(L̇_ref + L̈_ref·dt/2) + [force] (C_l·P_ref + V_t/(4β)·Ṗ_ref)

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "motioncue/hydraulics/hydraulic_params.hpp"
#include "motioncue/kinematics/inverse_kinematics.hpp"
#include "motioncue/servo/servo_params.hpp"

namespace motioncue {

class LegServo {
 public:
  /// `servo` and `hydraulics` must be valid (their validate()); throws ConfigError naming the
  /// field otherwise. Configuration time.
  LegServo(const ServoParams& servo, const HydraulicParams& hydraulics) : s_(servo), h_(hydraulics) {
    if (auto e = ServoParams::validate(servo)) throw ConfigError(*e);
    if (auto e = HydraulicParams::validate(hydraulics)) throw ConfigError(*e);
    K_ = hydraulics.valve_gain();
    compressibility_ = hydraulics.total_volume / (4.0 * hydraulics.bulk_modulus);
  }

  /// Forgets the integrator, the derivative and the feedforward history; the next error
  /// difference is taken from `measured_length` (m) and `reference_length` (m).
  void reset(const LegVector& reference_length, const LegVector& measured_length) noexcept {
    integral_.setZero();
    derivative_.setZero();
    error_ = reference_length - measured_length;
    have_prev_force_ = false;
    current_.setZero();
    feedforward_.setZero();
    saturated_ = 0;
  }

  /// Valve currents (A, |i| ≤ i_max) for the coming period of length dt (s), from the
  /// reference leg state (m, m/s, m/s²), the measured leg lengths (m), the inverse-dynamics
  /// force at the reference (N; used only with force feedforward) and the supply pressure
  /// (Pa). Non-finite inputs give zero current.
  const LegVector& update(const LegState& reference, const LegVector& measured_length,
                          const LegVector& force_feedforward, double supply_pressure, double dt) noexcept {
    const double imax = h_.valve_rated_current, A = h_.piston_area;
    saturated_ = 0;
    if (!reference.length.allFinite() || !reference.velocity.allFinite() || !reference.acceleration.allFinite() ||
        !measured_length.allFinite() || !force_feedforward.allFinite() || !std::isfinite(supply_pressure) ||
        !(dt > 0.0)) {
      current_.setZero();
      return current_;
    }
    const double Ps = std::max(supply_pressure, 0.0);
    for (Eigen::Index k = 0; k < Eigen::Index(kLegs); ++k) {
      // Feedforward: the flow the reference needs over the coming period, through the valve.
      double Q = 0.0, P_ref = 0.0;
      if (s_.velocity_feedforward) Q += A * (reference.velocity[k] + 0.5 * dt * reference.acceleration[k]);
      if (s_.force_feedforward) {
        P_ref = force_feedforward[k] / A;
        const double P_rate = have_prev_force_ ? (force_feedforward[k] - prev_force_[k]) / (A * dt) : 0.0;
        Q += h_.leakage * (P_ref + 0.5 * dt * P_rate) + compressibility_ * P_rate;
      }
      double ff = 0.0;
      if (Q != 0.0) {
        // Pressure drop across the valve; kept above 5 % of P_s so that the inversion stays
        // bounded where the valve cannot deliver the flow anyway (the current saturates).
        const double dp = std::max(Ps - std::copysign(1.0, Q) * P_ref, 0.05 * Ps);
        ff = dp > 0.0 ? Q / (K_ * std::sqrt(dp)) : 0.0;
      }
      feedforward_[k] = ff;
      // PID.
      const double e = reference.length[k] - measured_length[k];
      derivative_[k] = (s_.derivative_filter_time * derivative_[k] + s_.kd * (e - error_[k])) /
                       (s_.derivative_filter_time + dt);
      error_[k] = e;
      const double base = ff + s_.kp * e + derivative_[k];
      const double I_new = std::clamp(integral_[k] + s_.ki * e * dt, -imax, imax);
      const double u_try = base + I_new;
      // Conditional integration: no integration that drives the output further into saturation.
      if (!(std::abs(u_try) > imax && (I_new - integral_[k]) * u_try > 0.0)) integral_[k] = I_new;
      const double u = base + integral_[k];
      if (std::abs(u) > imax) saturated_ |= std::uint8_t(1u << k);
      current_[k] = std::clamp(u, -imax, imax);
    }
    prev_force_ = force_feedforward;
    have_prev_force_ = true;
    return current_;
  }

  const LegVector& current() const noexcept { return current_; }          ///< A, last output
  const LegVector& feedforward() const noexcept { return feedforward_; }  ///< A, its feedforward part
  const LegVector& integral() const noexcept { return integral_; }        ///< A, integrator state
  const LegVector& error() const noexcept { return error_; }              ///< m, last length error
  /// Bit i set when leg i + 1's output was clipped at ±i_max in the last update.
  std::uint8_t saturated() const noexcept { return saturated_; }
  const ServoParams& params() const noexcept { return s_; }

 private:
  ServoParams s_;
  HydraulicParams h_;
  double K_ = 0.0, compressibility_ = 0.0;
  LegVector integral_ = LegVector::Zero(), derivative_ = LegVector::Zero(), error_ = LegVector::Zero();
  LegVector current_ = LegVector::Zero(), feedforward_ = LegVector::Zero(), prev_force_ = LegVector::Zero();
  bool have_prev_force_ = false;
  std::uint8_t saturated_ = 0;
};

}  // namespace motioncue
