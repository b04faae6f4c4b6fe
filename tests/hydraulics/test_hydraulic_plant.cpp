// The six-actuator plant against physics and against itself: linearised natural
// frequency, steady state under load, CVODE against a 1000× tighter reference, the
// fixed-step integrators against CVODE, the energy balance, supply collapse and current
// saturation, statuses for every failure.
#include <catch2/catch.hpp>

#include <cvode/cvode.h>

#include <cstdio>

#include "servo/closed_loop.hpp"
#include "support/test_support.hpp"

using namespace motioncue;

namespace {

const std::vector<test::ReferenceSample>& case1() {
  static const auto r = test::case_reference(test::default_platform(), 1);
  return r;
}

PlantSettings tight(PlantSettings s, double factor = 1e-3) {
  s.relative_tolerance *= factor;
  s.position_tolerance *= factor;
  s.velocity_tolerance *= factor;
  s.pressure_tolerance *= factor;
  s.max_steps_per_period = 20000;
  return s;
}

ServoParams pid_only() {
  ServoParams s = test::default_servo_params();
  s.velocity_feedforward = s.force_feedforward = false;
  return s;
}

test::ClosedLoopResult run(const PlantSettings& s, const ServoParams& servo_params,
                           const std::vector<test::ReferenceSample>& ref = case1(),
                           const HydraulicParams& hp = test::default_hydraulics()) {
  HydraulicPlant plant(hp, s);
  LegServo servo(servo_params, test::default_hydraulics());
  test::ClosedLoopOptions o;
  o.forward_kinematics = false;
  o.record = true;
  return test::run_closed_loop(test::default_platform(), plant, servo, ref, o);
}

struct TraceDiff {
  double length = 0.0, pressure = 0.0;
};
TraceDiff diff(const test::ClosedLoopResult& a, const test::ClosedLoopResult& b) {
  TraceDiff d;
  REQUIRE(a.length.size() == b.length.size());
  for (std::size_t k = 0; k < a.length.size(); ++k) {
    d.length = std::max(d.length, (a.length[k] - b.length[k]).cwiseAbs().maxCoeff());
    d.pressure = std::max(d.pressure, (a.pressure[k] - b.pressure[k]).cwiseAbs().maxCoeff());
  }
  return d;
}

// Ringing of a sampled signal: damped frequency from successive maxima (parabolic
// interpolation), damping from the logarithmic decrement; returns ω_n (rad/s).
double natural_frequency_of(const std::vector<double>& y, double dt, double y_final) {
  std::vector<double> tp, ap;
  for (std::size_t k = 1; k + 1 < y.size(); ++k)
    if (y[k] > y[k - 1] && y[k] >= y[k + 1]) {
      const double a = y[k - 1] - 2 * y[k] + y[k + 1], b = 0.5 * (y[k + 1] - y[k - 1]);
      const double s = a != 0.0 ? -b / a : 0.0;
      tp.push_back((double(k) + s) * dt);
      ap.push_back(y[k] - b * b / (2 * a) - y_final);
    }
  REQUIRE(tp.size() >= 3);
  const double Td = (tp.back() - tp.front()) / double(tp.size() - 1);
  const double wd = 2 * M_PI / Td;
  const double delta = std::log(ap[0] / ap[1]);
  const double zeta = delta / std::sqrt(4 * M_PI * M_PI + delta * delta);
  return wd / std::sqrt(1.0 - zeta * zeta);
}

}  // namespace

TEST_CASE("small current steps at mid-stroke ring at the hydraulic natural frequency", "[hydraulics][plant]") {
  const HydraulicParams& hp = test::default_hydraulics();
  const double wh = hp.natural_frequency();  // √(4βA²/(V_t·M))
  const double mid = 0.5 * (hp.stroke_min + hp.stroke_max);
  for (PlantIntegrator integ : {PlantIntegrator::Cvode, PlantIntegrator::Rk4, PlantIntegrator::Trapezoidal}) {
    for (double sign : {1.0, -1.0}) {
      PlantSettings s;
      s.integrator = integ;
      s.rk4_step = s.trapezoidal_step = 5e-6;
      HydraulicPlant plant(hp, s);
      const LegVector F = LegVector::Constant(1880.0);  // constant load: the static force at neutral
      plant.reset(LegVector::Constant(mid), F);
      const LegVector i = LegVector::Constant(sign * 0.01 * hp.valve_rated_current);
      const double dt = 5e-6;
      std::vector<double> v;
      for (int k = 0; k < 6000; ++k) {
        REQUIRE(plant.step(i, F, hp.supply_pressure, dt) == PlantStatus::Ok);
        v.push_back(sign * plant.leg_velocity()[2]);
      }
      const double v_final = sign * plant.leg_velocity()[2];
      const double wn = natural_frequency_of(v, dt, v_final);
      INFO(to_string(integ) << ": ω_n = " << wn << " rad/s, ω_h = " << wh << " rad/s, error "
                            << 100.0 * (wn / wh - 1.0) << " %");
      CHECK(std::abs(wn / wh - 1.0) < 0.05);
      CHECK(std::abs(wn / wh - 1.0) < 0.01);  // the leakage and damping shift it by 0.2 % only
      if (integ == PlantIntegrator::Cvode && sign > 0)
        std::printf("natural frequency: measured %.2f rad/s, ω_h = %.2f rad/s (%+.3f %%)\n", wn, wh,
                    100.0 * (wn / wh - 1.0));
    }
  }
}

TEST_CASE("coupled load model: the heave mode rings at √(4βA²/(V_t·μ)) of the platform inertia",
          "[hydraulics][plant][coupled]") {
  // With the six equal currents of a symmetric platform at neutral the motion is pure heave,
  // and 1 is an eigenvector of the joint-space inertia M_J: μ = (M_J·1)_i.
  const HydraulicParams& hp = test::default_hydraulics();
  const auto& model = test::default_platform();
  CoupledLoadData d;
  CoupledLoad load;
  REQUIRE(coupled_actuator_load(model, PlatformPose{}, LegVector::Zero(), hp, d, load));
  const Matrix6 MJ = load.inertia + hp.moving_mass * Matrix6::Identity();
  const LegVector ones = LegVector::Ones();
  const LegVector M1 = MJ * ones;
  // 1 is an eigenvector (to the 4-digit rounding of the joint coordinates in the file).
  CHECK((M1 - M1.mean() * ones).norm() < 1e-3 * M1.norm());
  const double mu = M1.mean();
  const double w_heave = std::sqrt(hp.hydraulic_stiffness() / mu);
  PlantSettings s;
  s.load_model = LoadModel::Coupled;
  for (PlantLinearSolver ls : {PlantLinearSolver::Block, PlantLinearSolver::Dense}) {
    s.linear_solver = ls;
    HydraulicPlant plant(hp, s);
    InverseDynamicsData idd;
    InverseDynamicsResult idr;
    inverse_dynamics(model, PlatformMotion{}, {}, idd, idr);
    plant.reset(model.neutral_lengths(), idr.force);
    const LegVector i = LegVector::Constant(0.01 * hp.valve_rated_current);
    std::vector<double> v;
    const double dt = 2e-5;
    for (int k = 0; k < 4000; ++k) {
      REQUIRE(plant.step(i, load, hp.supply_pressure, dt) == PlantStatus::Ok);
      v.push_back(plant.leg_velocity()[0]);
    }
    // All legs move alike (heave).
    CHECK((plant.leg_velocity().array() - plant.leg_velocity()[0]).abs().maxCoeff() <
          2e-3 * std::abs(plant.leg_velocity()[0]));
    const double wn = natural_frequency_of(v, dt, plant.leg_velocity()[0]);
    INFO(to_string(ls) << ": μ = " << mu << " kg per leg, ω = " << wn << " rad/s, predicted " << w_heave);
    CHECK(std::abs(wn / w_heave - 1.0) < 0.05);
    CHECK(wn < 0.5 * hp.natural_frequency());  // the platform's inertia dominates the rod's
  }
}

TEST_CASE("under a constant load the load pressure settles at F/A", "[hydraulics][plant]") {
  const HydraulicParams& hp = test::default_hydraulics();
  const double mid = 0.5 * (hp.stroke_min + hp.stroke_max);
  LegVector F;
  F << 1000.0, 2000.0, 3000.0, 4000.0, 5000.0, -2000.0;
  SECTION("held in position by the servo (integral action supplies the leakage)") {
    for (PlantIntegrator integ : {PlantIntegrator::Cvode, PlantIntegrator::Trapezoidal}) {
      PlantSettings s = tight(PlantSettings{});
      s.integrator = integ;
      HydraulicPlant plant(hp, s);
      PlantState st;
      st.length.setConstant(mid);  // starts with no pressure: the load first pushes the legs
      REQUIRE(plant.reset(st) == PlantStatus::Ok);
      LegServo servo(pid_only(), hp);
      LegState ref;
      ref.length.setConstant(mid);
      servo.reset(ref.length, plant.leg_length());
      for (int k = 0; k < 4000; ++k) {
        const LegVector& i = servo.update(ref, plant.leg_length(), F, hp.supply_pressure, 1e-3);
        REQUIRE(plant.step(i, F, hp.supply_pressure, 1e-3) == PlantStatus::Ok);
      }
      const LegVector P_expected = F / hp.piston_area;
      CHECK((plant.load_pressure() - P_expected).cwiseAbs().maxCoeff() < 1e-6 * P_expected.cwiseAbs().maxCoeff());
      CHECK(plant.leg_velocity().cwiseAbs().maxCoeff() < 1e-8);
      CHECK((plant.leg_length().array() - mid).abs().maxCoeff() < 1e-9);
    }
  }
  SECTION("valve closed: the leakage lets the leg creep, A·P_L = F + B·v with v = −C_l·P_L/A") {
    HydraulicPlant plant(hp, tight(PlantSettings{}));
    PlantState st;
    st.length.setConstant(mid);
    plant.reset(st);
    for (int k = 0; k < 500; ++k) REQUIRE(plant.step(LegVector::Zero(), F, hp.supply_pressure, 1e-3) == PlantStatus::Ok);
    const double A = hp.piston_area, B = hp.viscous_damping, Cl = hp.leakage;
    const LegVector P_ss = F / (A + B * Cl / A);
    const LegVector v_ss = -Cl * P_ss / A;
    CHECK((plant.load_pressure() - P_ss).cwiseAbs().maxCoeff() < 1e-6 * P_ss.cwiseAbs().maxCoeff());
    CHECK((plant.leg_velocity() - v_ss).cwiseAbs().maxCoeff() < 1e-6 * v_ss.cwiseAbs().maxCoeff());
    CHECK(v_ss.cwiseAbs().minCoeff() > 0.0);
  }
}

TEST_CASE("CVODE at the default tolerances against a 1000x tighter reference (Case-1-like run)",
          "[hydraulics][plant][accuracy][slow]") {
  const PlantSettings s = test::default_plant_settings();
  for (const ServoParams& sp : {pid_only(), test::default_servo_params()}) {
    const auto a = run(s, sp), ref = run(tight(s), sp);
    const TraceDiff d = diff(a, ref);
    std::printf("CVODE vs 1000x tighter (%s): leg length %.3g m, load pressure %.3g Pa; %.2f steps, %.2f RHS, "
                "%.2f Jacobians per period (reference %.2f steps)\n",
                sp.velocity_feedforward ? "feedforward" : "PID only", d.length, d.pressure, a.mean_steps, a.mean_rhs,
                a.mean_jacobians, ref.mean_steps);
    CHECK(d.length < 1e-6);
    CHECK(d.length < 2e-7);  // the margin the tolerances were chosen for (docs/hydraulics.md)
    CHECK(d.pressure < 2e3);
    CHECK(a.worst_status == PlantStatus::Ok);
  }
}

TEST_CASE("re-initialising at each current jump is more accurate than integrating across it",
          "[hydraulics][plant][accuracy]") {
  PlantSettings s = test::default_plant_settings();
  const auto ref = run(tight(s), pid_only());
  const double e_reinit = diff(run(s, pid_only()), ref).length;
  s.reinit = ReinitPolicy::Never;
  const double e_never = diff(run(s, pid_only()), ref).length;
  std::printf("leg length error vs reference: re-initialised %.3g m, integrated across the jumps %.3g m\n",
              e_reinit, e_never);
  CHECK(e_never > 5.0 * e_reinit);
  CHECK(e_never > 1e-6);  // above the 1 µm requirement: the error test does not see the jumps
}

TEST_CASE("the three linear solvers give the same solution", "[hydraulics][plant]") {
  const std::vector<test::ReferenceSample> ref(case1().begin(), case1().begin() + 3001);
  PlantSettings s = test::default_plant_settings();
  const auto block = run(s, pid_only(), ref);
  for (PlantLinearSolver ls : {PlantLinearSolver::Dense, PlantLinearSolver::Band}) {
    s.linear_solver = ls;
    const TraceDiff d = diff(run(s, pid_only(), ref), block);
    INFO(to_string(ls) << ": " << d.length << " m, " << d.pressure << " Pa");
    CHECK(d.length < 1e-7);
    CHECK(d.pressure < 1e3);
  }
  s = test::default_plant_settings();
  s.load_model = LoadModel::Coupled;
  const auto cblock = run(s, pid_only(), ref);
  s.linear_solver = PlantLinearSolver::Dense;
  const TraceDiff d = diff(run(s, pid_only(), ref), cblock);
  CHECK(d.length < 1e-7);
  CHECK(d.pressure < 1e3);
}

TEST_CASE("fixed-step integrators against CVODE at tight tolerance (Case-1-like run)",
          "[hydraulics][plant][accuracy][slow]") {
  const PlantSettings cv = tight(test::default_plant_settings(), 1e-2);
  for (const ServoParams& sp : {pid_only(), test::default_servo_params()}) {
    const auto ref = run(cv, sp);
    PlantSettings rk = test::default_plant_settings();
    rk.integrator = PlantIntegrator::Rk4;  // 250 µs
    PlantSettings tr = test::default_plant_settings();
    tr.integrator = PlantIntegrator::Trapezoidal;  // 100 µs
    for (const PlantSettings& s : {rk, tr}) {
      const auto a = run(s, sp);
      const TraceDiff d = diff(a, ref);
      std::printf("%s vs CVODE (%s): leg length %.3g m, load pressure %.3g Pa\n", to_string(s.integrator),
                  sp.velocity_feedforward ? "feedforward" : "PID only", d.length, d.pressure);
      CHECK(d.length < 1e-6);
      CHECK(d.pressure < 1e4);
      CHECK(a.worst_status == PlantStatus::Ok);
    }
  }
}

TEST_CASE("the orifice regularisation changes the answer by less than the solver tolerance",
          "[hydraulics][plant][accuracy][slow]") {
  // Both runs at the reference tolerance, so that only the model differs.
  PlantSettings s = tight(test::default_plant_settings());
  const auto a = run(s, pid_only());
  s.orifice_transition_pressure = 1e2;  // 1 mbar instead of 1 bar
  s.sign_transition_current = 1e-9;     // 1 nA instead of 1.5 µA
  const auto b = run(s, pid_only());
  const TraceDiff d = diff(a, b);
  const PlantSettings def = test::default_plant_settings();
  std::printf("regularisation windows 1 bar / 1.5 uA vs 1 mbar / 1 nA: leg length %.3g m, pressure %.3g Pa\n",
              d.length, d.pressure);
  CHECK(d.length < def.position_tolerance);
  CHECK(d.pressure < def.pressure_tolerance + def.relative_tolerance * 1e6);
}

TEST_CASE("energy: hydraulic power in minus losses equals the work done on the load", "[hydraulics][plant][energy]") {
  // Per leg: P_L·Q_L = A·v·P_L + C_l·P_L² + d/dt(V_t·P_L²/(8β))   (eq. 4.3 × P_L)
  //          A·P_L·v = d/dt(½·M·v²) + B·v² + F·v                  (eq. 4.4 × v)
  // Integrated by Simpson's rule over 20 sub-samples of every 1 ms period (the current is
  // held, the solution smooth within a period), 3 s of the Case-1-like run with PID only.
  const HydraulicParams& hp = test::default_hydraulics();
  for (PlantIntegrator integ : {PlantIntegrator::Cvode, PlantIntegrator::Trapezoidal}) {
    PlantSettings s = test::default_plant_settings();
    s.integrator = integ;
    s.trapezoidal_step = 10e-6;
    HydraulicPlant plant(hp, s);
    LegServo servo(pid_only(), hp);
    const auto& ref = case1();
    plant.reset(ref[0].legs.length, ref[0].force);
    servo.reset(ref[0].legs.length, plant.leg_length());
    const int sub = 20;
    const double dt = 1e-3, h = dt / sub;
    LegVector E_in = LegVector::Zero(), E_leak = LegVector::Zero(), E_damp = LegVector::Zero(),
              W_load = LegVector::Zero(), gross = LegVector::Zero(), volume = LegVector::Zero(),
              volume_mean = LegVector::Zero();
    const PlantState s0 = plant.state();
    for (std::size_t k = 0; k < 3000; ++k) {
      const LegVector& i = servo.update(ref[k].legs, plant.leg_length(), ref[k].force, hp.supply_pressure, dt);
      const LegVector F = reference_actuator_load(ref[k].force, ref[k].legs, hp);
      LegVector pq[sub + 1], leak[sub + 1], damp[sub + 1], fv[sub + 1], q[sub + 1];
      const auto sample = [&](int j) {
        const PlantState& st = plant.state();
        for (Eigen::Index l = 0; l < 6; ++l)  // Q_L of eq. 4.1 at the held current
          q[j][l] = plant.model().load_flow(i[l], st.pressure[l], hp.supply_pressure);
        pq[j] = st.pressure.cwiseProduct(q[j]);
        leak[j] = hp.leakage * st.pressure.cwiseAbs2();
        damp[j] = hp.viscous_damping * st.velocity.cwiseAbs2();
        fv[j] = F.cwiseProduct(st.velocity);
      };
      sample(0);
      for (int j = 1; j <= sub; ++j) {
        REQUIRE(plant.step(i, F, hp.supply_pressure, h) == PlantStatus::Ok);
        sample(j);
        volume_mean += plant.mean_load_flow() * h;
      }
      const auto simpson = [&](const LegVector* f) {
        LegVector acc = f[0] + f[sub];
        for (int j = 1; j < sub; ++j) acc += (j % 2 ? 4.0 : 2.0) * f[j];
        return LegVector(acc * h / 3.0);
      };
      E_in += simpson(pq);
      E_leak += simpson(leak);
      E_damp += simpson(damp);
      W_load += simpson(fv);
      volume += simpson(q);
      LegVector apq[sub + 1];
      for (int j = 0; j <= sub; ++j) apq[j] = pq[j].cwiseAbs();
      gross += simpson(apq);
    }
    const PlantState& s1 = plant.state();
    const LegVector dKE = 0.5 * hp.moving_mass * (s1.velocity.cwiseAbs2() - s0.velocity.cwiseAbs2());
    const LegVector dEc = hp.total_volume / (8.0 * hp.bulk_modulus) * (s1.pressure.cwiseAbs2() - s0.pressure.cwiseAbs2());
    const LegVector residual = E_in - E_leak - E_damp - dKE - dEc - W_load;
    const double rel = (residual.cwiseQuotient(gross)).cwiseAbs().maxCoeff();
    std::printf("energy balance (%s): residual %.3g of the gross hydraulic energy %.4g J (leg 1: in %.4g J, "
                "leakage %.4g J, damping %.4g J, load %.4g J)\n",
                to_string(integ), rel, gross[0], E_in[0], E_leak[0], E_damp[0], W_load[0]);
    CHECK(rel < 1e-4);
    // Each term matters: dropping the smallest one (damping) would break the balance.
    CHECK((E_damp.cwiseQuotient(gross)).cwiseAbs().minCoeff() > 30.0 * rel);
    // The plant's mean flow per period (from continuity) integrates to the same volume.
    CHECK((volume_mean - volume).cwiseAbs().maxCoeff() < 1e-6 * volume.cwiseAbs().maxCoeff() + 1e-12);
  }
}

TEST_CASE("a supply-pressure collapse is reported and the states stay bounded", "[hydraulics][plant][faults]") {
  const HydraulicParams& hp = test::default_hydraulics();
  for (PlantIntegrator integ : {PlantIntegrator::Cvode, PlantIntegrator::Rk4, PlantIntegrator::Trapezoidal}) {
    PlantSettings s = test::default_plant_settings();
    s.integrator = integ;
    HydraulicPlant plant(hp, s);
    LegServo servo(test::default_servo_params(), hp);
    test::ClosedLoopOptions o;
    o.forward_kinematics = false;
    // 210 bar until 2 s, down to 0 over 0.2 s, then nothing: the platform settles on the end stops.
    o.supply_pressure = [&](double t) { return hp.supply_pressure * std::clamp((2.2 - t) / 0.2, 0.0, 1.0); };
    bool low = false, saturated = false, stop = false, finite = true, bounded = true;
    o.hook = [&](std::size_t, const HydraulicPlant& p, const LegServo&) {
      const PlantState& st = p.state();
      finite = finite && st.length.allFinite() && st.velocity.allFinite() && st.pressure.allFinite();
      bounded = bounded && (st.length.array() > hp.stroke_min - 5e-3).all() &&
                (st.length.array() < hp.stroke_max + 5e-3).all() && st.velocity.cwiseAbs().maxCoeff() < 2.0 &&
                st.pressure.cwiseAbs().maxCoeff() < 1.5 * hp.supply_pressure;
      low = low || p.conditions().supply_pressure_low;
      saturated = saturated || p.conditions().pressure_saturated;
      stop = stop || p.conditions().end_stop;
    };
    const auto r = test::run_closed_loop(test::default_platform(), plant, servo, case1(), o);
    INFO(to_string(integ) << ": worst status " << to_string(r.worst_status) << ", " << r.error_periods
                          << " error periods");
    CHECK(finite);
    CHECK(bounded);
    CHECK(low);
    CHECK(saturated);
    CHECK(stop);  // the legs sink onto the lower stops once the supply is gone
    CHECK(r.error_periods == 0);
    CHECK(r.worst_status == PlantStatus::SupplyPressureLow);
    CHECK((plant.leg_length().array() < hp.stroke_min + 1e-3).all());
  }
}

TEST_CASE("current saturation is reported and the states stay bounded", "[hydraulics][plant][faults]") {
  const HydraulicParams& hp = test::default_hydraulics();
  for (PlantIntegrator integ : {PlantIntegrator::Cvode, PlantIntegrator::Rk4, PlantIntegrator::Trapezoidal}) {
    PlantSettings s;
    s.integrator = integ;
    HydraulicPlant plant(hp, s);
    const LegVector F = LegVector::Constant(1880.0);
    plant.reset(LegVector::Constant(1.55), F);
    LegVector i = LegVector::Constant(10.0 * hp.valve_rated_current);  // ten times rated
    i[5] = -i[5];
    bool saw_saturation = false, saw_stop = false;
    double vmax = 0.0;
    for (int k = 0; k < 1000; ++k) {
      const PlantStatus st = plant.step(i, F, hp.supply_pressure, 1e-3);
      REQUIRE(!is_error(st));
      REQUIRE(plant.state().length.allFinite());
      REQUIRE(plant.state().pressure.allFinite());
      saw_saturation = saw_saturation || plant.conditions().current_saturated == 0x3F;
      saw_stop = saw_stop || st == PlantStatus::EndStop || plant.conditions().end_stop;
      vmax = std::max(vmax, plant.leg_velocity().cwiseAbs().maxCoeff());
      CHECK((plant.valve_current().cwiseAbs().array() <= hp.valve_rated_current).all());
    }
    INFO(to_string(integ));
    CHECK(saw_saturation);
    CHECK(saw_stop);
    // The rod alone rings at ω_h with little damping: its step response overshoots the valve's
    // speed, but an underdamped second-order response never reaches twice its final value.
    CHECK(vmax > hp.no_load_speed());
    CHECK(vmax < 2.0 * hp.no_load_speed() * 1.02);
    CHECK(std::abs(plant.leg_velocity()[0]) < 1e-3);  // at rest on the stop
    CHECK(plant.leg_length().head<5>().minCoeff() > hp.stroke_max);
    CHECK(plant.leg_length().head<5>().maxCoeff() < hp.stroke_max + 1e-3);  // on the stop, not through it
    CHECK(plant.leg_length()[5] < hp.stroke_min);
    CHECK(plant.leg_length()[5] > hp.stroke_min - 1e-3);
    // Stalled on the stop with the valve open, the valve feeds only the leakage:
    // K·i_max·√(P_s − P_L) = C_l·P_L (eqs. 4.1, 4.3 at v = Ṗ = 0).
    double lo = 0.0, hi = hp.supply_pressure;
    for (int k = 0; k < 100; ++k) {
      const double P = 0.5 * (lo + hi);
      (plant.model().load_flow(hp.valve_rated_current, P, hp.supply_pressure) > hp.leakage * P ? lo : hi) = P;
    }
    CHECK(plant.load_pressure()[0] == Approx(0.5 * (lo + hi)).epsilon(1e-4));
    CHECK(plant.load_pressure()[0] < hp.supply_pressure);
    // A current exactly at i_max (as a servo clips it) counts as saturated too; just below does not.
    plant.step(LegVector::Constant(hp.valve_rated_current), F, hp.supply_pressure, 1e-3);
    CHECK(plant.conditions().current_saturated == 0x3F);
    plant.step(LegVector::Constant(0.999 * hp.valve_rated_current), F, hp.supply_pressure, 1e-3);
    CHECK(plant.conditions().current_saturated == 0);
  }
}

TEST_CASE("invalid inputs and a mismatched step variant are refused without changing the state",
          "[hydraulics][plant][faults]") {
  const HydraulicParams& hp = test::default_hydraulics();
  HydraulicPlant plant(hp);
  plant.reset(LegVector::Constant(1.55), LegVector::Constant(1880.0));
  const PlantState before = plant.state();
  LegVector bad = LegVector::Zero();
  bad[3] = std::nan("");
  CHECK(plant.step(bad, LegVector::Zero(), hp.supply_pressure, 1e-3) == PlantStatus::InvalidInput);
  CHECK(plant.step(LegVector::Zero(), bad, hp.supply_pressure, 1e-3) == PlantStatus::InvalidInput);
  CHECK(plant.step(LegVector::Zero(), LegVector::Zero(), INFINITY, 1e-3) == PlantStatus::InvalidInput);
  CHECK(plant.step(LegVector::Zero(), LegVector::Zero(), hp.supply_pressure, 0.0) == PlantStatus::InvalidInput);
  CHECK(plant.step(LegVector::Zero(), CoupledLoad{}, hp.supply_pressure, 1e-3) == PlantStatus::InvalidInput);
  CHECK(plant.reset(bad, bad) == PlantStatus::InvalidInput);
  CHECK(plant.state().length == before.length);
  CHECK(plant.state().pressure == before.pressure);
  CHECK(plant.time() == 0.0);
  // Coupled plant: a singular (non-positive-definite) inertia is refused too.
  PlantSettings s;
  s.load_model = LoadModel::Coupled;
  HydraulicPlant coupled(hp, s);
  CoupledLoad cl;
  cl.inertia = -100.0 * Matrix6::Identity();
  CHECK(coupled.step(LegVector::Zero(), cl, hp.supply_pressure, 1e-3) == PlantStatus::InvalidInput);
  CHECK(coupled.step(LegVector::Zero(), LegVector::Zero(), hp.supply_pressure, 1e-3) == PlantStatus::InvalidInput);
  // Configuration time: invalid settings throw, naming the key.
  PlantSettings band = s;
  band.linear_solver = PlantLinearSolver::Band;
  CHECK_THROWS_WITH(HydraulicPlant(hp, band), Catch::Contains("linear_solver"));
  HydraulicParams no_area = hp;
  no_area.piston_area = 0.0;
  CHECK_THROWS_WITH(HydraulicPlant(no_area), Catch::Contains("piston_area"));
}

TEST_CASE("the work cap per period gives WorkLimit, the state parked at the period start",
          "[hydraulics][plant][faults]") {
  const HydraulicParams& hp = test::default_hydraulics();
  PlantSettings s;
  s.max_steps_per_period = 1;
  s.initial_step = 1e-7;  // a first step that cannot cover the period
  HydraulicPlant plant(hp, s);
  plant.reset(LegVector::Constant(1.55), LegVector::Constant(1880.0));
  const PlantState before = plant.state();
  const LegVector i = LegVector::Constant(0.5 * hp.valve_rated_current);
  const PlantStatus st = plant.step(i, LegVector::Constant(1880.0), hp.supply_pressure, 1e-3);
  CHECK(st == PlantStatus::WorkLimit);
  CHECK(is_error(st));
  CHECK(plant.state().length == before.length);
  CHECK(plant.state().velocity == before.velocity);
  CHECK(plant.time() == Approx(1e-3));
  CHECK(plant.stats().steps == 1);
}

TEST_CASE("every CVODE return flag maps to a plant status", "[hydraulics][plant]") {
  CHECK(plant_status_from_cvode_flag(CV_SUCCESS) == PlantStatus::Ok);
  CHECK(plant_status_from_cvode_flag(CV_TSTOP_RETURN) == PlantStatus::Ok);
  CHECK(plant_status_from_cvode_flag(CV_TOO_MUCH_WORK) == PlantStatus::WorkLimit);
  CHECK(plant_status_from_cvode_flag(CV_TOO_MUCH_ACC) == PlantStatus::AccuracyNotReached);
  CHECK(plant_status_from_cvode_flag(CV_ERR_FAILURE) == PlantStatus::ErrorTestFailure);
  CHECK(plant_status_from_cvode_flag(CV_CONV_FAILURE) == PlantStatus::ConvergenceFailure);
  CHECK(plant_status_from_cvode_flag(CV_LSETUP_FAIL) == PlantStatus::LinearSolverFailure);
  CHECK(plant_status_from_cvode_flag(CV_LSOLVE_FAIL) == PlantStatus::LinearSolverFailure);
  CHECK(plant_status_from_cvode_flag(CV_RHSFUNC_FAIL) == PlantStatus::RhsFailure);
  CHECK(plant_status_from_cvode_flag(CV_REPTD_RHSFUNC_ERR) == PlantStatus::RhsFailure);
  CHECK(plant_status_from_cvode_flag(CV_ILL_INPUT) == PlantStatus::SolverFailure);
  // Every negative flag of cvode.h (−1 … −32, −99) is an error status.
  for (int flag = -1; flag >= -32; --flag) CHECK(is_error(plant_status_from_cvode_flag(flag)));
  CHECK(is_error(plant_status_from_cvode_flag(CV_UNRECOGNIZED_ERR)));
  CHECK(plant_status_from_cvode_flag(CV_WARNING) == PlantStatus::Ok);
}

TEST_CASE("solver statistics are reported per period", "[hydraulics][plant]") {
  const HydraulicParams& hp = test::default_hydraulics();
  const LegVector F = LegVector::Constant(1880.0);
  for (PlantIntegrator integ : {PlantIntegrator::Cvode, PlantIntegrator::Rk4, PlantIntegrator::Trapezoidal}) {
    PlantSettings s;
    s.integrator = integ;
    HydraulicPlant plant(hp, s);
    plant.reset(LegVector::Constant(1.55), F);
    for (int k = 0; k < 10; ++k)
      plant.step(LegVector::Constant((k % 2 ? 0.2 : -0.2) * hp.valve_rated_current), F, hp.supply_pressure, 1e-3);
    const PlantStats& st = plant.stats();
    INFO(to_string(integ));
    if (integ == PlantIntegrator::Cvode) {
      CHECK(st.steps >= 1);
      CHECK(st.rhs_evaluations >= st.steps);
      CHECK(st.jacobian_evaluations >= 1);
      CHECK(st.reinitialised);
      CHECK(st.first_step > 0.0);
      CHECK(st.last_step > 0.0);
    } else if (integ == PlantIntegrator::Rk4) {
      CHECK(st.steps == 4);
      CHECK(st.rhs_evaluations == 16);
    } else {
      CHECK(st.steps == 10);
      CHECK(st.rhs_evaluations == 10);
      CHECK(st.jacobian_evaluations == 10);
    }
  }
}
