#include "motioncue/bridges/beamng_motionsim.hpp"

#include <cmath>
#include <cstring>

#include "motioncue/bridges/detail/little_endian.hpp"
#include "motioncue/vehicle/specific_force.hpp"

namespace motioncue::bridges {

using detail::le_f32;

DecodeResult decode_beamng_motionsim(const std::uint8_t* p, std::size_t n, double gravity, const BeamngOptions& opt,
                                     BridgeSample& out) noexcept {
  DecodeResult r;
  r.size = n;
  if (n < kBeamngMotionSimBytes) {
    r.status = DecodeStatus::Truncated;
    r.field = "packet";
    return r;
  }
  if (n > kBeamngMotionSimBytes) {
    r.status = DecodeStatus::Oversized;
    r.field = "packet";
    return r;
  }
  if (std::memcmp(p, "BNG1", 4) != 0) {
    r.status = DecodeStatus::BadMagic;
    r.field = "magic";
    return r;
  }
  // Every float used is checked before any arithmetic, so the field named is BeamNG's.
  static const char* const names[] = {"velX", "velY", "velZ", "accX", "accY", "accZ", "rollPos", "pitchPos",
                                      "rollRate", "pitchRate", "yawRate", "rollAcc", "pitchAcc", "yawAcc"};
  static const int offsets[] = {16, 20, 24, 28, 32, 36, 52, 56, 64, 68, 72, 76, 80, 84};
  double v[14];
  for (int i = 0; i < 14; ++i) {
    v[i] = le_f32(p + offsets[i]);
    if (!std::isfinite(v[i])) {
      r.status = DecodeStatus::NonFinite;
      r.field = names[i];
      r.value = v[i];
      return r;
    }
  }
  const double vel_x = v[0], vel_y = v[1], vel_z = v[2];
  const double acc_x = v[3], acc_y = v[4], acc_z = v[5];
  BridgeSample s;
  s.has_source_time = false;
  s.roll = opt.roll_sign * v[6];
  s.pitch = -opt.pitch_sign * v[7];
  s.w_V = Vector3(opt.roll_sign * v[8], -opt.pitch_sign * v[9], opt.yaw_sign * v[10]);
  s.dw_V = Vector3(opt.roll_sign * v[11], -opt.pitch_sign * v[12], opt.yaw_sign * v[13]);
  s.has_angular_accel = true;
  // BeamNG's vehicle axes (x left, y rearward, z up) into {V} (x forward, y left, z up).
  const Vector3 a_V(-acc_y, acc_x, acc_z);
  s.f_V = specific_force_from_acceleration(a_V, s.roll, s.pitch, gravity);
  s.speed = std::sqrt(vel_x * vel_x + vel_y * vel_y + vel_z * vel_z);
  out = s;
  return r;
}

}  // namespace motioncue::bridges
