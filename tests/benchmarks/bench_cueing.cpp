// Cueing-chain benchmark: one half-car step, the head transform and one washout step.
#include <catch2/catch.hpp>

#include "benchmarks/bench_support.hpp"
#include "motioncue/perception/vestibular_model.hpp"
#include "support/cueing_support.hpp"

using namespace motioncue;

TEST_CASE("cueing chain", "[benchmark]") {
  const auto& v = test::default_vehicle();
  const auto c = test::thesis_case(2);
  HalfCar car(v.half_car, 1e-3);
  ClassicalWashout w(test::default_washout(), 1e-3);
  car.reset(c.initial_speed);
  WashoutOutput out;
  std::vector<std::array<double, 2>> inputs;
  for (int i = 0; i < 20000; ++i) inputs.push_back({c.a_x.value(i * 1e-3), c.yaw_rate.value(i * 1e-3)});
  std::size_t k = 0;
  MC_BENCH("half-car + head transform + washout step", [&] {
    const auto& in = inputs[k++ % inputs.size()];
    if (k % inputs.size() == 0) {
      car.reset(c.initial_speed);
      w.reset();
    }
    const VehicleState& s = car.step(in[0], in[1]);
    w.step(head_motion(s, v.p_VoH_V, 9.81), out);
    return out.platform.pose.p_NoPo_B.x();
  });
  // The washout alone on the same drive: the head motions of Case 2, recorded first.
  std::vector<HeadMotion> heads;
  car.reset(c.initial_speed);
  for (const auto& in : inputs) heads.push_back(head_motion(car.step(in[0], in[1]), v.p_VoH_V, 9.81));
  w.reset();
  k = 0;
  MC_BENCH("washout step alone", [&] {
    if (k % heads.size() == 0) w.reset();
    w.step(heads[k++ % heads.size()], out);
    return out.platform.acceleration(0);
  });
  VestibularModel ves(1e-3);
  ves.reset(Vector3(0, 0, 9.81));
  MC_BENCH("vestibular model step (otoliths + canals, 3 axes)", [&] {
    return ves.step(out.f_scaled, out.w_scaled).f.x();
  });
}
