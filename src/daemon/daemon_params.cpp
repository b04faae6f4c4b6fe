#include "motioncue/daemon/daemon_params.hpp"


#include <arpa/inet.h>

#include <algorithm>
#include <cmath>

namespace motioncue {

std::optional<ParamError> DaemonParams::validate(const DaemonParams& d, const EngineParams& e) {
  using detail::fmt;
  const auto& lim = e.platform.limits;
  const double lo = e.guard.usable_stroke_min(lim), hi = e.guard.usable_stroke_max(lim);
  for (const auto& [key, v] : {std::pair<const char*, const std::string*>{"lcm_url", &d.lcm_url},
                               {"vehicle_channel", &d.vehicle_channel}, {"actuator_channel", &d.actuator_channel},
                               {"status_channel", &d.status_channel}, {"command_channel", &d.command_channel},
                               {"feedback_channel", &d.feedback_channel}})
    if (v->empty()) return ParamError{key, "is empty"};
  {
    // Five channels, five message types: one name for two would feed the daemon its own
    // output (or the vehicle's states to a subscriber of commands).
    const std::pair<const char*, const std::string*> ch[5] = {{"vehicle_channel", &d.vehicle_channel},
                                                              {"actuator_channel", &d.actuator_channel},
                                                              {"status_channel", &d.status_channel},
                                                              {"command_channel", &d.command_channel},
                                                              {"feedback_channel", &d.feedback_channel}};
    for (int i = 0; i < 5; ++i)
      for (int j = 0; j < i; ++j)
        if (*ch[i].second == *ch[j].second)
          return ParamError{ch[i].first,
                            "is \"" + *ch[i].second + "\", the same as " + ch[j].first + "; the five channels must differ"};
    // LCM's short-message header carries the channel NUL-terminated in at most 63 bytes.
    for (const auto& [key, v] : ch)
      if (v->size() > 63 || v->find('\0') != std::string::npos)
        return ParamError{key, "is \"" + *v + "\" (" + std::to_string(v->size()) + " bytes); must be at most 63 bytes"};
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
  if (!(d.seq_window >= 1 && d.seq_window <= 1000000000))
    return ParamError{"seq_window", "is " + std::to_string(d.seq_window) + "; must be in [1, 1e9] samples"};
  if (!(d.seq_relock_samples >= 2 && d.seq_relock_samples <= 1000))
    return ParamError{"seq_relock_samples", "is " + std::to_string(d.seq_relock_samples) + "; must be in [2, 1000]"};
  if (d.interface.empty() || d.interface.size() >= 16)
    return ParamError{"interface", "is \"" + d.interface + "\"; must be an interface name (1 to 15 characters, e.g. \"lo\")"};
  for (const std::string& a : d.allowed_senders)
    if (a != "local" && !parse_ipv4_network(a))
      return ParamError{"allowed_senders", "holds \"" + a + "\"; each must be \"local\" (this host's addresses), an IPv4 address \"a.b.c.d\" or a network \"a.b.c.d/n\" (n in [0, 32])"};
  if (!d.auth_key_file.empty() && !(d.auth_key.size() >= 32 && d.auth_key.size() <= 64))
    return ParamError{"auth_key_file", "holds a key of " + std::to_string(d.auth_key.size()) + " bytes; must be 32 to 64 bytes (64 to 128 hex digits)"};
  if (!(d.command_max_age > 0.0 && d.command_max_age <= 3600.0))
    return ParamError{"command_max_age", "is " + fmt(d.command_max_age) + "; must be in (0, 3600] s"};
  if (!(d.receive_buffer_bytes >= 65536 && d.receive_buffer_bytes <= (1 << 30)))
    return ParamError{"receive_buffer_bytes", "is " + std::to_string(d.receive_buffer_bytes) + "; must be in [65536, 2^30]"};
  return std::nullopt;
}

std::optional<Ipv4Network> parse_ipv4_network(const std::string& text) {
  const std::size_t slash = text.find('/');
  const std::string addr = text.substr(0, slash);
  in_addr a{};
  if (addr.empty() || inet_pton(AF_INET, addr.c_str(), &a) != 1) return std::nullopt;
  int bits = 32;
  if (slash != std::string::npos) {
    const std::string n = text.substr(slash + 1);
    if (n.empty() || n.size() > 2 || n.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
    bits = std::stoi(n);
    if (bits > 32) return std::nullopt;
  }
  Ipv4Network net;
  net.address = ntohl(a.s_addr);
  net.mask = bits == 0 ? 0u : ~std::uint32_t(0) << (32 - bits);
  return net;
}

}  // namespace motioncue
