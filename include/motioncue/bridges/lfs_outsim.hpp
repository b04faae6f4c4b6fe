#pragma once
/// \file
/// Live for Speed OutSim UDP output (LFS's docs/InSim.txt and docs/OutSimPack.txt), both
/// layouts, little-endian, no padding. Types: float 4 bytes, Vector = 3 floats, Vec = 3 ints
/// (1 m = 65536).
///
/// **OutSimPack** (cfg.txt `OutSim Opts 0`): 64 bytes, 68 with `OutSim ID` set:
///
/// | offset | field | unit, frame |
/// |---|---|---|
/// | 0 | unsigned Time | ms |
/// | 4, 8, 12 | Vector AngVel | rad/s, world axes |
/// | 16 | float Heading | rad, anticlockwise from above (Z); 0 = facing world +Y |
/// | 20 | float Pitch | rad, anticlockwise from right (X): + nose up |
/// | 24 | float Roll | rad, anticlockwise from front (Y): + right side down |
/// | 28, 32, 36 | Vector Accel | m/s², world axes (gravity not included) |
/// | 40, 44, 48 | Vector Vel | m/s, world axes |
/// | 52, 56, 60 | Vec Pos | 1/65536 m, world |
/// | 64 | int ID | (optional) |
///
/// **OutSimPack2** (`OutSim Opts` non-zero, hexadecimal): the parts selected by the flags, in
/// this order: OSO_HEADER 0x01 "LFST" (4), OSO_ID 0x02 int ID (4), OSO_TIME 0x04 unsigned Time
/// (4), OSO_MAIN 0x08 OutSimMain = OutSimPack's AngVel … Pos (60), OSO_INPUTS 0x10 (20),
/// OSO_DRIVE 0x20 (12), OSO_DISTANCE 0x40 (8), OSO_WHEELS 0x80 4 × OutSimWheel (160); 272 bytes
/// for `ff`. The bridge needs OSO_MAIN and the same Opts as cfg.txt (the size depends on them).
///
/// World axes: X, Y on the ground, Z up. The car's axes: X right, Y forward, Z up, with
/// R_WC = Rz(Heading)·Rx(Pitch)·Ry(Roll) (heading, then pitch about the car's right axis,
/// then roll about its forward axis). Conversion: f_W = Accel + (0, 0, g) (specific force,
/// world), f_C = R_WCᵀ·f_W, w_C = R_WCᵀ·AngVel, then {V} (x forward, y left, z up):
/// v_V = (v_C.y, −v_C.x, v_C.z); roll and pitch are motioncue's z-y-x angles of R_WV;
/// speed = Vel·(forward). docs/integrations.md.

#include <cstddef>
#include <cstdint>

#include "motioncue/bridges/bridge_sample.hpp"

namespace motioncue::bridges {

inline constexpr unsigned kOsoHeader = 0x01, kOsoId = 0x02, kOsoTime = 0x04, kOsoMain = 0x08, kOsoInputs = 0x10,
                          kOsoDrive = 0x20, kOsoDistance = 0x40, kOsoWheels = 0x80;
inline constexpr std::size_t kOutSimPackBytes = 64, kOutSimPackWithIdBytes = 68, kOutSimMainBytes = 60;

/// The layout the bridge expects, from cfg.txt's `OutSim Opts`.
class OutSimLayout {
 public:
  /// `opts` = cfg.txt's OutSim Opts (0: OutSimPack). Throws std::invalid_argument naming the
  /// value and what is allowed (bits above 0xff, or no OSO_MAIN).
  explicit OutSimLayout(unsigned opts = 0);
  unsigned opts() const noexcept { return opts_; }
  bool pack2() const noexcept { return opts_ != 0; }
  /// OutSimPack2's size in bytes (0 for OutSimPack, which is 64 or 68).
  std::size_t size() const noexcept { return size_; }

  /// Decodes one datagram into `out`. Real-time safe: no allocation, no throw. `out` is
  /// written only when the result is Ok.
  DecodeResult decode(const std::uint8_t* data, std::size_t size, double gravity, BridgeSample& out) const noexcept;

 private:
  unsigned opts_ = 0;
  std::size_t size_ = 0;
  std::size_t time_offset_ = 0;  // Pack2: offset of Time (if OSO_TIME)
  std::size_t main_offset_ = 0;  // offset of the OutSimMain part
};

/// Rotation of the car's axes (X right, Y forward, Z up) into LFS's world axes, from the
/// packet's Heading, Pitch and Roll (rad): R_WC = Rz(heading)·Rx(pitch)·Ry(roll).
Matrix3 lfs_rotation_world_car(double heading, double pitch, double roll) noexcept;

}  // namespace motioncue::bridges
