#include "servo/closed_loop.hpp"

#include <algorithm>
#include <cmath>

#include "motioncue/config/hydraulic_config.hpp"
#include "motioncue/config/servo_config.hpp"
#include "motioncue/kinematics/forward_kinematics.hpp"
#include "support/test_support.hpp"

namespace motioncue::test {

namespace {
int severity(PlantStatus s) {
  const int v = static_cast<int>(s);
  return v < 0 ? 100 - v : v;  // errors above warnings
}
}  // namespace

const HydraulicParams& default_hydraulics() {
  static const HydraulicParams p = load_hydraulic_params(config_dir() / "platforms" / "default.toml");
  return p;
}
const ServoParams& default_servo_params() {
  static const ServoParams p = load_servo_config(config_dir() / "servo" / "default.toml").servo;
  return p;
}
const PlantSettings& default_plant_settings() {
  static const PlantSettings p = load_servo_config(config_dir() / "servo" / "default.toml").plant;
  return p;
}

ClosedLoopResult run_closed_loop(const PlatformModel& model, HydraulicPlant& plant, LegServo& servo,
                                 const std::vector<ReferenceSample>& ref, const ClosedLoopOptions& o) {
  ClosedLoopResult res;
  if (ref.size() < 2) return res;
  const HydraulicParams& hp = plant.params();
  const bool coupled = plant.settings().load_model == LoadModel::Coupled;
  plant.reset(ref[0].legs.length, ref[0].force);
  servo.reset(ref[0].legs.length, plant.leg_length());
  CapacityMonitor monitor(hp);
  ForwardKinematicsTracker fk(model);
  fk.reset(ref[0].motion.pose);
  CoupledLoadData cdata;
  CoupledLoad cload;
  PlatformPose actual = ref[0].motion.pose;
  double sum_sq = 0.0;
  long n_err = 0;
  double sum_steps = 0.0, sum_rhs = 0.0, sum_jac = 0.0;
  for (std::size_t k = 0; k + 1 < ref.size(); ++k) {
    const double t = double(k) * o.dt;
    const LegVector L = plant.leg_length();
    const LegVector e = ref[k].legs.length - L;
    res.max_leg_error_per_leg = res.max_leg_error_per_leg.cwiseMax(e.cwiseAbs());
    sum_sq += e.squaredNorm();
    n_err += 6;
    if (o.forward_kinematics || coupled) {
      const FkResult r = fk.solve(L, actual);
      if (r.ok()) {
        res.max_position_error =
            std::max(res.max_position_error, (actual.p_NoPo_B - ref[k].motion.pose.p_NoPo_B).norm());
        const Matrix3 dR = ref[k].motion.pose.R_BP.transpose() * actual.R_BP;
        res.max_angle_error =
            std::max(res.max_angle_error, std::acos(std::clamp(0.5 * (dR.trace() - 1.0), -1.0, 1.0)));
      } else {
        ++res.fk_failures;
      }
    }
    const double Ps = o.supply_pressure ? o.supply_pressure(t) : hp.supply_pressure;
    const LegVector& i = servo.update(ref[k].legs, L, ref[k].force, Ps, o.dt);
    PlantStatus st;
    if (!coupled) {
      st = plant.step(i, reference_actuator_load(ref[k].force, ref[k].legs, hp), Ps, o.dt);
    } else {
      coupled_actuator_load(model, actual, plant.leg_velocity(), hp, cdata, cload);
      st = plant.step(i, cload, Ps, o.dt);
    }
    if (severity(st) > severity(res.worst_status)) res.worst_status = st;
    if (is_error(st)) ++res.error_periods;
    else if (st != PlantStatus::Ok) ++res.warning_periods;
    monitor.record(plant.mean_load_flow(), plant.load_pressure(), Ps, servo.saturated(), o.dt);
    const PlantStats& s = plant.stats();
    sum_steps += double(s.steps);
    sum_rhs += double(s.rhs_evaluations);
    sum_jac += double(s.jacobian_evaluations);
    res.max_steps = std::max(res.max_steps, s.steps);
    if (o.record) {
      res.length.push_back(plant.leg_length());
      res.pressure.push_back(plant.load_pressure());
      res.current.push_back(i);
      res.velocity.push_back(plant.leg_velocity());
    }
    if (o.hook) o.hook(k, plant, servo);
  }
  const double periods = double(ref.size() - 1);
  res.max_leg_error = res.max_leg_error_per_leg.maxCoeff();
  res.rms_leg_error = std::sqrt(sum_sq / double(n_err));
  res.capacity = monitor.report();
  res.mean_steps = sum_steps / periods;
  res.mean_rhs = sum_rhs / periods;
  res.mean_jacobians = sum_jac / periods;
  return res;
}

}  // namespace motioncue::test
