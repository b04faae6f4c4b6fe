#include "motioncue/daemon/daemon_params.hpp"

#include "../io/toml_reader.hpp"

namespace motioncue {

std::optional<ParamError> DaemonParams::validate(const DaemonParams& d, const EngineConfig& e) {
  using detail::fmt;
  const auto& lim = e.platform.limits;
  const double lo = lim.leg_length_min + e.guard.stroke_margin, hi = lim.leg_length_max - e.guard.stroke_margin;
  for (const auto& [key, v] : {std::pair<const char*, const std::string*>{"lcm_url", &d.lcm_url},
                               {"vehicle_channel", &d.vehicle_channel}, {"actuator_channel", &d.actuator_channel},
                               {"status_channel", &d.status_channel}, {"command_channel", &d.command_channel}})
    if (v->empty()) return ParamError{std::string("daemon.") + key, "is empty"};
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
          return ParamError{std::string("daemon.") + ch[i].first,
                            "is \"" + *ch[i].second + "\", the same as " + ch[j].first + "; the four channels must differ"};
  }
  if (!(d.status_rate > 0.0 && d.status_rate <= 1.0 / e.dt))
    return ParamError{"daemon.status_rate_Hz", "is " + fmt(d.status_rate) + "; must be in (0, " + fmt(1.0 / e.dt) + "]"};
  // A ramp's peak velocity (1.875·ΔL/T) and acceleration (5.77·ΔL/T²) must be within the
  // limits: the engage ramp spans park → neutral, the park ramp may start anywhere in the
  // usable stroke.
  const auto t_min = [&](double dL) {
    return std::max(1.875 * dL / lim.leg_velocity_max, std::sqrt(5.78 * dL / lim.leg_acceleration_max));
  };
  double neutral_distance = 0.0;
  {
    const PlatformModel m(e.platform);
    neutral_distance = (m.neutral_lengths().array() - d.park_length).abs().maxCoeff();
  }
  const double t_engage = t_min(neutral_distance), t_park = t_min(hi - lo);
  if (!(d.engage_time >= t_engage && d.engage_time <= 60.0))
    return ParamError{"daemon.engage_time_s", "is " + fmt(d.engage_time) + "; must be in [" + fmt(t_engage) +
                                                  ", 60] s (park to neutral within the leg velocity and acceleration limits)"};
  if (!(d.park_time >= t_park && d.park_time <= 60.0))
    return ParamError{"daemon.park_time_s", "is " + fmt(d.park_time) + "; must be in [" + fmt(t_park) +
                                                ", 60] s (from anywhere in the stroke within the limits)"};
  if (!(d.park_length >= lo && d.park_length <= hi))
    return ParamError{"daemon.park_length_m", "is " + fmt(d.park_length) + "; must be within the usable stroke [" + fmt(lo) + ", " + fmt(hi) + "] m"};
  if (!(d.input_fade_after > 0.0 && d.input_fade_after < d.input_park_after))
    return ParamError{"daemon.input_fade_after_s", "is " + fmt(d.input_fade_after) + "; must be > 0 and < input_park_after_s (" + fmt(d.input_park_after) + ")"};
  if (!(d.input_fade_time > 0.0 && d.input_fade_time <= 10.0))
    return ParamError{"daemon.input_fade_time_s", "is " + fmt(d.input_fade_time) + "; must be in (0, 10] s"};
  if (!(d.input_park_after <= 60.0))
    return ParamError{"daemon.input_park_after_s", "is " + fmt(d.input_park_after) + "; must be <= 60 s"};
  if (!(d.deadline_misses_to_fault >= 1))
    return ParamError{"daemon.deadline_misses_to_fault", "is " + std::to_string(d.deadline_misses_to_fault) + "; must be >= 1"};
  if (!(d.engine_errors_to_fault >= 1))
    return ParamError{"daemon.engine_errors_to_fault", "is " + std::to_string(d.engine_errors_to_fault) + "; must be >= 1"};
  if (!(d.realtime_priority >= 0 && d.realtime_priority <= 99))
    return ParamError{"daemon.realtime_priority", "is " + std::to_string(d.realtime_priority) + "; must be in [0, 99] (0: do not ask)"};
  return std::nullopt;
}

DaemonParams load_daemon_params(const std::filesystem::path& engine_file, const EngineConfig& engine) {
  using io::Range;
  io::TomlFile f(engine_file);
  DaemonParams d;
  d.park_length = engine.platform.limits.leg_length_min + engine.guard.stroke_margin + 0.005;
  auto s = f.section("daemon",
                     {"lcm_url", "vehicle_channel", "actuator_channel", "status_channel", "command_channel",
                      "status_rate_Hz", "engage_time_s", "park_time_s", "park_length_m", "input_fade_after_s",
                      "input_fade_time_s", "input_park_after_s", "deadline_misses_to_fault", "engine_errors_to_fault",
                      "max_accel_mps2", "max_angular_rate_radps", "max_angular_accel_radps2", "max_speed_mps",
                      "realtime_priority"},
                     /*required=*/false);
  d.lcm_url = s.optional_string("lcm_url").value_or(d.lcm_url);
  d.vehicle_channel = s.optional_string("vehicle_channel").value_or(d.vehicle_channel);
  d.actuator_channel = s.optional_string("actuator_channel").value_or(d.actuator_channel);
  d.status_channel = s.optional_string("status_channel").value_or(d.status_channel);
  d.command_channel = s.optional_string("command_channel").value_or(d.command_channel);
  d.status_rate = s.optional_number("status_rate_Hz", Range::positive()).value_or(d.status_rate);
  d.engage_time = s.optional_number("engage_time_s", Range::positive()).value_or(d.engage_time);
  d.park_time = s.optional_number("park_time_s", Range::positive()).value_or(d.park_time);
  d.park_length = s.optional_number("park_length_m", Range::positive()).value_or(d.park_length);
  d.input_fade_after = s.optional_number("input_fade_after_s", Range::positive()).value_or(d.input_fade_after);
  d.input_fade_time = s.optional_number("input_fade_time_s", Range::positive()).value_or(d.input_fade_time);
  d.input_park_after = s.optional_number("input_park_after_s", Range::positive()).value_or(d.input_park_after);
  d.deadline_misses_to_fault = s.optional_integer("deadline_misses_to_fault", 1, 1000000).value_or(d.deadline_misses_to_fault);
  d.engine_errors_to_fault = s.optional_integer("engine_errors_to_fault", 1, 1000000).value_or(d.engine_errors_to_fault);
  d.max_accel = s.optional_number("max_accel_mps2", Range::positive()).value_or(d.max_accel);
  d.max_angular_rate = s.optional_number("max_angular_rate_radps", Range::positive()).value_or(d.max_angular_rate);
  d.max_angular_accel = s.optional_number("max_angular_accel_radps2", Range::positive()).value_or(d.max_angular_accel);
  d.max_speed = s.optional_number("max_speed_mps", Range::positive()).value_or(d.max_speed);
  d.realtime_priority = s.optional_integer("realtime_priority", 0, 99).value_or(d.realtime_priority);
  if (auto e = DaemonParams::validate(d, engine)) {
    const std::string key = e->key.substr(e->key.find('.') + 1);
    f.fail(f.line_of("daemon", key), "[daemon] " + key, e->message);
  }
  return d;
}

}  // namespace motioncue
