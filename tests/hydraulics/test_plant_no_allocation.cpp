// The 1 kHz hydraulic path never touches the heap: servo, plant (every integrator and
// linear solver, both load models), coupled-load helper and capacity monitor, counted over
// 10 000 periods after warm-up (and the first 200 periods after construction) with malloc
// and operator new interposed (CVODE allocates through malloc, so this covers SUNDIALS too).
#include <catch2/catch.hpp>

#include <vector>

#include "motioncue/hydraulics/capacity_monitor.hpp"
#include "motioncue/hydraulics/hydraulic_plant.hpp"
#include "motioncue/config/hydraulic_config.hpp"
#include "motioncue/config/servo_config.hpp"
#include "motioncue/kinematics/forward_kinematics.hpp"
#include "motioncue/servo/leg_servo.hpp"
#include "support/alloc_counter.hpp"
#include "support/test_support.hpp"

using namespace motioncue;

TEST_CASE("hydraulic plant and servo do not allocate", "[alloc][hydraulics]") {
  const auto& model = test::default_platform();
  const HydraulicParams hp = load_hydraulic_params(test::config_dir() / "platforms" / "default.toml");
  const ServoConfig sc = load_servo_config(test::config_dir() / "servo" / "default.toml");
  std::mt19937_64 rng(8);
  const auto traj = test::SineTrajectory::random(rng, 0.5);
  constexpr int kWarm = 200, kCounted = 10000;
  struct Sample {
    PlatformMotion motion;
    LegState legs;
    LegVector force;
  };
  std::vector<Sample> ref(kWarm + kCounted);
  {
    LegGeometry geo;
    InverseDynamicsData d;
    InverseDynamicsResult r;
    for (std::size_t k = 0; k < ref.size(); ++k) {
      ref[k].motion = traj.at(1e-3 * double(k));
      leg_state(model, ref[k].motion, geo, ref[k].legs);
      inverse_dynamics(model, ref[k].motion, {}, d, r);
      ref[k].force = r.force;
    }
  }
  struct Variant {
    PlantIntegrator integ;
    PlantLinearSolver ls;
    LoadModel lm;
  };
  const Variant variants[] = {
      {PlantIntegrator::Cvode, PlantLinearSolver::Block, LoadModel::Reference},
      {PlantIntegrator::Cvode, PlantLinearSolver::Dense, LoadModel::Reference},
      {PlantIntegrator::Cvode, PlantLinearSolver::Band, LoadModel::Reference},
      {PlantIntegrator::Cvode, PlantLinearSolver::Block, LoadModel::Coupled},
      {PlantIntegrator::Cvode, PlantLinearSolver::Dense, LoadModel::Coupled},
      {PlantIntegrator::Rk4, PlantLinearSolver::Block, LoadModel::Reference},
      {PlantIntegrator::Trapezoidal, PlantLinearSolver::Block, LoadModel::Reference},
      {PlantIntegrator::Trapezoidal, PlantLinearSolver::Block, LoadModel::Coupled},
  };
  for (const Variant& v : variants) {
    PlantSettings s = sc.plant;
    s.integrator = v.integ;
    s.linear_solver = v.ls;
    s.load_model = v.lm;
    HydraulicPlant plant(hp, s);
    LegServo servo(sc.servo, hp);
    CapacityMonitor monitor(hp);
    ForwardKinematicsTracker fk(model);
    CoupledLoadData cd;
    CoupledLoad cl;
    PlatformPose actual = ref[0].motion.pose;
    fk.reset(actual);
    plant.reset(ref[0].legs.length, ref[0].force);
    servo.reset(ref[0].legs.length, plant.leg_length());
    int bad = 0;
    double sink = 0.0;
    const auto period = [&](std::size_t k) {
      const LegVector& i = servo.update(ref[k].legs, plant.leg_length(), ref[k].force, hp.supply_pressure, 1e-3);
      PlantStatus st;
      if (v.lm == LoadModel::Reference) {
        st = plant.step(i, reference_actuator_load(ref[k].force, ref[k].legs, hp), hp.supply_pressure, 1e-3);
      } else {
        fk.solve(plant.leg_length(), actual);
        coupled_actuator_load(model, actual, plant.leg_velocity(), hp, cd, cl);
        st = plant.step(i, cl, hp.supply_pressure, 1e-3);
      }
      if (is_error(st)) ++bad;
      monitor.record(plant.mean_load_flow(), plant.load_pressure(), hp.supply_pressure, servo.saturated(), 1e-3);
      sink += plant.stats().steps + plant.load_flow().sum();
    };
    // Not even the first periods after construction allocate (the constructor makes CVODE's
    // first, allocating call); then 10 000 more are counted.
    std::size_t first_allocations = 0;
    {
      test::AllocationScope scope;
      for (std::size_t k = 0; k < std::size_t(kWarm); ++k) period(k);
      first_allocations = scope.count();
    }
    CHECK(first_allocations == 0);
    std::size_t allocations = 0;
    {
      test::AllocationScope scope;
      for (std::size_t k = kWarm; k < ref.size(); ++k) period(k);
      allocations = scope.count();
    }
    INFO(to_string(v.integ) << ", " << to_string(v.ls) << ", " << to_string(v.lm));
    CHECK(allocations == 0);
    CHECK(bad == 0);
    CHECK(std::isfinite(sink));
    // A fault path must not allocate either: invalid input and a reset.
    {
      test::AllocationScope scope;
      LegVector nan_current = LegVector::Constant(std::nan(""));
      plant.step(nan_current, LegVector::Zero(), hp.supply_pressure, 1e-3);
      plant.reset(ref[0].legs.length, ref[0].force);
      CHECK(scope.count() == 0);
    }
  }
}
