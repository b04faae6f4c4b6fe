// Tracking on the thesis's cases (4.3): the Case-1-like and Case-2-like trajectories with
// the inverse-dynamics load on the default platform, servo + plant + forward kinematics.
// The thesis reports leg-length errors below 2 mm (Case 1) and 1.6 mm (Case 2) with PID
// alone, pose errors below 1.5 mm and 0.15°; with feedforward the goal is 0.2 mm.
#include <catch2/catch.hpp>

#include <cstdio>

#include "servo/closed_loop.hpp"
#include "support/test_support.hpp"

using namespace motioncue;

namespace {

const std::vector<test::ReferenceSample>& reference(int which) {
  static const auto c1 = test::case_reference(test::default_platform(), 1);
  static const auto c2 = test::case_reference(test::default_platform(), 2);
  return which == 1 ? c1 : c2;
}

test::ClosedLoopResult track(int which, bool feedforward, LoadModel lm,
                             const HydraulicParams& plant_params = test::default_hydraulics()) {
  ServoParams sp = test::default_servo_params();
  sp.velocity_feedforward = sp.force_feedforward = feedforward;
  PlantSettings ps = test::default_plant_settings();
  ps.load_model = lm;
  HydraulicPlant plant(plant_params, ps);
  LegServo servo(sp, test::default_hydraulics());  // the servo always uses the nominal model
  return test::run_closed_loop(test::default_platform(), plant, servo, reference(which), {});
}

}  // namespace

TEST_CASE("the synthetic cases look like the thesis's", "[servo][tracking]") {
  for (int which : {1, 2}) {
    const auto& ref = reference(which);
    double x_max = 0, pitch_min = 0, pitch_rate = 0, yaw_max = 0;
    bool in_ws = true;
    for (const auto& s : ref) {
      const Vector6 q = s.motion.pose.xyzrpy();
      x_max = std::max(x_max, q[0]);
      pitch_min = std::min(pitch_min, q[4]);
      pitch_rate = std::max(pitch_rate, std::abs(s.motion.twist[4]));
      yaw_max = std::max(yaw_max, q[5]);
      in_ws = in_ws && (s.legs.length.array() > 1.30).all() && (s.legs.length.array() < 1.80).all();
    }
    CHECK(x_max == Approx(0.11).epsilon(1e-6));
    CHECK(pitch_min * 180 / M_PI == Approx(-11.0).epsilon(1e-6));
    CHECK(pitch_rate * 180 / M_PI < 3.0 + 1e-6);
    CHECK(yaw_max * 180 / M_PI == Approx(which == 2 ? 4.0 : 0.0).margin(1e-9));
    CHECK(in_ws);
    // Smooth: the reference leg accelerations are continuous (no jumps between samples).
    double jump = 0.0;
    for (std::size_t k = 1; k < ref.size(); ++k)
      jump = std::max(jump, (ref[k].legs.acceleration - ref[k - 1].legs.acceleration).cwiseAbs().maxCoeff());
    CHECK(jump < 0.01);  // m/s² per ms
  }
}

TEST_CASE("tracking on the Case-1-like and Case-2-like runs, PID alone and with feedforward",
          "[servo][tracking][slow]") {
  const double thesis[3] = {0.0, 2e-3, 1.6e-3};
  for (LoadModel lm : {LoadModel::Reference, LoadModel::Coupled}) {
    for (int which : {1, 2}) {
      const auto pid = track(which, false, lm), ff = track(which, true, lm);
      std::printf("tracking, Case %d, %s load: leg-length error PID %.3f mm, with feedforward %.4f mm "
                  "(thesis %.1f mm with PID); pose error PID %.3f mm / %.4f deg, feedforward %.4f mm / %.5f deg\n",
                  which, to_string(lm), pid.max_leg_error * 1e3, ff.max_leg_error * 1e3, thesis[which] * 1e3,
                  pid.max_position_error * 1e3, pid.max_angle_error * 180 / M_PI, ff.max_position_error * 1e3,
                  ff.max_angle_error * 180 / M_PI);
      CHECK(pid.max_leg_error < thesis[which]);
      CHECK(ff.max_leg_error < 0.2e-3);
      CHECK(ff.max_leg_error < 0.2 * pid.max_leg_error);  // the feedforward is what buys the accuracy
      CHECK(pid.max_position_error < 1.5e-3);
      CHECK(pid.max_angle_error < 0.15 * M_PI / 180);
      CHECK(pid.worst_status == PlantStatus::Ok);
      CHECK(ff.worst_status == PlantStatus::Ok);
      CHECK(pid.fk_failures == 0);
    }
  }
}

TEST_CASE("feedforward still meets 0.2 mm when the plant differs from the servo's model", "[servo][tracking]") {
  // The feedforward inverts the nominal model; a real actuator differs. Plant: valve gain
  // −10 %, bulk modulus −30 %, leakage +50 %, moving mass +20 %, damping ×2.
  HydraulicParams truth = test::default_hydraulics();
  truth.valve_rated_flow *= 0.9;
  truth.bulk_modulus *= 0.7;
  truth.leakage *= 1.5;
  truth.moving_mass *= 1.2;
  truth.viscous_damping *= 2.0;
  for (int which : {1, 2}) {
    const auto ff = track(which, true, LoadModel::Reference, truth);
    const auto pid = track(which, false, LoadModel::Reference, truth);
    std::printf("tracking, Case %d, mismatched plant: PID %.3f mm, feedforward %.4f mm\n", which,
                pid.max_leg_error * 1e3, ff.max_leg_error * 1e3);
    CHECK(ff.max_leg_error < 0.2e-3);
    CHECK(pid.max_leg_error < 2e-3);
  }
}

TEST_CASE("the fixed-step integrators track like CVODE", "[servo][tracking]") {
  for (PlantIntegrator integ : {PlantIntegrator::Rk4, PlantIntegrator::Trapezoidal}) {
    ServoParams sp = test::default_servo_params();
    sp.velocity_feedforward = sp.force_feedforward = false;
    PlantSettings ps = test::default_plant_settings();
    ps.integrator = integ;
    HydraulicPlant plant(test::default_hydraulics(), ps);
    LegServo servo(sp, test::default_hydraulics());
    const auto r = test::run_closed_loop(test::default_platform(), plant, servo, reference(1), {});
    const auto c = track(1, false, LoadModel::Reference);
    CHECK(r.max_leg_error == Approx(c.max_leg_error).epsilon(1e-3));
  }
}
