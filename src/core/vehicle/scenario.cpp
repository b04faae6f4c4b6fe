#include "motioncue/vehicle/scenario.hpp"

#include <cmath>

#include "motioncue/smoothstep.hpp"

namespace motioncue {

Scenario profile_scenario(std::string name, double duration, double initial_speed,
                          const std::vector<std::array<double, 2>>& accel,
                          const std::vector<std::array<double, 2>>& yaw_rate, double blend) {
  Scenario s;
  s.name = std::move(name);
  s.manoeuvre = "profile";
  s.duration = duration;
  s.initial_speed = initial_speed;
  const SmoothProfile a(accel, blend), r(yaw_rate, blend);
  s.accel = [a](double t) { return a.value(t); };
  s.yaw_rate = [r](double t) { return r.value(t); };
  return s;
}

Scenario double_lane_change_scenario(std::string name, double duration, double speed, double start,
                                     double lane_offset, double change_length, double hold_length) {
  Scenario s;
  s.name = std::move(name);
  s.manoeuvre = "double_lane_change";
  s.duration = duration;
  s.initial_speed = speed;
  s.accel = [](double) { return 0.0; };
  const double V = speed, h = lane_offset, l = change_length, H = hold_length;
  // The path's curvature y''(x) of the quintic smoothstep y = h·S(x/ℓ) over ℓ.
  const auto curvature = [h, l](double x) { return h * quintic_smoothstep(x, l).acceleration; };
  s.yaw_rate = [=](double t) {
    const double x = V * (t - start);
    if (x <= 0.0) return 0.0;
    if (x < l) return V * curvature(x);
    if (x < l + H) return 0.0;
    if (x < 2 * l + H) return -V * curvature(x - l - H);
    return 0.0;
  };
  return s;
}

Scenario brake_to_stop_scenario(std::string name, double duration, double initial_speed, double start,
                                double deceleration, double onset) {
  // Speed lost: d·(t_release − start) for the trapezoid; release when it equals V0.
  const double t_release = start + initial_speed / deceleration;
  Scenario s = profile_scenario(std::move(name), duration, initial_speed,
                                {{0.0, 0.0}, {start, 0.0}, {start + onset, -deceleration},
                                 {t_release, -deceleration}, {t_release + onset, 0.0}},
                                {{0.0, 0.0}}, std::min(0.2, 0.5 * onset));
  s.manoeuvre = "brake_to_stop";
  return s;
}

ScenarioStates::ScenarioStates(Scenario s, const HalfCarParams& car, double dt)
    : s_(std::move(s)), car_(car, dt), dt_(dt), n_(std::lround(s_.duration / dt)) {
  car_.reset(s_.initial_speed);
}

bool ScenarioStates::next(VehicleState& v) {
  if (i_ >= n_) return false;
  const double t = double(++i_) * dt_;
  v = car_.step(s_.accel(t), s_.yaw_rate(t));
  return true;
}

std::vector<VehicleState> scenario_vehicle_states(const Scenario& s, const HalfCarParams& car_params, double dt) {
  ScenarioStates states(s, car_params, dt);
  std::vector<VehicleState> out;
  out.reserve(states.expected_ticks());
  for (VehicleState v; states.next(v);) out.push_back(v);
  return out;
}

}  // namespace motioncue
