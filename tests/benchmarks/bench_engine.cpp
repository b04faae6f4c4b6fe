// Whole engine ticks (issue 5): with the CVODE plant, the fixed-step (RK4) plant, the plant
// off; and the washout plus inverse kinematics alone, the part the small open-source washout
// programs do.
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "benchmarks/bench_support.hpp"
#include "motioncue/engine/engine.hpp"
#include "support/cueing_support.hpp"

using namespace motioncue;

TEST_CASE("engine tick", "[benchmark]") {
  const EngineConfig base = load_engine_config(test::config_dir() / "motioncue.toml");
  const auto tc = test::thesis_case(2);
  std::vector<VehicleState> in;
  {
    HalfCar car(base.vehicle.half_car, base.dt);
    car.reset(tc.initial_speed);
    for (int i = 1; i <= 20000; ++i) in.push_back(car.step(tc.a_x.value(i * 1e-3), tc.yaw_rate.value(i * 1e-3)));
  }
  // Every tick of the 20 s drive, timed one by one (the work varies along the drive: a
  // median over the first few hundred ticks would only see the platform at rest); plus a
  // Catch2 BENCHMARK of one simulated second.
  const auto run = [&](const char* name, EngineConfig c) {
    Engine e(c);
    std::vector<double> t(in.size());
    using clock = std::chrono::steady_clock;
    for (std::size_t k = 0; k < in.size(); ++k) {
      const auto a = clock::now();
      e.step(in[k]);
      t[k] = std::chrono::duration<double, std::nano>(clock::now() - a).count();
    }
    double total = 0.0;
    for (double x : t) total += x;
    std::sort(t.begin(), t.end());
    std::printf("\nMEDIAN %-48s %10.1f ns   (p10 %.1f, p90 %.1f, p99 %.1f, mean %.1f over the %zu ticks of Case 2; replay %.0fx real time)\n",
                name, t[t.size() / 2], t[t.size() / 10], t[t.size() * 9 / 10], t[t.size() * 99 / 100], total / double(t.size()), t.size(),
                double(t.size()) * c.dt / (total * 1e-9));
    e.reset();
    std::size_t k = 0;
    BENCHMARK(std::string(name) + ", 1000 ticks") {
      for (int i = 0; i < 1000; ++i) e.step(in[k++ % in.size()]);
      return e.output().plant.length(0);
    };
  };
  run("engine tick, CVODE plant", base);
  EngineConfig rk4 = base;
  rk4.servo.plant.integrator = PlantIntegrator::Rk4;
  run("engine tick, fixed-step (RK4) plant", rk4);
  EngineConfig off = base;
  off.plant_enabled = false;
  run("engine tick, plant off", off);

  ClassicalWashout w(base.washout, base.dt);
  const PlatformModel model(base.platform);
  WashoutOutput out;
  LegGeometry geo;
  LegState legs;
  std::size_t k = 0;
  MC_BENCH("washout step + inverse kinematics (with rates)", [&] {
    w.step(head_motion(in[k++ % in.size()], base.vehicle.p_VoH_V, 9.81), out);
    leg_state(model, out.platform, geo, legs);
    return legs.length(0);
  });
}
