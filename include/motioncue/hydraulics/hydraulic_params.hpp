#pragma once
/// \file
/// Physical parameters of the six electro-hydraulic actuators (thesis 4.2, eqs. 4.1–4.4,
/// Fig. 4-2): symmetric (equal-area) cylinders, each driven by a four-way flow-control
/// servo valve from a constant-pressure supply. SI inside; the config keys carry the
/// units (`[hydraulics]` of a platform file, docs/config.md). Where every default comes
/// from: docs/hydraulics.md.

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "motioncue/param_error.hpp"
#include "motioncue/types.hpp"

namespace motioncue {

/// One set for all six actuators (they are identical on a Stewart platform).
struct HydraulicParams {
  double supply_pressure = 0.0;            ///< Pa, nominal P_s (gauge; tank at 0)
  double bulk_modulus = 0.0;               ///< Pa, effective β of oil, hoses and cylinder
  double piston_area = 0.0;                ///< m², A (both sides: double-rod cylinder)
  double total_volume = 0.0;               ///< m³, V_t of both chambers and lines, piston centred
  double leakage = 0.0;                    ///< m³/(s·Pa), C_l, total (cross-port) leakage
  double valve_rated_flow = 0.0;           ///< m³/s, Q_N at rated current and rated pressure drop
  double valve_rated_pressure_drop = 0.0;  ///< Pa, Δp_N, total over both metering edges
  double valve_rated_current = 0.0;        ///< A, i_N = i_max of eq. 4.2
  double moving_mass = 0.0;                ///< kg, M of eq. 4.4: piston, rods (and oil)
  double viscous_damping = 0.0;            ///< N·s/m, B of eq. 4.4
  double pump_flow_max = 0.0;              ///< m³/s, pump rating (capacity check)
  double pump_power_max = 0.0;             ///< W, hydraulic power rating (capacity check)
  /// m, leg lengths at the mechanical end stops (copied from [limits] leg_length_min_m and
  /// leg_length_max_m by the loader): the piston position x is the leg length.
  double stroke_min = 0.0;
  double stroke_max = 0.0;
  /// N/m and N·s/m of the mechanical end stops (steel contact, not a hydraulic cushion):
  /// they keep the states bounded when the supply fails. Optional keys.
  double end_stop_stiffness = 2.0e8;
  double end_stop_damping = 4.0e4;

  /// Valve gain K of eq. 4.1 (m³/(s·A·√Pa)) from the data-sheet triple:
  /// Q_N = K·i_N·√Δp_N.
  double valve_gain() const noexcept {
    return valve_rated_flow / (valve_rated_current * std::sqrt(valve_rated_pressure_drop));
  }
  /// Hydraulic natural frequency ω_h = √(4βA²/(V_t·M)) (rad/s) of one actuator moving its
  /// own mass M (linearised eqs. 4.3–4.4, piston centred).
  double natural_frequency() const noexcept {
    return std::sqrt(4.0 * bulk_modulus * piston_area * piston_area / (total_volume * moving_mass));
  }
  /// Hydraulic stiffness 4βA²/V_t (N/m) of one actuator, piston centred.
  double hydraulic_stiffness() const noexcept {
    return 4.0 * bulk_modulus * piston_area * piston_area / total_volume;
  }
  /// Stall force A·P_s (N) at the nominal supply.
  double stall_force() const noexcept { return piston_area * supply_pressure; }
  /// No-load speed (m/s) at rated current and the nominal supply: K·i_N·√P_s / A.
  double no_load_speed() const noexcept {
    return valve_gain() * valve_rated_current * std::sqrt(supply_pressure) / piston_area;
  }

  /// Checks every value; returns the first violation (its field: the member's name).
  static std::optional<ParamError> validate(const HydraulicParams& p);
};

inline std::optional<ParamError> HydraulicParams::validate(const HydraulicParams& p) {
  using detail::fmt;
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  const auto need = [&](double v, const char* key, double scale, const char* unit,
                        const char* what) -> std::optional<ParamError> {
    if (positive(v)) return std::nullopt;
    return ParamError{key,
                      "is " + fmt(v * scale) + " " + unit + "; must be > 0 (" + what + ")"};
  };
  if (auto e = need(p.supply_pressure, "supply_pressure", 1e-5, "bar", "supply pressure")) return e;
  if (p.supply_pressure > 1e8)
    return ParamError{"supply_pressure",
                      "is " + fmt(p.supply_pressure * 1e-5) + " bar; must be <= 1000 bar"};
  if (auto e = need(p.bulk_modulus, "bulk_modulus", 1e-5, "bar", "effective oil bulk modulus")) return e;
  if (p.bulk_modulus < 1e8 || p.bulk_modulus > 3e9)
    return ParamError{"bulk_modulus",
                      "is " + fmt(p.bulk_modulus * 1e-5) +
                          " bar; must be in [1000, 30000] bar (mineral oil is about 14000-18000 bar, "
                          "less with hoses and air)"};
  if (auto e = need(p.piston_area, "piston_area", 1e4, "cm²", "piston area")) return e;
  if (auto e = need(p.total_volume, "total_volume", 1e3, "L", "oil volume of both chambers")) return e;
  if (!(std::isfinite(p.leakage) && p.leakage >= 0.0))
    return ParamError{"leakage",
                      "is " + fmt(p.leakage * 6e4 * 1e5) + " L/min/bar; must be >= 0"};
  if (auto e = need(p.valve_rated_flow, "valve_rated_flow", 6e4, "L/min", "data-sheet rated flow")) return e;
  if (auto e = need(p.valve_rated_pressure_drop, "valve_rated_pressure_drop", 1e-5, "bar",
                    "data-sheet pressure drop at rated flow"))
    return e;
  if (p.valve_rated_pressure_drop > p.supply_pressure)
    return ParamError{"valve_rated_pressure_drop",
                      "is " + fmt(p.valve_rated_pressure_drop * 1e-5) +
                          " bar; must not exceed the supply pressure (" + fmt(p.supply_pressure * 1e-5) + " bar)"};
  if (auto e = need(p.valve_rated_current, "valve_rated_current", 1e3, "mA", "data-sheet rated current")) return e;
  if (auto e = need(p.moving_mass, "moving_mass", 1.0, "kg", "piston and rod")) return e;
  if (!(std::isfinite(p.viscous_damping) && p.viscous_damping >= 0.0))
    return ParamError{"viscous_damping",
                      "is " + fmt(p.viscous_damping) + " N·s/m; must be >= 0"};
  if (auto e = need(p.pump_flow_max, "pump_flow_max", 6e4, "L/min", "pump rating")) return e;
  if (auto e = need(p.pump_power_max, "pump_power_max", 1e-3, "kW", "pump rating")) return e;
  if (!(std::isfinite(p.stroke_min) && std::isfinite(p.stroke_max) && p.stroke_min > 0.0 &&
        p.stroke_max > p.stroke_min))
    return ParamError{"stroke_max",
                      "the stroke [" + fmt(p.stroke_min) + ", " + fmt(p.stroke_max) +
                          "] m is not a positive interval; it sets the actuator end stops"};
  if (auto e = need(p.end_stop_stiffness, "end_stop_stiffness", 1.0, "N/m", "end-stop contact")) return e;
  if (!(std::isfinite(p.end_stop_damping) && p.end_stop_damping >= 0.0))
    return ParamError{"end_stop_damping",
                      "is " + fmt(p.end_stop_damping) + " N·s/m; must be >= 0"};
  // The geometric volume swept by the piston over the stroke must fit in V_t.
  const double swept = p.piston_area * (p.stroke_max - p.stroke_min);
  if (p.total_volume < swept)
    return ParamError{"total_volume",
                      "is " + fmt(p.total_volume * 1e3) + " L; must be at least the swept volume A·stroke = " +
                          fmt(swept * 1e3) + " L (both chambers together hold A·stroke plus dead volume)"};
  return std::nullopt;
}

}  // namespace motioncue
