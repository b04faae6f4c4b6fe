// Real-time paths never touch the heap: counted with malloc and operator new interposed.
#include <catch2/catch.hpp>

#include <vector>

#include "motioncue/cueing/mpc_cueing.hpp"
#include "motioncue/dynamics/inverse_dynamics.hpp"
#include "motioncue/kinematics/forward_kinematics.hpp"
#include "motioncue/kinematics/workspace.hpp"
#include "support/alloc_counter.hpp"
#include "motioncue/perception/vestibular_model.hpp"
#include "support/cueing_support.hpp"

using namespace motioncue;

TEST_CASE("the allocation counter sees allocations (so zero means zero)", "[alloc]") {
  test::AllocationScope scope;
  std::vector<double> v(100);
  void* (*volatile c_malloc)(std::size_t) = std::malloc;  // not elidable
  void* p = c_malloc(10);
  std::free(p);
  CHECK(scope.count() >= 2);
}

TEST_CASE("kinematics and dynamics do not allocate", "[alloc]") {
  const auto& m = test::default_platform();
  std::mt19937_64 rng(5);
  const auto traj = test::SineTrajectory::random(rng);
  ForwardKinematicsTracker tr(m);
  tr.reset(traj.at(0).pose);
  LegGeometry geo;
  LegState st;
  InverseDynamicsData d;
  InverseDynamicsResult r;
  PlatformPose out;
  std::vector<PlatformMotion> motions;
  for (int i = 0; i < 2000; ++i) motions.push_back(traj.at(i * 1e-3));
  double sink = 0.0;
  test::AllocationScope scope;
  for (const auto& mo : motions) {
    leg_state(m, mo, geo, st);
    sink += conditioning(jacobian(geo), 1.0).condition;
    sink += check_workspace(m, mo.pose).stroke_margin;
    sink += tr.solve(st.length, out).iterations;
    inverse_dynamics(m, mo, ExternalWrench{}, d, r);
    sink += r.force.sum();
  }
  CHECK(scope.count() == 0);
  CHECK(std::isfinite(sink));
}

TEST_CASE("half-car, head transform, washout and vestibular models do not allocate", "[alloc]") {
  const auto& v = test::default_vehicle();
  const auto c = test::thesis_case(2);
  HalfCar car(v.half_car, 1e-3);
  car.reset(c.initial_speed);
  ClassicalWashout w(test::default_washout(), 1e-3);
  VestibularModel ves(1e-3);
  ves.reset(Vector3(0, 0, 9.81));
  WashoutOutput out;
  std::vector<std::array<double, 2>> in;
  for (int i = 1; i <= 10000; ++i) in.push_back({c.a_x.value(i * 1e-3), c.yaw_rate.value(i * 1e-3)});
  double sink = 0.0;
  test::AllocationScope scope;
  for (const auto& u : in) {
    const HeadMotion h = head_motion(car.step(u[0], u[1]), v.p_VoH_V, 9.81);
    w.step(h, out);
    sink += ves.step(h.f_H, h.w_H).f.x() + out.platform.pose.p_NoPo_B.x();
  }
  CHECK(scope.count() == 0);
  CHECK(std::isfinite(sink));
}

#include <fcntl.h>
#include <unistd.h>

#include "motioncue/engine/engine.hpp"

namespace {
// Redirects stderr to a file for the scope; size() is how many bytes were written.
struct CaptureStderr {
  test::TempDir dir;
  int saved = -1;
  CaptureStderr() {
    std::fflush(stderr);
    saved = ::dup(2);
    const int fd = ::open((dir.path / "stderr.txt").c_str(), O_CREAT | O_TRUNC | O_WRONLY, 0644);
    ::dup2(fd, 2);
    ::close(fd);
  }
  std::size_t release() {
    std::fflush(stderr);
    ::dup2(saved, 2);
    ::close(saved);
    return std::filesystem::file_size(dir.path / "stderr.txt");
  }
};
}  // namespace

TEST_CASE("an engine tick never allocates and prints nothing (CVODE, fixed-step and plant off)", "[alloc][engine]") {
  for (int mode = 0; mode < 3; ++mode) {
    EngineConfig c = load_engine_config(test::config_dir() / "motioncue.toml");
    if (mode == 1) c.servo.plant.integrator = PlantIntegrator::Rk4;
    if (mode == 2) c.plant_enabled = false;
    Engine e(c);
    const auto tc = test::thesis_case(2);
    HalfCar car(c.vehicle.half_car, c.dt);
    car.reset(tc.initial_speed);
    std::vector<VehicleState> in;
    for (int i = 1; i <= 11000; ++i) in.push_back(car.step(tc.a_x.value(i * c.dt), tc.yaw_rate.value(i * c.dt)));
    in[5000].a_IVo_V.y() = std::numeric_limits<double>::quiet_NaN();  // the rejection path too
    for (int i = 0; i < 1000; ++i) e.step(in[std::size_t(i)]);  // warm-up
    CaptureStderr capture;
    std::size_t allocations = 0;
    {
      test::AllocationScope scope;
      for (std::size_t i = 1000; i < in.size(); ++i) e.step(in[i]);
      allocations = scope.count();
    }
    const std::size_t printed = capture.release();
    INFO("mode " << mode << " (0 CVODE, 1 RK4, 2 plant off)");
    CHECK(allocations == 0);
    CHECK(printed == 0);
    CHECK(e.output().plant.length.allFinite());
  }
}

TEST_CASE("an engine tick with the MPC never allocates, its solves neither, after the first", "[alloc][engine][mpc]") {
  // The 1 kHz side (playing plans, switching them, posting requests) must not allocate.
  // The solve is not real-time (a worker thread or between ticks offline), but it has its
  // workspace from construction: none after a warm-up either (until 2026-12-25 two constraint
  // rows were local vectors, 1400 allocations over the 700 measured solves). Both shipped MPCs: the
  // default and the few-false-cues file (its dead-zone and lateral-budget rows).
  for (const char* file : {"motioncue_mpc.toml", "motioncue_mpc_few_false_cues.toml"}) {
  INFO(file);
  EngineConfig c = load_engine_config(test::config_dir() / file);
  c.plant_enabled = false;
  Engine e(c);
  const auto tc = test::thesis_case(2);
  HalfCar car(c.vehicle.half_car, c.dt);
  car.reset(tc.initial_speed);
  std::vector<VehicleState> in;
  for (int i = 1; i <= 8000; ++i) in.push_back(car.step(tc.a_x.value(i * c.dt), tc.yaw_rate.value(i * c.dt)));
  for (int i = 0; i < 1000; ++i) {
    e.step(in[std::size_t(i)]);
    e.solve_cueing();
  }
  std::size_t tick_allocations = 0, solve_allocations = 0;
  for (std::size_t i = 1000; i < in.size(); ++i) {
    {
      test::AllocationScope scope;
      e.step(in[i]);
      tick_allocations += scope.count();
    }
    test::AllocationScope scope;
    e.solve_cueing();
    solve_allocations += scope.count();
  }
  INFO("solve allocations over " << e.mpc()->stats().solves << " solves: " << solve_allocations);
  CHECK(tick_allocations == 0);
  CHECK(e.mpc()->stats().solves > 700);
  CHECK(solve_allocations == 0);
  }
}
