#pragma once
/// \file
/// What every simulator bridge decodes a packet into, before it becomes a vehicle_state_t:
/// the vehicle's motion in motioncue's vehicle axes {V} (x forward, y left, z up, at the
/// CG; docs/notation.md), SI, with the specific force f_V = a − g (thesis eq. 3.1; (0, 0, +g)
/// at rest on level ground). A decoder either fills one completely or reports why not and
/// which field: nothing half-converted and nothing non-finite leaves it (docs/integrations.md).

#include <cstdint>

#include "motioncue/types.hpp"

namespace motioncue::bridges {

/// One converted sample. Units and frames are in the names (SI inside).
struct BridgeSample {
  /// µs: the source's own time stamp when it has one (LFS: OutSim Time; generic: the mapped
  /// time column), else the bridge's receive time (CLOCK_REALTIME).
  std::int64_t source_time_us = 0;
  bool has_source_time = false;
  Vector3 f_V = Vector3(0.0, 0.0, 9.80665);  ///< m/s², specific force a − g, vehicle axes
  Vector3 w_V = Vector3::Zero();             ///< rad/s, angular velocity of {V} in the world, vehicle axes
  Vector3 dw_V = Vector3::Zero();            ///< rad/s², its derivative, if has_angular_accel
  bool has_angular_accel = false;
  double roll = 0.0;   ///< rad, z-y-x Euler angle of {V} (docs/notation.md: + raises the left side)
  double pitch = 0.0;  ///< rad, + lowers the nose
  double speed = 0.0;  ///< m/s, forward speed (negative reversing)
};

/// Why a packet was not converted. Every value but Ok is counted and the packet dropped.
enum class DecodeStatus : std::uint8_t {
  Ok = 0,
  Truncated,    ///< shorter than the layout
  Oversized,    ///< longer than the layout
  BadMagic,     ///< the protocol's identifier or header is wrong
  Parse,        ///< a text field is not a number, a column is missing
  NonFinite,    ///< NaN or infinity in a field
  OutOfRange,   ///< a finite value no vehicle reaches (limits: BridgeLimits)
};
inline constexpr int kDecodeStatusCount = 7;

inline const char* decode_status_name(DecodeStatus s) noexcept {
  switch (s) {
    case DecodeStatus::Ok: return "ok";
    case DecodeStatus::Truncated: return "truncated";
    case DecodeStatus::Oversized: return "oversized";
    case DecodeStatus::BadMagic: return "bad_magic";
    case DecodeStatus::Parse: return "parse";
    case DecodeStatus::NonFinite: return "non_finite";
    case DecodeStatus::OutOfRange: return "out_of_range";
  }
  return "?";
}

/// The outcome of one decode: the status, the field it concerns (a string literal of the
/// protocol's own name, e.g. "AccelX", or the mapping's column name) and the bad value.
struct DecodeResult {
  DecodeStatus status = DecodeStatus::Ok;
  const char* field = "";
  double value = 0.0;
  std::size_t size = 0;  ///< bytes received (Truncated / Oversized)
  bool ok() const noexcept { return status == DecodeStatus::Ok; }
};

/// The magnitudes beyond which a converted sample is not a measurement (dropped, never
/// clamped). The defaults are motioncued's own ([daemon] max_accel_mps2 … max_speed_mps),
/// so a bridge drops, and names, what the daemon would reject silently.
struct BridgeLimits {
  double accel_mps2 = 50.0;            ///< |a| per axis, gravity excluded
  double angular_rate_radps = 10.0;
  double angular_accel_radps2 = 200.0;
  double speed_mps = 150.0;
  double tilt_rad = 1.5;               ///< |roll|, |pitch| (< pi/2: the daemon's bound)
};

/// Checks a converted sample: every field finite and inside `limits` (the acceleration
/// a = f + g_V checked, not f). Real-time safe: no allocation, no throw.
DecodeResult check_sample(const BridgeSample& s, const BridgeLimits& limits, double gravity) noexcept;

}  // namespace motioncue::bridges
