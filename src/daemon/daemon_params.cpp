#include "motioncue/daemon/daemon_params.hpp"


#include <algorithm>
#include <cmath>

namespace motioncue {

std::optional<ParamError> DaemonParams::validate(const DaemonParams& d, const EngineParams& e) {
  using detail::fmt;
  const auto& lim = e.platform.limits;
  const double lo = e.guard.usable_stroke_min(lim), hi = e.guard.usable_stroke_max(lim);
  for (const auto& [key, v] : {std::pair<const char*, const std::string*>{"lcm_url", &d.lcm_url},
                               {"vehicle_channel", &d.vehicle_channel}, {"actuator_channel", &d.actuator_channel},
                               {"status_channel", &d.status_channel}, {"command_channel", &d.command_channel}})
    if (v->empty()) return ParamError{key, "is empty"};
  {
    // Four channels, four message types: one name for two would feed the daemon its own
    // output (or the vehicle's states to a subscriber of commands).
    const std::pair<const char*, const std::string*> ch[4] = {{"vehicle_channel", &d.vehicle_channel},
                                                              {"actuator_channel", &d.actuator_channel},
                                                              {"status_channel", &d.status_channel},
                                                              {"command_channel", &d.command_channel}};
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < i; ++j)
        if (*ch[i].second == *ch[j].second)
          return ParamError{ch[i].first,
                            "is \"" + *ch[i].second + "\", the same as " + ch[j].first + "; the four channels must differ"};
  }
  if (!(d.status_rate > 0.0 && d.status_rate <= 1.0 / e.dt))
    return ParamError{"status_rate", "is " + fmt(d.status_rate) + "; must be in (0, " + fmt(1.0 / e.dt) + "]"};
  // A ramp's peak velocity (1.875·ΔL/T) and acceleration (5.77·ΔL/T²) must be within the
  // limits: the engage ramp spans park → neutral, the park ramp may start anywhere in the
  // usable stroke.
  const auto t_min = [&](double dL) {
    return std::max(1.875 * dL / lim.leg_velocity_max, std::sqrt(5.78 * dL / lim.leg_acceleration_max));
  };
  double neutral_distance = 0.0;
  for (std::size_t i = 0; i < kLegs; ++i)
    neutral_distance = std::max(neutral_distance, std::abs(neutral_leg(e.platform, i).norm() - d.park_length));
  const double t_engage = t_min(neutral_distance), t_park = t_min(hi - lo);
  if (!(d.engage_time >= t_engage && d.engage_time <= 60.0))
    return ParamError{"engage_time", "is " + fmt(d.engage_time) + "; must be in [" + fmt(t_engage) +
                                                  ", 60] s (park to neutral within the leg velocity and acceleration limits)"};
  if (!(d.park_time >= t_park && d.park_time <= 60.0))
    return ParamError{"park_time", "is " + fmt(d.park_time) + "; must be in [" + fmt(t_park) +
                                                ", 60] s (from anywhere in the stroke within the limits)"};
  if (!(d.park_length >= lo && d.park_length <= hi))
    return ParamError{"park_length", "is " + fmt(d.park_length) + "; must be within the usable stroke [" + fmt(lo) + ", " + fmt(hi) + "] m"};
  if (!(d.input_fade_after > 0.0 && d.input_fade_after < d.input_park_after))
    return ParamError{"input_fade_after", "is " + fmt(d.input_fade_after) + "; must be > 0 and < input_park_after_s (" + fmt(d.input_park_after) + ")"};
  if (!(d.input_fade_time > 0.0 && d.input_fade_time <= 10.0))
    return ParamError{"input_fade_time", "is " + fmt(d.input_fade_time) + "; must be in (0, 10] s"};
  if (!(d.input_park_after <= 60.0))
    return ParamError{"input_park_after", "is " + fmt(d.input_park_after) + "; must be <= 60 s"};
  if (!(d.deadline_misses_to_fault >= 1))
    return ParamError{"deadline_misses_to_fault", "is " + std::to_string(d.deadline_misses_to_fault) + "; must be >= 1"};
  if (!(d.engine_errors_to_fault >= 1))
    return ParamError{"engine_errors_to_fault", "is " + std::to_string(d.engine_errors_to_fault) + "; must be >= 1"};
  if (!(d.realtime_priority >= 0 && d.realtime_priority <= 99))
    return ParamError{"realtime_priority", "is " + std::to_string(d.realtime_priority) + "; must be in [0, 99] (0: do not ask)"};
  return std::nullopt;
}

}  // namespace motioncue
