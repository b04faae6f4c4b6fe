#include "motioncue/bridges/bridge_sample.hpp"

#include <cmath>

#include "motioncue/vehicle/specific_force.hpp"

namespace motioncue::bridges {

namespace {
DecodeResult bad(DecodeStatus s, const char* field, double v) noexcept {
  DecodeResult r;
  r.status = s;
  r.field = field;
  r.value = v;
  return r;
}
}  // namespace

DecodeResult check_sample(const BridgeSample& s, const BridgeLimits& lim, double gravity) noexcept {
  static const char* const f_names[3] = {"specific_force_x", "specific_force_y", "specific_force_z"};
  static const char* const w_names[3] = {"angular_velocity_x", "angular_velocity_y", "angular_velocity_z"};
  static const char* const dw_names[3] = {"angular_accel_x", "angular_accel_y", "angular_accel_z"};
  static const char* const a_names[3] = {"accel_x", "accel_y", "accel_z"};
  if (!std::isfinite(s.roll)) return bad(DecodeStatus::NonFinite, "roll", s.roll);
  if (!std::isfinite(s.pitch)) return bad(DecodeStatus::NonFinite, "pitch", s.pitch);
  if (!std::isfinite(s.speed)) return bad(DecodeStatus::NonFinite, "speed", s.speed);
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(s.f_V[k])) return bad(DecodeStatus::NonFinite, f_names[k], s.f_V[k]);
    if (!std::isfinite(s.w_V[k])) return bad(DecodeStatus::NonFinite, w_names[k], s.w_V[k]);
    if (s.has_angular_accel && !std::isfinite(s.dw_V[k])) return bad(DecodeStatus::NonFinite, dw_names[k], s.dw_V[k]);
  }
  if (std::abs(s.roll) > lim.tilt_rad) return bad(DecodeStatus::OutOfRange, "roll", s.roll);
  if (std::abs(s.pitch) > lim.tilt_rad) return bad(DecodeStatus::OutOfRange, "pitch", s.pitch);
  if (std::abs(s.speed) > lim.speed_mps) return bad(DecodeStatus::OutOfRange, "speed", s.speed);
  const Vector3 a = acceleration_from_specific_force(s.f_V, s.roll, s.pitch, gravity);
  for (int k = 0; k < 3; ++k) {
    if (std::abs(a[k]) > lim.accel_mps2) return bad(DecodeStatus::OutOfRange, a_names[k], a[k]);
    if (std::abs(s.w_V[k]) > lim.angular_rate_radps) return bad(DecodeStatus::OutOfRange, w_names[k], s.w_V[k]);
    if (s.has_angular_accel && std::abs(s.dw_V[k]) > lim.angular_accel_radps2)
      return bad(DecodeStatus::OutOfRange, dw_names[k], s.dw_V[k]);
  }
  return {};
}

}  // namespace motioncue::bridges
