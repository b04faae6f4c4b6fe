#include "motioncue/bridges/lfs_outsim.hpp"

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "motioncue/bridges/detail/little_endian.hpp"
#include "motioncue/kinematics/rotation.hpp"

namespace motioncue::bridges {

using detail::le_f32;
using detail::le_i32;
using detail::le_u32;

OutSimLayout::OutSimLayout(unsigned opts) : opts_(opts) {
  if (opts == 0) return;
  if (opts > 0xffu)
    throw std::invalid_argument("OutSim Opts " + std::to_string(opts) +
                                ": bits above 0xff (e.g. OSO_EXTRA_1 = 0x100) are not supported; allowed: 0 (OutSimPack) "
                                "or 0x08..0xff with OSO_MAIN (0x08) set");
  if (!(opts & kOsoMain))
    throw std::invalid_argument("OutSim Opts " + std::to_string(opts) +
                                ": OSO_MAIN (0x08) must be set: the motion is in OutSimMain");
  std::size_t at = 0;
  if (opts & kOsoHeader) at += 4;
  if (opts & kOsoId) at += 4;
  if (opts & kOsoTime) {
    time_offset_ = at;
    at += 4;
  }
  main_offset_ = at;
  at += kOutSimMainBytes;
  if (opts & kOsoInputs) at += 20;
  if (opts & kOsoDrive) at += 12;
  if (opts & kOsoDistance) at += 8;
  if (opts & kOsoWheels) at += 160;
  size_ = at;
}

Matrix3 lfs_rotation_world_car(double heading, double pitch, double roll) noexcept {
  return rot_z(heading) * rot_x(pitch) * rot_y(roll);
}

DecodeResult OutSimLayout::decode(const std::uint8_t* p, std::size_t n, double gravity, BridgeSample& out) const noexcept {
  DecodeResult r;
  r.size = n;
  std::size_t main = 0;
  bool has_time = true;
  std::uint32_t time_ms = 0;
  if (!pack2()) {
    if (n < kOutSimPackBytes) r.status = DecodeStatus::Truncated;
    else if (n != kOutSimPackBytes && n != kOutSimPackWithIdBytes)
      r.status = n > kOutSimPackWithIdBytes ? DecodeStatus::Oversized : DecodeStatus::Truncated;  // 65..67: a cut ID
    if (!r.ok()) {
      r.field = "packet";
      return r;
    }
    time_ms = le_u32(p);
    main = 4;
  } else {
    if (n != size_) {
      r.status = n < size_ ? DecodeStatus::Truncated : DecodeStatus::Oversized;
      r.field = "packet";
      return r;
    }
    if ((opts_ & kOsoHeader) && std::memcmp(p, "LFST", 4) != 0) {
      r.status = DecodeStatus::BadMagic;
      r.field = "header";
      return r;
    }
    has_time = opts_ & kOsoTime;
    if (has_time) time_ms = le_u32(p + time_offset_);
    main = main_offset_;
  }
  // OutSimMain: AngVel 0, Heading 12, Pitch 16, Roll 20, Accel 24, Vel 36, Pos 48.
  static const char* const names[] = {"AngVel.x", "AngVel.y", "AngVel.z", "Heading", "Pitch", "Roll",
                                      "Accel.x",  "Accel.y",  "Accel.z",  "Vel.x",   "Vel.y", "Vel.z"};
  double v[12];
  for (int i = 0; i < 12; ++i) {
    v[i] = le_f32(p + main + 4 * std::size_t(i));
    if (!std::isfinite(v[i])) {
      r.status = DecodeStatus::NonFinite;
      r.field = names[i];
      r.value = v[i];
      return r;
    }
  }
  (void)le_i32;  // Pos (fixed point) is not needed for cueing
  const Vector3 w_W(v[0], v[1], v[2]), accel_W(v[6], v[7], v[8]), vel_W(v[9], v[10], v[11]);
  const Matrix3 R_WC = lfs_rotation_world_car(v[3], v[4], v[5]);
  // The car's axes (X right, Y forward, Z up) into {V} (x forward, y left, z up): R_CV.
  Matrix3 R_CV;
  R_CV << 0, -1, 0,  //
      1, 0, 0,       //
      0, 0, 1;
  const Matrix3 R_WV = R_WC * R_CV;
  const Vector3 f_W = accel_W + Vector3(0.0, 0.0, gravity);
  BridgeSample s;
  s.f_V = R_WV.transpose() * f_W;
  s.w_V = R_WV.transpose() * w_W;
  s.has_angular_accel = false;
  const Vector3 rpy = rpy_from_rotation(R_WV);
  s.roll = rpy.x();
  s.pitch = rpy.y();
  s.speed = vel_W.dot(R_WV.col(0));
  s.has_source_time = has_time;
  s.source_time_us = std::int64_t(time_ms) * 1000;
  out = s;
  return r;
}

}  // namespace motioncue::bridges
