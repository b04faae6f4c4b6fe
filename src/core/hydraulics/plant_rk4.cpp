// The fixed-step classical Runge–Kutta integrator (RK4) of the plant.
#include "plant_impl.hpp"

namespace motioncue {

PlantStatus HydraulicPlant::Impl::integrate_rk4(double dt) noexcept {
  const int n = std::max(1, int(std::ceil(dt / settings.rk4_step - 1e-9)));
  const double h = dt / n;
  write_state(y0.data());
  for (int s = 0; s < n; ++s) {
    rhs(y0.data(), k1.data());
    for (int i = 0; i < kN; ++i) tmp[i] = y0[i] + 0.5 * h * k1[i];
    rhs(tmp.data(), k2.data());
    for (int i = 0; i < kN; ++i) tmp[i] = y0[i] + 0.5 * h * k2[i];
    rhs(tmp.data(), k3.data());
    for (int i = 0; i < kN; ++i) tmp[i] = y0[i] + h * k3[i];
    rhs(tmp.data(), k4.data());
    for (int i = 0; i < kN; ++i) y0[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  }
  stats = PlantStats{};
  stats.steps = n;
  stats.rhs_evaluations = 4L * n;
  stats.first_step = stats.last_step = h;
  if (!finite(y0)) return PlantStatus::NonFinite;
  read_state(y0.data());
  return PlantStatus::Ok;
}

}  // namespace motioncue
