#pragma once
/// \file
/// The daemon's own settings: transport, access control, motion-base timing, start-up and
/// input checks. The `[daemon]` table of the engine TOML (config/motioncue.toml; keys in
/// docs/config.md).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "motioncue/engine/engine_params.hpp"
#include "motioncue/param_error.hpp"

namespace motioncue {

/// What the daemon commands before it knows where the legs are (docs/daemon.md, Start-up).
enum class Startup : std::uint8_t {
  Feedback,  ///< nothing until actuator_feedback_t gives the actual lengths, then park from there
  Park,      ///< a base that parks itself: nothing until the first ENGAGE (from the park position)
};

struct DaemonParams {
  std::string lcm_url = "udpm://239.255.76.67:7667?ttl=0";
  std::string vehicle_channel = "MOTIONCUE_VEHICLE_STATE";
  std::string actuator_channel = "MOTIONCUE_ACTUATORS";
  std::string status_channel = "MOTIONCUE_STATUS";
  std::string command_channel = "MOTIONCUE_COMMAND";
  std::string feedback_channel = "MOTIONCUE_ACTUATOR_FEEDBACK";
  double status_rate = 50.0;         ///< Hz
  double engage_time = 3.0;          ///< s, park position → neutral (minimum-jerk ramp)
  double park_time = 3.0;            ///< s, current position → park position
  double park_length = 0.0;          ///< m, every leg at park (0: L_min + guard margin + 5 mm)
  double input_fade_after = 0.1;     ///< s without a sane sample: the cue washes to neutral
  double input_fade_time = 1.0;      ///< s, duration of a fade out or in
  double input_park_after = 1.0;     ///< s without a sane sample: FAULT (parks, latches)
  int deadline_misses_to_fault = 20; ///< missed deadlines in a row that park the platform
  int engine_errors_to_fault = 10;   ///< engine error ticks in a row that park the platform
  double max_accel = 50.0;           ///< m/s², a sample beyond is rejected (not clamped)
  double max_angular_rate = 10.0;    ///< rad/s
  double max_angular_accel = 200.0;  ///< rad/s²
  double max_speed = 150.0;          ///< m/s
  int realtime_priority = 80;        ///< SCHED_FIFO priority asked for (0: do not ask)

  // Sessions and sequences (docs/daemon.md, Input checks).
  std::int64_t seq_window = 1000;    ///< samples: a seq further ahead of the last accepted one is rejected
  int seq_relock_samples = 5;        ///< consecutive consistent samples that re-lock a rejected sequence

  // Start-up (docs/daemon.md, Start-up).
  Startup startup = Startup::Feedback;

  // Access control (docs/daemon.md, Security). udpm:// only, except the two allow-lists
  // and authentication, which apply to every transport.
  std::string interface = "lo";      ///< the interface datagrams must arrive on (and the group is joined on)
  /// IPv4 senders allowed: "local" (127.0.0.0/8 and this host's own addresses), "a.b.c.d"
  /// or "a.b.c.d/n" (empty: any sender on the interface).
  std::vector<std::string> allowed_senders = {"local"};
  /// source_ids the daemon cues (empty: any).
  std::vector<std::int64_t> allowed_source_ids;
  std::string auth_key_file;         ///< shared HMAC-SHA256 key (empty: no authentication)
  std::string auth_key;              ///< the key's bytes, read from auth_key_file by load_daemon_config
  double command_max_age = 10.0;     ///< s, |command utime − daemon wall clock| allowed when authenticated
  int receive_buffer_bytes = 8 << 20;///< SO_RCVBUF of the receive socket (bytes)

  std::string audit_log;             ///< append-only file of every command received (empty: none)

  /// Checks everything against the engine's parameters (the guard's usable stroke, the leg
  /// limits, the tick); the field names the member. (Loaded and checked with the engine
  /// file by motioncue/config/daemon_config.hpp.)
  static std::optional<ParamError> validate(const DaemonParams& d, const EngineParams& e);
  /// The default park length for `e`: 5 mm above the bottom of the usable stroke.
  static double default_park_length(const EngineParams& e) noexcept {
    return e.guard.usable_stroke_min(e.platform.limits) + 0.005;
  }
};

/// An IPv4 network "a.b.c.d" or "a.b.c.d/n" (host byte order); nullopt when malformed.
struct Ipv4Network {
  std::uint32_t address = 0, mask = 0;
  bool contains(std::uint32_t a) const noexcept { return (a & mask) == (address & mask); }
};
std::optional<Ipv4Network> parse_ipv4_network(const std::string& text);

}  // namespace motioncue
