// The linearly implicit trapezoidal (Rosenbrock-type) integrator of the plant.
#include "plant_impl.hpp"

namespace motioncue {

PlantStatus HydraulicPlant::Impl::integrate_trapezoidal(double dt) noexcept {
  const int n = std::max(1, int(std::ceil(dt / settings.trapezoidal_step - 1e-9)));
  const double h = dt / n;
  write_state(y0.data());
  const long solves0 = block_solves;
  for (int s = 0; s < n; ++s) {
    rhs(y0.data(), k1.data());
    if (!block_solve(y0.data(), 0.5 * h, k1.data(), k2.data())) return PlantStatus::NonFinite;
    for (int i = 0; i < kN; ++i) y0[i] += h * k2[i];
  }
  stats = PlantStats{};
  stats.steps = n;
  stats.rhs_evaluations = n;
  stats.jacobian_evaluations = stats.linear_solves = block_solves - solves0;
  stats.first_step = stats.last_step = h;
  if (!finite(y0)) return PlantStatus::NonFinite;
  read_state(y0.data());
  return PlantStatus::Ok;
}

}  // namespace motioncue
