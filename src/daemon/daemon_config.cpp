#include "motioncue/daemon/daemon_config.hpp"

#include "config/readers.hpp"

namespace motioncue {

DaemonConfig load_daemon_config(const std::filesystem::path& engine_file) {
  using io::Range;
  const io::TomlFile f(engine_file);
  DaemonConfig c{io::read_engine(f), DaemonParams{}};
  DaemonParams& d = c.daemon;
  d.park_length = DaemonParams::default_park_length(c.engine);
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
  d.max_accel = s.as("max_accel").optional_number("max_accel_mps2", Range::positive()).value_or(d.max_accel);
  d.max_angular_rate = s.optional_number("max_angular_rate_radps", Range::positive()).value_or(d.max_angular_rate);
  d.max_angular_accel = s.as("max_angular_accel").optional_number("max_angular_accel_radps2", Range::positive()).value_or(d.max_angular_accel);
  d.max_speed = s.optional_number("max_speed_mps", Range::positive()).value_or(d.max_speed);
  d.realtime_priority = s.optional_integer("realtime_priority", 0, 99).value_or(d.realtime_priority);
  if (auto e = DaemonParams::validate(d, c.engine)) f.fail_field(*e);
  return c;
}

}  // namespace motioncue
