#pragma once
/// \file
/// Scripted drives for the built-in half-car: a manoeuvre gives the forward acceleration
/// a_x(t) and the yaw rate r(t) (both C¹ or smoother, docs/vehicle.md), with a duration and
/// an initial speed. Offline (allocates); loaded from config/scenarios/*.toml by
/// io/scenario_config.hpp.

#include <functional>
#include <string>
#include <vector>

#include "motioncue/vehicle/half_car.hpp"
#include "motioncue/vehicle/smooth_profile.hpp"
#include "motioncue/vehicle/vehicle_state_source.hpp"

namespace motioncue {

struct Scenario {
  std::string name;
  std::string description;
  std::string manoeuvre;       ///< "profile", "double_lane_change" or "brake_to_stop"
  double duration = 20.0;      ///< s
  double initial_speed = 0.0;  ///< m/s
  std::function<double(double)> accel;     ///< a_x(t), m/s²
  std::function<double(double)> yaw_rate;  ///< r(t), rad/s (positive turns left)
};

/// Breakpoint profiles (a repeated time is a step), corners rounded over `blend` s.
Scenario profile_scenario(std::string name, double duration, double initial_speed,
                          const std::vector<std::array<double, 2>>& accel,
                          const std::vector<std::array<double, 2>>& yaw_rate, double blend);

/// A double lane change at constant speed: the path y(s) = h·S(s/ℓ) (quintic smoothstep,
/// continuous curvature) over `change_length`, held for `hold_length`, and back; the yaw
/// rate is r = V·y''(s) with s = V·(t − start).
Scenario double_lane_change_scenario(std::string name, double duration, double speed, double start,
                                     double lane_offset, double change_length, double hold_length);

/// A hard brake from `initial_speed` to standstill: the deceleration builds up over
/// `onset`, is held, and is released over `onset` as the car stops.
Scenario brake_to_stop_scenario(std::string name, double duration, double initial_speed, double start,
                                double deceleration, double onset);

/// The vehicle states of a scenario sampled every dt (s) through the half-car, the first at
/// t = dt: round(duration/dt) of them, one per next().
class ScenarioStates final : public VehicleStateSource {
 public:
  ScenarioStates(Scenario s, const HalfCarParams& car, double dt);
  bool next(VehicleState& v) override;
  std::size_t expected_ticks() const override { return std::size_t(n_); }

 private:
  Scenario s_;
  HalfCar car_;
  double dt_;
  long n_, i_ = 0;
};

/// All of ScenarioStates' states at once (a short drive; replay streams them instead).
std::vector<VehicleState> scenario_vehicle_states(const Scenario& s, const HalfCarParams& car, double dt);

}  // namespace motioncue
