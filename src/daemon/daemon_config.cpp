#include "motioncue/daemon/daemon_config.hpp"

#include "config/readers.hpp"
#include "motioncue/daemon/message_auth.hpp"

#include <stdexcept>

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
                      "realtime_priority", "feedback_channel", "seq_window", "seq_relock_samples", "startup",
                      "interface", "allowed_senders", "allowed_source_ids", "auth_key_file", "command_max_age_s",
                      "receive_buffer_bytes", "audit_log"},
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
  d.feedback_channel = s.optional_string("feedback_channel").value_or(d.feedback_channel);
  d.seq_window = s.optional_integer("seq_window", 1, 1000000000).value_or(int(d.seq_window));
  d.seq_relock_samples = s.optional_integer("seq_relock_samples", 2, 1000).value_or(d.seq_relock_samples);
  if (auto st = s.optional_choice("startup", {"feedback", "park"})) d.startup = *st == "park" ? Startup::Park : Startup::Feedback;
  d.interface = s.optional_string("interface").value_or(d.interface);
  d.allowed_senders = s.optional_strings("allowed_senders").value_or(d.allowed_senders);
  d.allowed_source_ids = s.optional_integers("allowed_source_ids", INT64_MIN, INT64_MAX).value_or(d.allowed_source_ids);
  d.command_max_age = s.optional_number("command_max_age_s", Range::positive()).value_or(d.command_max_age);
  d.receive_buffer_bytes = s.optional_integer("receive_buffer_bytes", 65536, 1 << 30).value_or(d.receive_buffer_bytes);
  // Files named relative to the engine file.
  const auto relative = [&](const std::string& p) {
    return p.empty() || std::filesystem::path(p).is_absolute() ? p : (f.directory() / p).string();
  };
  d.audit_log = relative(s.optional_string("audit_log").value_or(d.audit_log));
  d.auth_key_file = relative(s.optional_string("auth_key_file").value_or(d.auth_key_file));
  if (!d.auth_key_file.empty()) {
    try {
      d.auth_key = read_auth_key_file(d.auth_key_file);
    } catch (const std::runtime_error& e) {
      s.fail("auth_key_file", "is \"" + d.auth_key_file + "\": " + e.what());
    }
  }
  if (auto e = DaemonParams::validate(d, c.engine)) f.fail_field(*e);
  return c;
}

}  // namespace motioncue
