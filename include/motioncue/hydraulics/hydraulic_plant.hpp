#pragma once
/// \file
/// The six electro-hydraulic actuators of the platform (thesis 4.2, eqs. 4.1–4.4) as one
/// plant, integrated over each servo period with the valve currents held:
/// SUNDIALS CVODE (BDF, Newton, analytic Jacobian; the reference and the default) or a
/// fixed-step integrator for fast replays (PlantSettings, docs/hydraulics.md).
///
/// Configuration time (constructor): validates, creates every solver object once; may
/// throw ConfigError or std::runtime_error. The loop (reset, step): noexcept, no
/// allocation, no I/O; each period returns a PlantStatus.

#include <memory>

#include "motioncue/hydraulics/plant_state.hpp"
#include "motioncue/hydraulics/actuator_load.hpp"
#include "motioncue/hydraulics/actuator_model.hpp"
#include "motioncue/hydraulics/hydraulic_params.hpp"
#include "motioncue/hydraulics/plant_settings.hpp"
#include "motioncue/hydraulics/plant_status.hpp"

namespace motioncue {

class HydraulicPlant {
 public:
  /// Validates both and creates the integrator (SUNContext, N_Vector, matrix, linear
  /// solver, CVODE memory) once. The plant starts at the stroke centre, at rest, with
  /// zero load pressure; call reset() before the first step.
  explicit HydraulicPlant(const HydraulicParams& params, const PlantSettings& settings = {});
  ~HydraulicPlant();
  HydraulicPlant(const HydraulicPlant&) = delete;
  HydraulicPlant& operator=(const HydraulicPlant&) = delete;

  /// At rest at `leg_length` (m) under the external load `load` (N per leg, the
  /// inverse-dynamics force of the resting platform): P_L = F/A, the equilibrium of
  /// eq. 4.4. InvalidInput (nothing changed) when a value is not finite.
  PlantStatus reset(const LegVector& leg_length, const LegVector& load) noexcept;
  /// Any state. InvalidInput when a value is not finite.
  PlantStatus reset(const PlantState& state) noexcept;

  /// One servo period of length dt (s) in the reference load model: `valve_current` (A,
  /// clipped to ±i_max, CurrentSaturated if it reached it), `external_load` F (N, from
  /// reference_actuator_load), `supply_pressure` P_s (Pa, clamped at 0), all held over
  /// the period. Real-time safe: no allocation, no throw.
  PlantStatus step(const LegVector& valve_current, const LegVector& external_load, double supply_pressure,
                   double dt) noexcept;
  /// The same in the coupled load model: F = load.inertia·ẍ + load.bias (from
  /// coupled_actuator_load at the actual state), the inertia integrated implicitly.
  PlantStatus step(const LegVector& valve_current, const CoupledLoad& load, double supply_pressure,
                   double dt) noexcept;

  const PlantState& state() const noexcept;
  const LegVector& leg_length() const noexcept { return state().length; }      ///< m
  const LegVector& leg_velocity() const noexcept { return state().velocity; }  ///< m/s
  const LegVector& load_pressure() const noexcept { return state().pressure; } ///< Pa
  /// Valve currents held over the last period, after clipping (A).
  const LegVector& valve_current() const noexcept;
  /// Supply pressure of the last period (Pa).
  double supply_pressure() const noexcept;
  /// Load flow Q_L (m³/s) at the current state with the last held current and supply.
  LegVector load_flow() const noexcept;
  /// Mean load flow over the last period (m³/s) from continuity (eq. 4.3):
  /// [A·Δx + V_t/(4β)·ΔP_L]/dt + C_l·(P_L,start + P_L,end)/2.
  const LegVector& mean_load_flow() const noexcept;
  /// Work of the last period.
  const PlantStats& stats() const noexcept;
  /// Per-leg conditions of the last period (all set bits, not only the reported one).
  const PlantConditions& conditions() const noexcept;
  /// s, advanced by dt on every step that was not InvalidInput.
  double time() const noexcept;

  const HydraulicParams& params() const noexcept;
  const PlantSettings& settings() const noexcept;
  const HydraulicActuatorModel& model() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace motioncue
