#pragma once
/// \file
/// Hydraulic capacity check of a run (thesis 4.3: the motion must stay within what the
/// hydraulic system can deliver). Fed once per servo period with the plant's mean load
/// flows and load pressures; reports peak and mean flow per actuator and in total, peak
/// hydraulic power, peak load pressure against the supply, force and current saturation,
/// and every period whose demand exceeds the pump's flow or power rating.
///
/// Flows: with a critically centred four-way valve and a symmetric cylinder the supply
/// port carries |Q_L| (eq. 4.1), so the pump must deliver Σ|Q_L| at P_s; the supply power
/// is P_s·Σ|Q_L|, the power reaching the cylinders Σ|P_L·Q_L|.
/// Real-time safe: record() does not allocate or throw.

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "motioncue/hydraulics/hydraulic_params.hpp"

namespace motioncue {

struct CapacityReport {
  long periods = 0;
  double duration = 0.0;                         ///< s
  LegVector peak_flow = LegVector::Zero();       ///< m³/s, max |Q_L| per actuator
  LegVector mean_flow = LegVector::Zero();       ///< m³/s, time-mean |Q_L| per actuator
  double peak_total_flow = 0.0;                  ///< m³/s, max Σ|Q_L| (pump + accumulator)
  double mean_total_flow = 0.0;                  ///< m³/s, time-mean Σ|Q_L| (what the pump must sustain)
  double peak_supply_power = 0.0;                ///< W, max P_s·Σ|Q_L|
  double mean_supply_power = 0.0;                ///< W
  double peak_load_power = 0.0;                  ///< W, max Σ|P_L·Q_L| (into the cylinders)
  LegVector peak_load_pressure = LegVector::Zero();  ///< Pa, max |P_L| per actuator
  /// max |P_L|/P_s over the run and legs: the fraction of the stall force A·P_s used.
  double peak_pressure_ratio = 0.0;
  /// Periods with |P_L| ≥ force_saturation_ratio·P_s on some leg (force saturation).
  long force_saturated_periods = 0;
  /// Periods with a clipped valve current on some leg (current saturation).
  long current_saturated_periods = 0;
  long flow_exceeded_periods = 0;   ///< Σ|Q_L| > pump_flow_max
  long power_exceeded_periods = 0;  ///< P_s·Σ|Q_L| > pump_power_max
  long first_flow_exceeded = -1;    ///< period index, −1 if none
  long first_power_exceeded = -1;   ///< period index, −1 if none
  /// True when no period exceeded the pump ratings and no force saturation occurred.
  bool within_capacity() const noexcept {
    return flow_exceeded_periods == 0 && power_exceeded_periods == 0 && force_saturated_periods == 0;
  }
};

class CapacityMonitor {
 public:
  struct Settings {
    /// |P_L|/P_s at or above which a leg counts as force-saturated: at 0.9 the valve's
    /// flow capacity in the driving direction is down to √0.1 ≈ 32 % of no-load.
    double force_saturation_ratio = 0.9;
  };

  explicit CapacityMonitor(const HydraulicParams& p) : CapacityMonitor(p, Settings{}) {}
  CapacityMonitor(const HydraulicParams& p, const Settings& s) : p_(p), s_(s) {}

  void reset() noexcept { r_ = CapacityReport{}; sum_flow_.setZero(); sum_total_ = sum_power_ = 0.0; }

  /// One period of length dt (s): mean load flows (m³/s), load pressures (Pa), supply
  /// pressure (Pa) and the bits of the legs whose current was clipped. Returns true when
  /// this period's total flow or supply power exceeded the pump's rating.
  bool record(const LegVector& load_flow, const LegVector& load_pressure, double supply_pressure,
              std::uint8_t current_saturated, double dt) noexcept {
    const LegVector q = load_flow.cwiseAbs();
    const double total = q.sum();
    const double Ps = std::max(supply_pressure, 0.0);
    r_.peak_flow = r_.peak_flow.cwiseMax(q);
    r_.peak_total_flow = std::max(r_.peak_total_flow, total);
    r_.peak_supply_power = std::max(r_.peak_supply_power, Ps * total);
    r_.peak_load_power = std::max(r_.peak_load_power, load_pressure.cwiseProduct(load_flow).cwiseAbs().sum());
    r_.peak_load_pressure = r_.peak_load_pressure.cwiseMax(load_pressure.cwiseAbs());
    const double ratio = Ps > 0.0 ? load_pressure.cwiseAbs().maxCoeff() / Ps : INFINITY;
    r_.peak_pressure_ratio = std::max(r_.peak_pressure_ratio, ratio);
    if (ratio >= s_.force_saturation_ratio) ++r_.force_saturated_periods;
    if (current_saturated) ++r_.current_saturated_periods;
    const bool exceeded = total > p_.pump_flow_max || Ps * total > p_.pump_power_max;
    if (total > p_.pump_flow_max) {
      if (r_.first_flow_exceeded < 0) r_.first_flow_exceeded = r_.periods;
      ++r_.flow_exceeded_periods;
    }
    if (Ps * total > p_.pump_power_max) {
      if (r_.first_power_exceeded < 0) r_.first_power_exceeded = r_.periods;
      ++r_.power_exceeded_periods;
    }
    sum_flow_ += q * dt;
    sum_total_ += total * dt;
    sum_power_ += Ps * total * dt;
    ++r_.periods;
    r_.duration += dt;
    if (r_.duration > 0.0) {
      r_.mean_flow = sum_flow_ / r_.duration;
      r_.mean_total_flow = sum_total_ / r_.duration;
      r_.mean_supply_power = sum_power_ / r_.duration;
    }
    return exceeded;
  }

  const CapacityReport& report() const noexcept { return r_; }

 private:
  HydraulicParams p_;
  Settings s_;
  CapacityReport r_;
  LegVector sum_flow_ = LegVector::Zero();
  double sum_total_ = 0.0, sum_power_ = 0.0;
};

}  // namespace motioncue
