// The MPC cueing (issue 14): one solve (re-linearise + condense + QP), each timed, over the
// 2000 solves of Case 2; an engine tick between solves (plant off and CVODE); the whole
// replay's real-time factor with the solves inline. The shipped MPC, then its few-false-cues
// variant (the dead-zone's rows added: solve and replay only).
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "benchmarks/bench_support.hpp"
#include "motioncue/cueing/mpc_cueing.hpp"
#include "motioncue/engine/engine.hpp"
#include "support/cueing_support.hpp"

#ifdef MOTIONCUE_BENCH_PROXSUITE
#include <proxsuite/proxqp/dense/dense.hpp>
#endif

using namespace motioncue;

namespace {
void print(const char* name, std::vector<double> t, const char* what) {
  std::sort(t.begin(), t.end());
  std::printf("\nMEDIAN %-48s %10.1f ns   (p10 %.1f, p90 %.1f, p99 %.1f, max %.1f; %zu %s)\n", name, t[t.size() / 2],
              t[t.size() / 10], t[t.size() * 9 / 10], t[t.size() * 99 / 100], t.back(), t.size(), what);
  std::fflush(stdout);
}
}  // namespace

TEST_CASE("mpc cueing", "[benchmark][mpc]") {
  for (const bool variant : {false, true}) {
  EngineConfig c = load_engine_config(test::config_dir() /
                                      (variant ? "motioncue_mpc_few_false_cues.toml" : "motioncue_mpc.toml"));
  const auto tc = test::thesis_case(2);
  std::vector<VehicleState> in;
  {
    HalfCar car(c.vehicle.half_car, c.dt);
    car.reset(tc.initial_speed);
    for (int i = 1; i <= 20000; ++i) in.push_back(car.step(tc.a_x.value(i * 1e-3), tc.yaw_rate.value(i * 1e-3)));
  }
  using clock = std::chrono::steady_clock;
  for (const bool plant : {false, true}) {
    if (variant && plant) continue;
    c.plant_enabled = plant;
    Engine e(c);
    std::vector<double> ticks, solves;
    double total = 0.0;
    for (const VehicleState& v : in) {
      const auto a = clock::now();
      e.step(v);
      const auto b = clock::now();
      const bool solved = e.solve_cueing();
      const auto d = clock::now();
      const double tick_ns = std::chrono::duration<double, std::nano>(b - a).count();
      ticks.push_back(tick_ns);
      if (solved) solves.push_back(std::chrono::duration<double, std::nano>(d - b).count());
      total += std::chrono::duration<double>(d - a).count();
    }
    if (variant) {
      print("mpc, few false cues: one solve", solves, "solves of Case 2, each timed");
    } else {
      if (!plant) print("mpc: one solve (re-linearise, condense, QP)", solves, "solves of Case 2, each timed");
      print(plant ? "mpc: engine tick between solves, CVODE plant" : "mpc: engine tick between solves, plant off",
            ticks, "ticks, each timed");
    }
#ifdef MOTIONCUE_BENCH_PROXSUITE
    if (!plant && !variant) {
      // The same QP (the last of the drive, where the plan is at its limits) with proxsuite's
      // dense solver, cold and warm-started from its own solution: why DAQP (docs/cueing.md).
      const MpcCueing::QpSnapshot q = e.mpc()->last_qp();
      using M = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
      const Eigen::Map<const M> H(q.H.data(), q.n, q.n), A(q.A.data(), q.m, q.n);
      const Eigen::Map<const Eigen::VectorXd> f(q.f.data(), q.n), lo(q.lo.data(), q.m), hi(q.hi.data(), q.m);
      std::vector<double> cold, warm;
      int iters = 0;
      for (int r = 0; r < 20; ++r) {
        proxsuite::proxqp::dense::QP<double> qp(q.n, 0, q.m);
        qp.settings.eps_abs = 1e-8;
        const auto a = clock::now();
        qp.init(Eigen::MatrixXd(H), Eigen::VectorXd(f), proxsuite::nullopt, proxsuite::nullopt, Eigen::MatrixXd(A),
                Eigen::VectorXd(lo), Eigen::VectorXd(hi));
        qp.solve();
        cold.push_back(std::chrono::duration<double, std::nano>(clock::now() - a).count());
        iters = int(qp.results.info.iter);
        const auto b = clock::now();
        qp.update(proxsuite::nullopt, Eigen::VectorXd(f), proxsuite::nullopt, proxsuite::nullopt, Eigen::MatrixXd(A),
                  Eigen::VectorXd(lo), Eigen::VectorXd(hi));
        qp.solve(qp.results.x, qp.results.y, qp.results.z);
        warm.push_back(std::chrono::duration<double, std::nano>(clock::now() - b).count());
      }
      print("mpc: the same QP with proxsuite (dense), cold", cold, "solves");
      print("mpc: the same QP with proxsuite, warm-started", warm, "solves");
      std::printf("STATS  proxsuite %d iterations cold on the %d x %d QP\n", iters, q.n, q.m);
    }
#endif
    std::printf("STATS  %s replay (plant %s): %.0fx real time with the solves inline; QP %d variables, %d rows; "
                "iterations max %ld, failed %ld\n",
                variant ? "mpc, few false cues," : "mpc", plant ? "on, CVODE" : "off", double(in.size()) * c.dt / total,
                e.mpc()->qp_variables(), e.mpc()->qp_rows(), e.mpc()->stats().iterations_max,
                e.mpc()->stats().failed);
  }
  }
}
