// The whole pipeline end to end: the thesis's Case 1 and Case 2 through the engine with the
// hydraulic plant, the guard under violent input, determinism, and bad input.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <random>
#if defined(__SSE2__)
#include <xmmintrin.h>
#endif

#include "motioncue/detail/flush_subnormals.hpp"
#include "motioncue/engine/engine.hpp"
#include "support/cueing_support.hpp"

using namespace motioncue;

namespace {
EngineConfig shipped() { return load_engine_config(test::config_dir() / "motioncue.toml"); }

// The ConfigError that loading the engine file `f` must raise.
ConfigError engine_config_error(const std::filesystem::path& f) {
  try {
    (void)load_engine_config(f);
  } catch (const ConfigError& e) {
    return e;
  }
  FAIL("no ConfigError from " << f);
  throw;  // unreachable: FAIL throws
}

struct CaseRun {
  double max_leg_error = 0, max_pos_error = 0, max_angle_error = 0;
  double surge_max = 0, pitch_min = 0, late_pos = 0;
  double static_force = 0, max_force_dev = 0;
  double min_margin = 1e9;
  long errors = 0;
};

CaseRun run_case(const EngineConfig& c, int which) {
  Engine e(c);
  const auto tc = test::thesis_case(which);
  HalfCar car(c.vehicle.half_car, c.dt);
  car.reset(tc.initial_speed);
  CaseRun r;
  const double F_static = e.output().force.mean();
  r.static_force = F_static;
  for (int i = 1; i <= 20000; ++i) {
    const double t = i * c.dt;
    const EngineStatus s = e.step(car.step(tc.a_x.value(t), tc.yaw_rate.value(t)));
    const EngineOutput& o = e.output();
    r.errors += s.error();
    r.max_leg_error = std::max(r.max_leg_error, (o.plant.length - o.legs_command.length).cwiseAbs().maxCoeff());
    r.max_pos_error = std::max(r.max_pos_error, (o.actual.pose.p_NoPo_B - o.command.pose.p_NoPo_B).cwiseAbs().maxCoeff());
    r.max_angle_error = std::max(r.max_angle_error, vector_from_rotation(o.actual.pose.R_BP * o.command.pose.R_BP.transpose()).norm());
    r.surge_max = std::max(r.surge_max, o.washout.p_head.x());
    r.pitch_min = std::min(r.pitch_min, o.command.pose.xyzrpy()(4));
    r.max_force_dev = std::max(r.max_force_dev, (o.force.array() - F_static).abs().maxCoeff());
    r.min_margin = std::min(r.min_margin, o.stroke_margin);
    if (t > tc.input_end + 10.0) r.late_pos = std::max(r.late_pos, o.actual.pose.p_NoPo_B.norm());
  }
  return r;
}
// The two Eigen objects are equal to the bit.
template <class A, class B>
bool same(const A& x, const B& y) { return std::memcmp(x.data(), y.data(), sizeof(double) * x.size()) == 0; }

// Runs two engines in lock step over 3 s of thesis Case `which`; returns the first tick at
// which their leg lengths, load pressures, forces or actual attitudes differ in any bit (0: none).
int first_difference(const EngineConfig& ca, const EngineConfig& cb, int which) {
  Engine a(ca), b(cb);
  const auto tc = test::thesis_case(which);
  HalfCar car(ca.vehicle.half_car, ca.dt);
  car.reset(tc.initial_speed);
  for (int i = 1; i <= 3000; ++i) {
    const VehicleState v = car.step(tc.a_x.value(i * ca.dt), tc.yaw_rate.value(i * ca.dt));
    a.step(v);
    b.step(v);
    const auto& oa = a.output();
    const auto& ob = b.output();
    if (!same(oa.plant.length, ob.plant.length) || !same(oa.plant.pressure, ob.plant.pressure) ||
        !same(oa.force, ob.force) || !same(oa.actual.pose.R_BP, ob.actual.pose.R_BP))
      return i;
  }
  return 0;
}
}  // namespace

TEST_CASE("engine: thesis Case 1 and Case 2 end to end with the hydraulic plant", "[engine][thesis]") {
  const EngineConfig c = shipped();
  for (int which : {1, 2}) {
    const CaseRun r = run_case(c, which);
    INFO("case " << which << ": leg error " << r.max_leg_error * 1e3 << " mm, position error " << r.max_pos_error * 1e3
                 << " mm, angle error " << r.max_angle_error * 180 / M_PI << " deg, surge " << r.surge_max
                 << " m, pitch " << r.pitch_min * 180 / M_PI << " deg, force deviation " << r.max_force_dev
                 << " N from " << r.static_force << " N, stroke margin " << r.min_margin << " m");
    CHECK(r.errors == 0);
    // Tracking below the thesis's own figures (Fig. 4-9/4-10: 2 mm; 4-25/4-26: 1.6 mm;
    // Fig. 4-17/4-33: 1.5 mm; 4-18/4-34: 0.15°).
    CHECK(r.max_leg_error < (which == 1 ? 2.0e-3 : 1.6e-3));
    CHECK(r.max_pos_error < 1.5e-3);
    CHECK(r.max_angle_error < 0.15 * M_PI / 180);
    // Shapes: surge out about a decimetre, nose-up tilt, back to neutral.
    CHECK(r.surge_max > 0.06);
    CHECK(r.pitch_min * 180 / M_PI < -9.0);
    CHECK(r.late_pos < 2e-3);
    // Forces: the static weight share (moving mass · g over six inclined legs) with the
    // acceleration transients on top (Fig. 4-5/4-6).
    CHECK(r.static_force == Approx(1880.0).margin(20.0));
    CHECK(r.max_force_dev > 100.0);
    CHECK(r.max_force_dev < 2500.0);
    CHECK(r.min_margin >= c.guard.stroke_margin - 1e-12);
  }
}

TEST_CASE("engine: tracking on the thesis cases, PID alone and with feedforward", "[engine][thesis][servo][slow]") {
  // Issue 4's figures, on the washout's real Case 1/2 trajectories: the thesis reached 2 mm
  // and 1.6 mm of leg-length error with PID alone; with feedforward the goal is 0.2 mm.
  for (int which : {1, 2}) {
    EngineConfig pid = shipped();
    pid.servo.servo.velocity_feedforward = false;
    pid.servo.servo.force_feedforward = false;
    const CaseRun a = run_case(pid, which);
    const CaseRun b = run_case(shipped(), which);
    INFO("case " << which << ": leg error PID alone " << a.max_leg_error * 1e3 << " mm, with feedforward "
                 << b.max_leg_error * 1e3 << " mm; position error PID alone " << a.max_pos_error * 1e3
                 << " mm, with feedforward " << b.max_pos_error * 1e3 << " mm; angle error PID alone "
                 << a.max_angle_error * 180 / M_PI << " deg, with feedforward " << b.max_angle_error * 180 / M_PI
                 << " deg");
    CHECK(a.max_leg_error < (which == 1 ? 2.0e-3 : 1.6e-3));
    // The goal was 0.2 mm; the feedforward uses the plant's own model, so it does far
    // better (measured 0.5 µm and 6 µm). 20 µm catches a servo reference one tick ahead of
    // the plant (that gave 0.12 and 0.16 mm).
    CHECK(b.max_leg_error < 0.02e-3);
    CHECK(b.max_leg_error < 0.5 * a.max_leg_error);
  }
}

TEST_CASE("engine: violent random vehicle input never commands beyond the limits (plant off)", "[engine][guard][slow]") {
  EngineConfig c = shipped();
  c.plant_enabled = false;
  Engine e(c);
  const auto& lim = e.platform().limits();
  std::mt19937_64 rng(61);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  // 2000 seeded sequences (the first 20 of 3 s, the rest of 1 s), each new random values
  // every 1..50 ticks: jumps of up to 1000 m/s² and 50 rad/s, NaN bursts.
  const int sequences = std::max(2000, test::random_count() / 5);
  long ticks = 0, violations = 0;
  std::string first;
  for (int s = 0; s < sequences; ++s) {
    e.reset();
    LegState prev = e.output().legs_command;
    VehicleState v;
    const int n = s < 20 ? 3000 : 1000;
    for (int i = 0; i < n; ++i) {
      v.time = i * c.dt;
      if (i % (1 + s % 50) == 0) {  // discontinuous: new random values every few ticks
        v.a_IVo_V = Vector3(u(rng), u(rng), u(rng)) * (s % 3 == 0 ? 1e3 : 30.0);
        v.w_IV_V = Vector3(u(rng), u(rng), u(rng)) * (s % 4 == 0 ? 50.0 : 2.0);
        v.roll = 0.5 * u(rng);
        v.pitch = 0.5 * u(rng);
        if (s % 7 == 0 && i % 13 == 0) v.a_IVo_V.x() = std::numeric_limits<double>::quiet_NaN();
      }
      e.step(v);
      ++ticks;
      const LegState& cmd = e.output().legs_command;
      const bool ok = cmd.length.allFinite() && cmd.velocity.allFinite() && e.output().force.allFinite() &&
                      cmd.length.minCoeff() >= lim.leg_length_min + c.guard.stroke_margin &&
                      cmd.length.maxCoeff() <= lim.leg_length_max - c.guard.stroke_margin &&
                      cmd.velocity.cwiseAbs().maxCoeff() <= lim.leg_velocity_max * (1 + 1e-12) &&
                      cmd.acceleration.cwiseAbs().maxCoeff() <= lim.leg_acceleration_max * (1 + 1e-12) &&
                      (cmd.velocity - prev.velocity).cwiseAbs().maxCoeff() <= lim.leg_acceleration_max * c.dt * (1 + 1e-9);
      if (!ok && violations++ == 0)
        first = "sequence " + std::to_string(s) + ", tick " + std::to_string(i) + ": lengths " +
                std::to_string(cmd.length.minCoeff()) + ".." + std::to_string(cmd.length.maxCoeff()) + " m, |v| " +
                std::to_string(cmd.velocity.cwiseAbs().maxCoeff()) + " m/s";
      prev = cmd;
    }
  }
  INFO(sequences << " sequences, " << ticks << " ticks; first violation: " << (first.empty() ? "none" : first));
  CHECK(violations == 0);
}

TEST_CASE("engine: deterministic to the bit", "[engine]") {
  const EngineConfig c = shipped();
  CHECK(first_difference(c, c, 2) == 0);
}

// The subnormal values the output's filtered signals hold this tick (washout request, cue
// input, perception of both, the legs' desired motion).
int subnormals(const EngineOutput& o) {
  int n = 0;
  const auto count = [&n](const auto& v) {
    for (Eigen::Index i = 0; i < v.size(); ++i) n += std::fpclassify(v.data()[i]) == FP_SUBNORMAL;
  };
  const WashoutOutput& w = o.washout;
  for (const Vector3* v : {&w.p_head, &w.v_head, &w.a_head, &w.rpy, &w.rpy_dot, &w.rpy_ddot, &w.rpy_hp, &w.rpy_tilt,
                           &w.f_scaled, &w.w_scaled, &o.cue_input.f_H, &o.cue_input.w_H, &o.cue_input.dw_H,
                           &o.perceived_vehicle.f, &o.perceived_vehicle.w, &o.perceived_simulator.f,
                           &o.perceived_simulator.w})
    count(*v);
  count(o.legs_desired.velocity);
  count(o.legs_desired.acceleration);
  return n;
}

TEST_CASE("engine: subnormals are flushed inside a tick, whatever the caller's mode, and the mode is restored",
          "[engine]") {
  // A surge and yaw pulse of 1e-300 (normal numbers, some 1e8 above the subnormal range),
  // then rest: the filters' states are in the subnormal range (below 2.2e-308) from the
  // first ticks on, where without the flush the arithmetic is some hundred times slower; on real
  // drives the states get there after minutes of cruising (docs/engine.md, "Subnormal numbers").
  EngineConfig c = shipped();
  c.plant_enabled = false;
  Engine plain(c), flushed(c);
  long differing = 0, found = 0, mode_changed = 0;
  const int ticks = int(std::lround(10.0 / c.dt));
  for (int i = 1; i <= ticks; ++i) {
    const double t = i * c.dt;
    VehicleState v;
    v.time = t;
    v.speed = 20.0;
    if (t < 0.5) v.a_IVo_V.x() = 1e-300, v.w_IV_V.z() = 1e-300;
#if defined(__SSE2__)
    constexpr unsigned kControl = ~0x3Fu;  // MXCSR without its sticky exception flags
    const unsigned before = _mm_getcsr() & kControl;
    plain.step(v);  // the caller's default IEEE mode
    mode_changed += (_mm_getcsr() & kControl) != before;
#else
    plain.step(v);
#endif
    {
      const detail::FlushSubnormals caller;  // a caller that flushes subnormals itself
      flushed.step(v);
    }
    const EngineOutput &a = plain.output(), &b = flushed.output();
    found += subnormals(a);
    differing += !same(a.washout.rpy, b.washout.rpy) || !same(a.washout.p_head, b.washout.p_head) ||
                 !same(a.legs_command.length, b.legs_command.length) || !same(a.force, b.force) ||
                 !same(a.perceived_simulator.f, b.perceived_simulator.f) ||
                 !same(a.perceived_simulator.w, b.perceived_simulator.w);
  }
  INFO(ticks << " ticks");
  CHECK(mode_changed == 0);
  if (detail::FlushSubnormals::kSupported) {
    CHECK(found == 0);
    CHECK(differing == 0);
  }
}

TEST_CASE("engine: leg_forces = false (plant off) moves the platform to the bit as before, its forces held at rest",
          "[engine]") {
  EngineConfig a = shipped();
  a.plant_enabled = false;
  EngineConfig b = a;
  b.leg_forces = false;
  Engine ea(a), eb(b);
  REQUIRE(eb.output().force == ea.output().force);  // the static forces, from reset()
  const LegVector rest = eb.output().force;
  const auto tc = test::thesis_case(1);
  HalfCar car(a.vehicle.half_car, a.dt);
  car.reset(tc.initial_speed);
  double moved = 0.0;
  long differing = 0;
  for (int i = 1; i <= 6000; ++i) {
    const VehicleState v = car.step(tc.a_x.value(i * a.dt), tc.yaw_rate.value(i * a.dt));
    ea.step(v);
    eb.step(v);
    const EngineOutput &oa = ea.output(), &ob = eb.output();
    differing += !same(oa.legs_command.length, ob.legs_command.length) || !same(oa.command.pose.R_BP, ob.command.pose.R_BP) ||
                 !same(oa.command.pose.p_NoPo_B, ob.command.pose.p_NoPo_B) || oa.status.flags != ob.status.flags;
    moved = std::max(moved, (oa.force - rest).cwiseAbs().maxCoeff());
    REQUIRE(ob.force == rest);
  }
  CHECK(differing == 0);
  CHECK(moved > 10.0);  // the forces do change in Case 1 (N): holding them is a real difference
  // With the plant on, the plant needs the forces: computed whatever leg_forces says.
  EngineConfig p = shipped();
  p.leg_forces = false;
  CHECK(first_difference(shipped(), p, 1) == 0);
}

TEST_CASE("engine: a bad sample is named and never reaches the legs", "[engine]") {
  EngineConfig c = shipped();
  Engine e(c);
  VehicleState v;
  for (int i = 0; i < 100; ++i) e.step(v);
  v.a_IVo_V.x() = std::numeric_limits<double>::quiet_NaN();
  const EngineStatus s = e.step(v);
  CHECK(s.code == EngineCode::InputRejected);
  CHECK((s.flags & kEngineInputRejected) != 0);
  CHECK(e.output().legs_command.length.allFinite());
  CHECK(e.output().valve_current.allFinite());
  CHECK(std::string(to_string(s.code)) == "input_rejected");
}

TEST_CASE("engine: a supply-pressure collapse is reported and stays bounded", "[engine][plant]") {
  EngineConfig c = shipped();
  Engine e(c);
  const auto tc = test::thesis_case(1);
  HalfCar car(c.vehicle.half_car, c.dt);
  car.reset(tc.initial_speed);
  std::uint32_t seen = 0;
  for (int i = 1; i <= 4000; ++i) {
    if (i == 1500) e.set_supply_pressure(0.1 * c.hydraulics.supply_pressure);
    const EngineStatus s = e.step(car.step(tc.a_x.value(i * c.dt), tc.yaw_rate.value(i * c.dt)));
    seen |= s.flags;
    REQUIRE(e.output().plant.length.allFinite());
    REQUIRE(e.output().plant.pressure.allFinite());
  }
  CHECK((seen & kEngineSupplyLow) != 0);
}

TEST_CASE("engine config: a missing file is named with its key and line", "[engine][config]") {
  std::string text = test::shipped_engine_text();
  const std::string servo = "\"" + (test::config_dir() / "servo/default.toml").string() + "\"";
  text.replace(text.find(servo), servo.size(), "\"servo/nope.toml\"");
  test::TempDir dir;
  test::write_file(dir.path / "m.toml", text);
  {
    const ConfigError err = engine_config_error(dir.path / "m.toml");
    CHECK(err.key() == "[files] servo");
    CHECK(err.line() == test::line_of(text, "servo = "));
    CHECK_THAT(err.what(), Catch::Contains("nope.toml"));
  }
}

namespace {
// The shipped engine file with absolute paths to the shipped files (so a copy in a temp
// folder loads) and `extra` appended.
std::string shipped_text_with(const std::string& extra) { return test::shipped_engine_text() + "\n" + extra; }
}  // namespace

TEST_CASE("engine config: [twin] scales the plant's actuators only, and a bad factor is named", "[engine][config]") {
  test::TempDir dir;
  test::write_file(dir.path / "a.toml", shipped_text_with("[twin]\nvalve_flow_factor = 0.9\nbulk_modulus_factor = 0.7\n"
                                                          "leakage_factor = 1.5\nmoving_mass_factor = 1.2\n"
                                                          "viscous_damping_factor = 2.0\n"));
  const EngineConfig c = load_engine_config(dir.path / "a.toml");
  const EngineConfig s = shipped();
  CHECK(!s.twin_hydraulics);
  REQUIRE(c.twin_hydraulics);
  const HydraulicParams& t = c.plant_hydraulics();
  CHECK(t.valve_rated_flow == Approx(0.9 * s.hydraulics.valve_rated_flow));
  CHECK(t.bulk_modulus == Approx(0.7 * s.hydraulics.bulk_modulus));
  CHECK(t.leakage == Approx(1.5 * s.hydraulics.leakage));
  CHECK(t.moving_mass == Approx(1.2 * s.hydraulics.moving_mass));
  CHECK(t.viscous_damping == Approx(2.0 * s.hydraulics.viscous_damping));
  CHECK(t.piston_area == s.hydraulics.piston_area);
  CHECK(c.hydraulics.valve_rated_flow == s.hydraulics.valve_rated_flow);  // the servo's model is untouched

  const std::string bad = shipped_text_with("[twin]\nleakage_factor = 0.0\n");
  test::write_file(dir.path / "b.toml", bad);
  {
    const ConfigError err = engine_config_error(dir.path / "b.toml");
    CHECK(err.line() == test::line_of(bad, "leakage_factor"));
    CHECK_THAT(err.what(), Catch::Contains("leakage_factor") && Catch::Contains("b.toml"));
  }
  test::write_file(dir.path / "c.toml", shipped_text_with("[twin]\nvalve_gain_factor = 0.9\n"));
  CHECK_THROWS_WITH(load_engine_config(dir.path / "c.toml"), Catch::Contains("valve_gain_factor"));
  // A factor inside (0, 10] whose product is no actuator: 60 000 bar of oil.
  const std::string stiff = shipped_text_with("[twin]\nbulk_modulus_factor = 5.0\n");
  test::write_file(dir.path / "d.toml", stiff);
  {
    const ConfigError err = engine_config_error(dir.path / "d.toml");
    CHECK(err.file() == (dir.path / "d.toml").string());
    CHECK(err.key() == "[twin] bulk_modulus_factor");
    CHECK(err.line() == test::line_of(stiff, "bulk_modulus_factor"));
    CHECK_THAT(err.what(), Catch::Contains("bulk_modulus is 60000 bar"));
  }
}

TEST_CASE("engine: a [twin] of factors 1 runs exactly as no [twin]", "[engine][config]") {
  test::TempDir dir;
  test::write_file(dir.path / "a.toml", shipped_text_with("[twin]\nvalve_flow_factor = 1.0\n"));
  const EngineConfig c = load_engine_config(dir.path / "a.toml");
  REQUIRE(c.twin_hydraulics);
  CHECK(first_difference(c, shipped(), 1) == 0);
  test::write_file(dir.path / "b.toml", shipped_text_with("[twin]\nvalve_flow_factor = 0.99\n"));
  CHECK(first_difference(load_engine_config(dir.path / "b.toml"), shipped(), 1) > 0);  // and 1 % is seen
}

TEST_CASE("engine: tracking on the thesis cases when the twin's actuators differ from the servo's model",
          "[engine][thesis][servo][slow]") {
  // The feedforward inverts the servo's model; here the simulated actuators have a 10 %
  // weaker valve, 30 % softer oil, 50 % more leakage, 20 % more moving mass and twice the
  // damping. The 0.2 mm goal on the washout's real Case 1/2, and the feedforward still worth
  // a factor 5 over PID alone (which, with the weaker valve's lower loop gain, reaches
  // 1.34 / 1.63 mm: at the thesis's figures, not below them).
  test::TempDir dir;
  test::write_file(dir.path / "a.toml", shipped_text_with("[twin]\nvalve_flow_factor = 0.9\nbulk_modulus_factor = 0.7\n"
                                                          "leakage_factor = 1.5\nmoving_mass_factor = 1.2\n"
                                                          "viscous_damping_factor = 2.0\n"));
  const EngineConfig ff = load_engine_config(dir.path / "a.toml");
  EngineConfig pid = ff;
  pid.servo.servo.velocity_feedforward = false;
  pid.servo.servo.force_feedforward = false;
  for (int which : {1, 2}) {
    const CaseRun a = run_case(pid, which);
    const CaseRun b = run_case(ff, which);
    INFO("case " << which << ", mismatched twin: leg error PID alone " << a.max_leg_error * 1e3
                 << " mm, with feedforward " << b.max_leg_error * 1e3 << " mm; position error with feedforward "
                 << b.max_pos_error * 1e3 << " mm, angle " << b.max_angle_error * 180 / M_PI << " deg");
    CHECK(a.errors == 0);
    CHECK(b.errors == 0);
    CHECK(b.max_leg_error < 0.2e-3);
    CHECK(b.max_leg_error < 0.2 * a.max_leg_error);
    CHECK(b.max_leg_error > 1e-6);  // the mismatch is felt: not the nominal model's 0.5 µm
    CHECK(b.max_pos_error < 1.5e-3);
  }
}

TEST_CASE("engine config: the cueing file's gravity must be the platform's", "[engine][config]") {
  // The washout adds gravity back with its own g; the inverse dynamics weighs the platform
  // with the platform's. Two values would leave a constant false specific force.
  std::string cueing = test::read_file(test::config_dir() / "cueing" / "default.toml");
  const auto pos = cueing.find("gravity_mps2 = 9.81");
  REQUIRE(pos != std::string::npos);
  cueing.replace(pos, 19, "gravity_mps2 = 9.80");
  test::TempDir dir;
  test::write_file(dir.path / "cueing.toml", cueing);
  std::string text = shipped_text_with("");
  const std::string from = "\"" + (test::config_dir() / "cueing/default.toml").string() + "\"";
  text.replace(text.find(from), from.size(), "\"" + (dir.path / "cueing.toml").string() + "\"");
  test::write_file(dir.path / "m.toml", text);
  {
    const ConfigError err = engine_config_error(dir.path / "m.toml");
    CHECK(err.file() == (dir.path / "cueing.toml").string());
    CHECK(err.key() == "[reference] gravity_mps2");
    CHECK(err.line() == test::line_of(cueing, "gravity_mps2 = 9.80"));
    CHECK_THAT(err.what(), Catch::Contains("is 9.8") && Catch::Contains("9.81"));
  }
}

TEST_CASE("engine: a heavier, more damped twin piston is felt by the servo", "[engine][servo][slow]") {
  // The load subtracts the nominal piston that the inverse dynamics carries; the plant
  // integrates the twin's. (Subtracting the twin's own M·L̈ + B·L̇ cancelled the change: ×5
  // both moved the error by 0.3 %.)
  test::TempDir dir;
  test::write_file(dir.path / "a.toml", shipped_text_with("[twin]\nmoving_mass_factor = 5.0\nviscous_damping_factor = 5.0\n"));
  const CaseRun nominal = run_case(shipped(), 1);
  const CaseRun heavy = run_case(load_engine_config(dir.path / "a.toml"), 1);
  INFO("leg error with feedforward: nominal " << nominal.max_leg_error * 1e6 << " µm, twin piston ×5 "
                                              << heavy.max_leg_error * 1e6 << " µm");
  CHECK(heavy.max_leg_error > 5.0 * nominal.max_leg_error);
  CHECK(heavy.max_leg_error < 0.2e-3);
}

TEST_CASE("engine: with a stiff onset at 40 rad/s tracking the guard's legs follow the washout to 1e-7 m", "[engine][guard]") {
  // Case 1's acceleration with its steps rounded over 20 ms instead of 0.2 s: the leg jerk
  // reaches ~70 m/s³. A guard that holds the end-of-tick acceleration over the tick lags
  // such a request by ~j·dt/(2ω²) (22 µm): the engine then commanded the FK of the guard's
  // legs, a different motion, on 835 of 20 000 ticks without saying so. Every tick must
  // follow the request, and every tick must command the washout's own motion.
  EngineConfig c = shipped();
  c.plant_enabled = false;
  REQUIRE(c.guard.tracking_frequency == 40.0);
  Engine e(c);
  const SmoothProfile a_x({{0, 0}, {1, 0}, {1, 5}, {5, 5}, {6, 0}}, 0.02);
  HalfCar car(c.vehicle.half_car, c.dt);
  car.reset(10.0);
  double worst_leg = 0.0, worst_jerk = 0.0, prev_a = 0.0;
  long from_legs = 0, guard = 0;
  for (int i = 1; i <= 20000; ++i) {
    const EngineStatus s = e.step(car.step(a_x.value(i * c.dt), 0.0));
    const EngineOutput& o = e.output();
    worst_leg = std::max(worst_leg, (o.legs_command.length - o.legs_desired.length).cwiseAbs().maxCoeff());
    if (i > 1) worst_jerk = std::max(worst_jerk, std::abs(o.legs_desired.acceleration[0] - prev_a) / c.dt);
    prev_a = o.legs_desired.acceleration[0];
    from_legs += (s.flags & kEngineCommandFromLegs) != 0;
    guard += (s.flags & kEngineGuardActive) != 0;
  }
  INFO("largest leg deviation " << worst_leg << " m, leg jerk up to " << worst_jerk << " m/s³, " << from_legs
                                << " ticks commanded from the guard's legs, " << guard << " guard ticks");
  CHECK(worst_jerk > 20.0);  // the onset is stiff
  CHECK(guard == 0);
  CHECK(worst_leg <= 1e-7);
  CHECK(from_legs == 0);
  CHECK(e.command_from_legs_ticks() == 0);
}

TEST_CASE("engine: after a guard action the FK-commanded ticks are flagged and counted, not called guard ticks", "[engine][guard]") {
  // A step the legs cannot follow: the guard limits them (guard_active), then its error
  // decays at the tracking frequency while the engine commands the FK of its legs
  // (kEngineCommandFromLegs on those ticks too), and then the washout's motion again.
  EngineConfig c = shipped();
  c.plant_enabled = false;
  Engine e(c);
  VehicleState v;
  long guard = 0, from_legs = 0, from_legs_not_guard = 0, last_from_legs = 0;
  for (int i = 1; i <= 4000; ++i) {
    v.time = i * c.dt;
    // A square wave of ±20 m/s² in surge, sway and heave at 10 Hz for half a second.
    const double a = i >= 100 && i < 600 ? ((i / 50) % 2 ? 20.0 : -20.0) : 0.0;
    v.a_IVo_V = Vector3(a, a, a);
    const EngineStatus s = e.step(v);
    const bool g = (s.flags & kEngineGuardActive) != 0, l = (s.flags & kEngineCommandFromLegs) != 0;
    guard += g;
    from_legs += l;
    from_legs_not_guard += l && !g;
    if (l) last_from_legs = i;
  }
  INFO(guard << " guard ticks, " << from_legs << " FK-commanded ticks (" << from_legs_not_guard
             << " without a guard action), the last at tick " << last_from_legs);
  CHECK(guard > 0);
  CHECK(from_legs >= guard);
  CHECK(from_legs_not_guard > 0);
  CHECK(e.command_from_legs_ticks() == from_legs);
  CHECK(last_from_legs < 3000);  // the guard's error has decayed: the washout's motion again
  CHECK((e.output().legs_command.length - e.output().legs_desired.length).cwiseAbs().maxCoeff() < 1e-9);
}
