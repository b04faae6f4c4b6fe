// The six-actuator hydraulic plant: one period (the inputs held, the chosen integrator),
// the load's mean flow and conditions, and the API. The integrators have a file each.
#include "plant_impl.hpp"

namespace motioncue {

PlantStatus HydraulicPlant::Impl::period(const LegVector& i_cmd, double supply, double dt, bool inputs_changed_by_load) noexcept {
  const double imax = params.valve_rated_current;
  conditions = PlantConditions{};
  LegVector i_held;
  for (Eigen::Index k = 0; k < Eigen::Index(kLegs); ++k) {
    const double c = i_cmd[k];
    if (std::abs(c) >= imax * (1.0 - 1e-12)) conditions.current_saturated |= std::uint8_t(1u << k);
    i_held[k] = std::clamp(c, -imax, imax);
  }
  const double ps = std::max(supply, 0.0);
  const bool changed = inputs_changed_by_load || (i_held.array() != current.array()).any() || ps != Ps;
  current = i_held;
  Ps = ps;
  const PlantState start = state;
  PlantStatus st = PlantStatus::Ok;
  switch (settings.integrator) {
    case PlantIntegrator::Cvode: st = integrate_cvode(dt, changed); break;
    case PlantIntegrator::Rk4: st = integrate_rk4(dt); break;
    case PlantIntegrator::Trapezoidal: st = integrate_trapezoidal(dt); break;
  }
  t += dt;
  if (is_error(st)) {
    state = start;  // park at the last good state
    mean_flow.setZero();
    return st;
  }
  // Mean load flow over the period from continuity (eq. 4.3).
  const double area = params.piston_area, Vc = params.total_volume / (4.0 * params.bulk_modulus);
  mean_flow = (area * (state.length - start.length) + Vc * (state.pressure - start.pressure)) / dt +
              params.leakage * 0.5 * (state.pressure + start.pressure);
  for (Eigen::Index k = 0; k < Eigen::Index(kLegs); ++k) {
    const double x = state.length[k];
    if (x > params.stroke_max || x < params.stroke_min) conditions.end_stop |= std::uint8_t(1u << k);
    if (std::abs(state.pressure[k]) >= settings.pressure_saturation_ratio * Ps)
      conditions.pressure_saturated |= std::uint8_t(1u << k);
  }
  conditions.supply_pressure_low = Ps < settings.supply_pressure_low_ratio * params.supply_pressure;
  if (conditions.supply_pressure_low) return PlantStatus::SupplyPressureLow;
  if (conditions.pressure_saturated) return PlantStatus::PressureSaturated;
  if (conditions.end_stop) return PlantStatus::EndStop;
  if (conditions.current_saturated) return PlantStatus::CurrentSaturated;
  return PlantStatus::Ok;
}



HydraulicPlant::HydraulicPlant(const HydraulicParams& params, const PlantSettings& settings) {
  if (auto e = HydraulicParams::validate(params)) throw ConfigError(*e);
  if (auto e = PlantSettings::validate(settings)) throw ConfigError(*e);
  impl_ = std::make_unique<Impl>(params, settings);
}

HydraulicPlant::~HydraulicPlant() = default;

PlantStatus HydraulicPlant::reset(const LegVector& leg_length, const LegVector& load) noexcept {
  if (!leg_length.allFinite() || !load.allFinite()) return PlantStatus::InvalidInput;
  PlantState s;
  s.length = leg_length;
  s.velocity.setZero();
  s.pressure = load / impl_->params.piston_area;
  return reset(s);
}

PlantStatus HydraulicPlant::reset(const PlantState& s) noexcept {
  if (!s.length.allFinite() || !s.velocity.allFinite() || !s.pressure.allFinite()) return PlantStatus::InvalidInput;
  Impl& m = *impl_;
  m.state = s;
  m.need_reinit = true;
  m.next_initial_step = m.settings.initial_step;
  m.stats = PlantStats{};
  m.conditions = PlantConditions{};
  m.mean_flow.setZero();
  m.t = 0.0;
  return PlantStatus::Ok;
}

PlantStatus HydraulicPlant::step(const LegVector& valve_current, const LegVector& external_load,
                                 double supply_pressure, double dt) noexcept {
  Impl& m = *impl_;
  if (m.coupled || !valve_current.allFinite() || !external_load.allFinite() || !std::isfinite(supply_pressure) ||
      !(dt > 0.0 && std::isfinite(dt)))
    return PlantStatus::InvalidInput;
  const bool changed = (external_load.array() != m.load.array()).any();
  m.load = external_load;
  return m.period(valve_current, supply_pressure, dt, changed);
}

PlantStatus HydraulicPlant::step(const LegVector& valve_current, const CoupledLoad& load, double supply_pressure,
                                 double dt) noexcept {
  Impl& m = *impl_;
  if (!m.coupled || !valve_current.allFinite() || !load.inertia.allFinite() || !load.bias.allFinite() ||
      !std::isfinite(supply_pressure) || !(dt > 0.0 && std::isfinite(dt)))
    return PlantStatus::InvalidInput;
  const Matrix6 mass = m.params.moving_mass * Matrix6::Identity() + load.inertia;
  const bool changed = (mass.array() != m.mass.array()).any() || (load.bias.array() != m.bias.array()).any();
  if (changed) {
    m.llt.compute(mass);
    if (m.llt.info() != Eigen::Success) return PlantStatus::InvalidInput;  // not positive definite
    m.mass = mass;
    m.mass_inv = m.llt.solve(Matrix6::Identity());
    m.bias = load.bias;
  }
  return m.period(valve_current, supply_pressure, dt, changed);
}

const PlantState& HydraulicPlant::state() const noexcept { return impl_->state; }
const LegVector& HydraulicPlant::valve_current() const noexcept { return impl_->current; }
double HydraulicPlant::supply_pressure() const noexcept { return impl_->Ps; }
LegVector HydraulicPlant::load_flow() const noexcept {
  LegVector q;
  for (Eigen::Index k = 0; k < Eigen::Index(kLegs); ++k)
    q[k] = impl_->model.load_flow(impl_->current[k], impl_->state.pressure[k], impl_->Ps);
  return q;
}
const LegVector& HydraulicPlant::mean_load_flow() const noexcept { return impl_->mean_flow; }
const PlantStats& HydraulicPlant::stats() const noexcept { return impl_->stats; }
const PlantConditions& HydraulicPlant::conditions() const noexcept { return impl_->conditions; }
double HydraulicPlant::time() const noexcept { return impl_->t; }
const HydraulicParams& HydraulicPlant::params() const noexcept { return impl_->params; }
const PlantSettings& HydraulicPlant::settings() const noexcept { return impl_->settings; }
const HydraulicActuatorModel& HydraulicPlant::model() const noexcept { return impl_->model; }

}  // namespace motioncue
