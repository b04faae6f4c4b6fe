// Hydraulic plant and servo benchmarks (Catch2 BENCHMARK + medians, bench_support.hpp).
// The plant is replayed on the valve currents and loads recorded from a closed-loop run of
// the Case-1-like trajectory with PID only (the more dynamic of the two servo variants),
// so every variant integrates the same 11 000 periods; one benchmark call = one 1 ms
// period of all six actuators.
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "benchmarks/bench_support.hpp"
#include "motioncue/kinematics/forward_kinematics.hpp"
#include "servo/closed_loop.hpp"
#include "support/test_support.hpp"

using namespace motioncue;

namespace {

struct Recording {
  std::vector<LegVector> current, load;
  std::vector<CoupledLoad> coupled;
  PlantState initial;
};

const Recording& recording() {
  static const Recording rec = [] {
    Recording r;
    const auto& model = test::default_platform();
    const auto ref = test::case_reference(model, 1);
    ServoParams sp = test::default_servo_params();
    sp.velocity_feedforward = sp.force_feedforward = false;
    HydraulicPlant plant(test::default_hydraulics(), test::default_plant_settings());
    LegServo servo(sp, test::default_hydraulics());
    test::ClosedLoopOptions o;
    o.forward_kinematics = true;
    ForwardKinematicsTracker fk(model);
    fk.reset(ref[0].motion.pose);
    CoupledLoadData cd;
    o.hook = [&](std::size_t k, const HydraulicPlant& p, const LegServo& s) {
      r.current.push_back(s.current());
      r.load.push_back(reference_actuator_load(ref[k].force, ref[k].legs, p.params()));
      PlatformPose pose;
      fk.solve(p.leg_length(), pose);
      CoupledLoad cl;
      coupled_actuator_load(model, pose, p.leg_velocity(), p.params(), cd, cl);
      r.coupled.push_back(cl);
    };
    r.initial.length = ref[0].legs.length;
    r.initial.pressure = ref[0].force / test::default_hydraulics().piston_area;
    test::run_closed_loop(model, plant, servo, ref, o);
    return r;
  }();
  return rec;
}

// One period per call, wrapping around the recording (reset at the wrap). Catch2's
// BENCHMARK gives the mean (for the three headline variants only, to keep the CI smoke run
// short); the median and spread are taken over every period of a full
// replay (11 000 periods), each period timed on its own, so that the figure covers the
// whole trajectory rather than 201 consecutive periods of it.
constexpr int kReplays = 1;

void bench_plant(const char* name, PlantSettings s, bool catch_benchmark = false) {
  const Recording& rec = recording();
  HydraulicPlant plant(test::default_hydraulics(), s);
  const bool coupled = s.load_model == LoadModel::Coupled;
  std::size_t k = 0;
  plant.reset(rec.initial);
  auto period = [&] {
    if (k == rec.current.size()) {
      k = 0;
      plant.reset(rec.initial);
    }
    const PlantStatus st = coupled ? plant.step(rec.current[k], rec.coupled[k], 2.1e7, 1e-3)
                                   : plant.step(rec.current[k], rec.load[k], 2.1e7, 1e-3);
    ++k;
    return static_cast<int>(st);
  };
  if (catch_benchmark) {
    BENCHMARK(name) { return period(); };
  }
  using clock = std::chrono::steady_clock;
  std::vector<double> t;
  t.reserve(std::size_t(kReplays) * rec.current.size());
  double steps = 0, rhs = 0, jac = 0;
  long max_steps = 0;
  // The CI smoke run (--benchmark-samples 3) times the first 1000 periods only.
  const bool smoke = Catch::getCurrentContext().getConfig()->benchmarkSamples() < 10;
  const std::size_t periods = smoke ? 1000 : rec.current.size();
  for (int rep = 0; rep < kReplays; ++rep) {
    plant.reset(rec.initial);
    k = 0;
    for (std::size_t j = 0; j < periods; ++j) {
      const auto a = clock::now();
      bench::sink(period());
      t.push_back(std::chrono::duration<double, std::nano>(clock::now() - a).count());
      const PlantStats& st = plant.stats();
      steps += double(st.steps), rhs += double(st.rhs_evaluations), jac += double(st.jacobian_evaluations);
      max_steps = std::max(max_steps, st.steps);
    }
  }
  std::sort(t.begin(), t.end());
  const double n = double(t.size());
  std::printf("\nMEDIAN %-48s %10.1f ns   (p10 %.1f, p90 %.1f, p99 %.1f; %zu periods, each timed)\n", name,
              t[t.size() / 2], t[t.size() / 10], t[t.size() * 9 / 10], t[t.size() * 99 / 100], t.size());
  std::printf("STATS  %-48s steps %.2f  rhs %.2f  jac %.2f per period (max steps %ld)\n", name, steps / n, rhs / n,
              jac / n, max_steps);
}

}  // namespace

TEST_CASE("hydraulic plant, one 1 ms period of six actuators", "[benchmark][hydraulics]") {
  PlantSettings s = test::default_plant_settings();
  bench_plant("plant: CVODE block solver (default)", s, true);
  PlantSettings d = s;
  d.linear_solver = PlantLinearSolver::Dense;
  bench_plant("plant: CVODE dense", d);
  d.linear_solver = PlantLinearSolver::Band;
  bench_plant("plant: CVODE band", d);
  d = s;
  d.reinit = ReinitPolicy::Never;
  bench_plant("plant: CVODE block, no re-initialisation", d);
  d.linear_solver = PlantLinearSolver::Band;
  bench_plant("plant: CVODE band, no re-initialisation", d);
  d = s;
  d.integrator = PlantIntegrator::Rk4;
  bench_plant("plant: RK4, 250 us sub-steps", d, true);
  d.integrator = PlantIntegrator::Trapezoidal;
  bench_plant("plant: linearly implicit trapezoidal, 100 us", d, true);
  d = s;
  d.load_model = LoadModel::Coupled;
  bench_plant("plant: CVODE block, coupled load", d);
  d.linear_solver = PlantLinearSolver::Dense;
  bench_plant("plant: CVODE dense, coupled load", d);
  d = s;
  d.load_model = LoadModel::Coupled;
  d.integrator = PlantIntegrator::Trapezoidal;
  bench_plant("plant: trapezoidal 100 us, coupled load", d);
}

TEST_CASE("servo and coupled-load helper", "[benchmark][hydraulics]") {
  const auto& model = test::default_platform();
  const auto ref = test::case_reference(model, 1);
  LegServo servo(test::default_servo_params(), test::default_hydraulics());
  servo.reset(ref[0].legs.length, ref[0].legs.length);
  std::size_t k = 0;
  MC_BENCH("servo: six PID + feedforward updates", [&] {
    k = (k + 1) % ref.size();
    return servo.update(ref[k].legs, ref[k].legs.length, ref[k].force, 2.1e7, 1e-3).sum();
  });
  CoupledLoadData cd;
  CoupledLoad cl;
  MC_BENCH("coupled load: joint-space inertia and bias (7 x ID)", [&] {
    k = (k + 1) % ref.size();
    coupled_actuator_load(model, ref[k].motion.pose, ref[k].legs.velocity, test::default_hydraulics(), cd, cl);
    return cl.bias.sum();
  });
}
