#pragma once
/// \file
/// Numerical settings of the hydraulic plant: integrator, tolerances, work cap, load
/// model and the regularisation of the orifice law. Plain struct with defaults (the
/// values docs/hydraulics.md justifies) plus validate(); `[plant]` of a servo file
/// (config/servo/default.toml, docs/config.md) sets them.

#include <cmath>
#include <optional>
#include <string>

#include "motioncue/detail/enum_name.hpp"
#include "motioncue/param_error.hpp"

namespace motioncue {

/// How the six actuators' states are integrated over one servo period.
enum class PlantIntegrator {
  Cvode,        ///< SUNDIALS CVODE, BDF with Newton iteration and an analytic Jacobian (reference, default)
  Rk4,          ///< classical Runge–Kutta, fixed sub-step (explicit; not for stiff states)
  Trapezoidal,  ///< linearly implicit trapezoidal rule, fixed sub-step (A-stable, 2nd order)
};

/// Linear solver inside CVODE's Newton iteration.
enum class PlantLinearSolver {
  Block,  ///< matrix-embedded: the 3×3-per-leg structure eliminated by hand (fastest)
  Dense,  ///< SUNDIALS dense LU of the 18×18 Newton matrix
  Band,   ///< SUNDIALS band LU (states interleaved per leg; not with LoadModel::Coupled)
};

/// Where the actuators' external load F (eq. 4.4) comes from.
enum class LoadModel {
  /// F is a known disturbance per period: the inverse dynamics of the reference
  /// trajectory (the thesis). The six actuators are independent.
  Reference,
  /// F = M_e(q)·ẍ + h_e(q, q̇) at the actual state (CoupledLoad): the platform couples
  /// the actuators and its inertia is integrated implicitly with theirs.
  Coupled,
};

/// When CVODE is re-initialised (CVodeReInit) at a period boundary.
enum class ReinitPolicy {
  OnInputChange,  ///< whenever a held input (current, load, supply) changed (default)
  Never,          ///< integrate across the jumps (for measurements only: slower and less accurate)
};

struct PlantSettings {
  PlantIntegrator integrator = PlantIntegrator::Cvode;
  PlantLinearSolver linear_solver = PlantLinearSolver::Block;
  LoadModel load_model = LoadModel::Reference;
  ReinitPolicy reinit = ReinitPolicy::OnInputChange;

  /// CVODE relative tolerance.
  double relative_tolerance = 1e-5;
  /// CVODE absolute tolerances per state kind. The leg length is weighted by its absolute
  /// tolerance alone (an accuracy in metres that does not scale with the length itself);
  /// velocity and pressure by relative_tolerance·|value| + their absolute tolerance.
  double position_tolerance = 1e-8;  ///< m
  double velocity_tolerance = 1e-6;  ///< m/s
  double pressure_tolerance = 10.0;  ///< Pa
  /// Work cap: CVODE internal steps per period (CV_TOO_MUCH_WORK → PlantStatus::WorkLimit).
  int max_steps_per_period = 200;
  /// Initial step of the first period after a reset (s); later periods start from the
  /// last period's first step, ×1.2 if it passed every error test, ×0.5 otherwise.
  double initial_step = 2e-5;

  double rk4_step = 250e-6;          ///< s, sub-step of PlantIntegrator::Rk4
  double trapezoidal_step = 100e-6;  ///< s, sub-step of PlantIntegrator::Trapezoidal

  /// Orifice-law regularisation (docs/hydraulics.md): below this pressure drop (Pa) the
  /// signed square root is replaced by a C² odd polynomial with the same value, slope and
  /// curvature at the transition; above it the law is exactly eq. 4.1.
  double orifice_transition_pressure = 1e5;
  /// Below this |current| (A) sgn(i) of eq. 4.1 is replaced by a C² odd polynomial that
  /// reaches ±1 with zero slope and curvature at ±this value.
  double sign_transition_current = 1.5e-6;

  /// Thresholds of the warning statuses.
  double pressure_saturation_ratio = 0.95;  ///< |P_L| ≥ this·P_s → PressureSaturated
  double supply_pressure_low_ratio = 0.5;   ///< P_s < this·nominal → SupplyPressureLow

  /// Checks every value; returns the first violation (key as "plant.<key>").
  static std::optional<ParamError> validate(const PlantSettings& s);
};

inline const char* to_string(PlantIntegrator i) noexcept {
  return detail::enum_name(i, {"cvode", "rk4", "trapezoidal"});
}
inline const char* to_string(PlantLinearSolver l) noexcept {
  return detail::enum_name(l, {"block", "dense", "band"});
}
inline const char* to_string(LoadModel m) noexcept {
  return m == LoadModel::Reference ? "reference" : "coupled";
}

inline std::optional<ParamError> PlantSettings::validate(const PlantSettings& s) {
  using detail::fmt;
  const auto in = [](double v, double lo, double hi) { return std::isfinite(v) && v > lo && v <= hi; };
  if (!in(s.relative_tolerance, 1e-14, 1e-2))
    return ParamError{"relative_tolerance", "is " + fmt(s.relative_tolerance) + "; must be in (1e-14, 1e-2]"};
  if (!in(s.position_tolerance, 0.0, 1e-3))
    return ParamError{"position_tolerance", "is " + fmt(s.position_tolerance) + "; must be in (0, 1e-3] m"};
  if (!in(s.velocity_tolerance, 0.0, 1e-1))
    return ParamError{"velocity_tolerance",
                      "is " + fmt(s.velocity_tolerance) + "; must be in (0, 0.1] m/s"};
  if (!in(s.pressure_tolerance, 0.0, 1e5))
    return ParamError{"pressure_tolerance",
                      "is " + fmt(s.pressure_tolerance * 1e-5) + "; must be in (0, 1] bar"};
  if (!(s.max_steps_per_period >= 1 && s.max_steps_per_period <= 100000))
    return ParamError{"max_steps_per_period",
                      "is " + std::to_string(s.max_steps_per_period) + "; must be in [1, 100000]"};
  if (!in(s.initial_step, 0.0, 1e-2))
    return ParamError{"initial_step", "is " + fmt(s.initial_step * 1e6) + "; must be in (0, 10000] µs"};
  if (!in(s.rk4_step, 0.0, 1e-2))
    return ParamError{"rk4_step", "is " + fmt(s.rk4_step * 1e6) + "; must be in (0, 10000] µs"};
  if (!in(s.trapezoidal_step, 0.0, 1e-2))
    return ParamError{"trapezoidal_step",
                      "is " + fmt(s.trapezoidal_step * 1e6) + "; must be in (0, 10000] µs"};
  if (!in(s.orifice_transition_pressure, 0.0, 1e6))
    return ParamError{"orifice_transition_pressure",
                      "is " + fmt(s.orifice_transition_pressure * 1e-5) + "; must be in (0, 10] bar"};
  if (!in(s.sign_transition_current, 0.0, 1e-3))
    return ParamError{"sign_transition_current",
                      "is " + fmt(s.sign_transition_current * 1e3) + "; must be in (0, 1] mA"};
  if (!in(s.pressure_saturation_ratio, 0.0, 1.0))
    return ParamError{"pressure_saturation_ratio",
                      "is " + fmt(s.pressure_saturation_ratio) + "; must be in (0, 1]"};
  if (!(std::isfinite(s.supply_pressure_low_ratio) && s.supply_pressure_low_ratio >= 0.0 &&
        s.supply_pressure_low_ratio < 1.0))
    return ParamError{"supply_pressure_low_ratio",
                      "is " + fmt(s.supply_pressure_low_ratio) + "; must be in [0, 1)"};
  if (s.linear_solver == PlantLinearSolver::Band && s.load_model == LoadModel::Coupled &&
      s.integrator == PlantIntegrator::Cvode)
    return ParamError{"linear_solver",
                      "is \"band\"; the coupled load model couples all six legs, use \"block\" or \"dense\""};
  return std::nullopt;
}

}  // namespace motioncue
