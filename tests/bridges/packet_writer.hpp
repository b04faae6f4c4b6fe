#pragma once
// Golden packets for the bridge tests, written byte by byte at the offsets and in the byte
// order the protocols' public descriptions give (BeamNG's motionSim_t, LFS's OutSimPack.txt),
// independent of the bridges (which have no encoder).
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace motioncue::test {

struct PacketWriter {
  std::vector<std::uint8_t> bytes;
  explicit PacketWriter(std::size_t size) : bytes(size, 0) {}
  /// IEEE-754 binary32, least significant byte first.
  void f32(std::size_t offset, double v) {
    const float f = float(v);
    std::uint32_t u;
    std::memcpy(&u, &f, 4);
    u32(offset, u);
  }
  void u32(std::size_t offset, std::uint32_t u) {
    for (int i = 0; i < 4; ++i) bytes.at(offset + std::size_t(i)) = std::uint8_t(u >> (8 * i));
  }
  void i32(std::size_t offset, std::int32_t v) {
    std::uint32_t u;
    std::memcpy(&u, &v, 4);
    u32(offset, u);
  }
  void chars(std::size_t offset, const char* s) {
    for (std::size_t i = 0; s[i]; ++i) bytes.at(offset + i) = std::uint8_t(s[i]);
  }
};

/// BeamNG MotionSim v1 (88 bytes): the fields by their documented offsets.
struct BeamngFields {
  double vel[3] = {0, 0, 0}, acc[3] = {0, 0, 0}, up[3] = {0, 0, 1};
  double rollPos = 0, pitchPos = 0, yawPos = 0, rollRate = 0, pitchRate = 0, yawRate = 0, rollAcc = 0, pitchAcc = 0,
         yawAcc = 0;
};
inline std::vector<std::uint8_t> beamng_packet(const BeamngFields& f, const char* magic = "BNG1") {
  PacketWriter w(88);
  w.chars(0, magic);
  w.f32(4, 100.0);  // posX, posY, posZ (unused by the bridge)
  w.f32(8, -50.0);
  w.f32(12, 3.0);
  for (int k = 0; k < 3; ++k) {
    w.f32(16 + 4 * std::size_t(k), f.vel[k]);
    w.f32(28 + 4 * std::size_t(k), f.acc[k]);
    w.f32(40 + 4 * std::size_t(k), f.up[k]);
  }
  w.f32(52, f.rollPos);
  w.f32(56, f.pitchPos);
  w.f32(60, f.yawPos);
  w.f32(64, f.rollRate);
  w.f32(68, f.pitchRate);
  w.f32(72, f.yawRate);
  w.f32(76, f.rollAcc);
  w.f32(80, f.pitchAcc);
  w.f32(84, f.yawAcc);
  return w.bytes;
}

/// LFS OutSimMain (60 bytes) at `at`: AngVel, Heading, Pitch, Roll, Accel, Vel (world), Pos (1 m = 65536).
struct OutSimMainFields {
  double angvel[3] = {0, 0, 0}, heading = 0, pitch = 0, roll = 0, accel[3] = {0, 0, 0}, vel[3] = {0, 0, 0};
  double pos_m[3] = {10, 20, 1};
};
inline void write_outsim_main(PacketWriter& w, std::size_t at, const OutSimMainFields& f) {
  for (int k = 0; k < 3; ++k) w.f32(at + 4 * std::size_t(k), f.angvel[k]);
  w.f32(at + 12, f.heading);
  w.f32(at + 16, f.pitch);
  w.f32(at + 20, f.roll);
  for (int k = 0; k < 3; ++k) {
    w.f32(at + 24 + 4 * std::size_t(k), f.accel[k]);
    w.f32(at + 36 + 4 * std::size_t(k), f.vel[k]);
    w.i32(at + 48 + 4 * std::size_t(k), std::int32_t(f.pos_m[k] * 65536.0));
  }
}
/// OutSimPack: Time at 0, OutSimMain at 4, ID at 64 (68 bytes) if with_id.
inline std::vector<std::uint8_t> outsim_pack(std::uint32_t time_ms, const OutSimMainFields& f, bool with_id = false) {
  PacketWriter w(with_id ? 68 : 64);
  w.u32(0, time_ms);
  write_outsim_main(w, 4, f);
  if (with_id) w.i32(64, 7);
  return w.bytes;
}
/// OutSimPack2 with OutSim Opts = ff: "LFST", ID, Time, Main, Inputs, Drive, Distance, 4 wheels: 272 bytes.
inline std::vector<std::uint8_t> outsim_pack2_ff(std::uint32_t time_ms, const OutSimMainFields& f) {
  PacketWriter w(272);
  w.chars(0, "LFST");
  w.i32(4, 7);
  w.u32(8, time_ms);
  write_outsim_main(w, 12, f);
  w.f32(72, 0.8);   // Inputs: Throttle
  w.f32(76, 0.0);   // Brake
  w.bytes[92] = 3;  // Drive: Gear (3rd)
  w.f32(96, 400.0); // EngineAngVel
  return w.bytes;
}

}  // namespace motioncue::test
