#pragma once
/// \file
/// BeamNG.drive / BeamNG.tech "MotionSim" UDP output, version 1 (Options > Other > Protocols >
/// MotionSim; BeamNG's documentation "Protocols", lua/vehicle/motionSim.lua's motionSim_t):
/// 88 bytes, little-endian, no padding:
///
/// | offset | field | unit, frame (as BeamNG documents them) |
/// |---|---|---|
/// | 0 | char magic[4] = "BNG1" | |
/// | 4, 8, 12 | float posX, posY, posZ | m, world |
/// | 16, 20, 24 | float velX, velY, velZ | m/s, world |
/// | 28, 32, 36 | float accX, accY, accZ | m/s², vehicle, **gravity not included** |
/// | 40, 44, 48 | float upVecX, upVecY, upVecZ | the vehicle's up direction, world |
/// | 52, 56, 60 | float rollPos, pitchPos, yawPos | rad |
/// | 64, 68, 72 | float rollRate, pitchRate, yawRate | rad/s |
/// | 76, 80, 84 | float rollAcc, pitchAcc, yawAcc | rad/s² |
///
/// BeamNG's vehicle axes are x left, y rearward, z up (the vehicle faces −y), so in {V}
/// (x forward, y left, z up): a_V = (−accY, accX, accZ). Angles: roll + = right side down,
/// pitch + = nose up (the motion-simulator convention BeamNG's script follows: it negates its
/// own roll "for motion sims"), yaw + = nose left; the rates are the angles' rates. In
/// motioncue's angles roll_V = rollPos, pitch_V = −pitchPos, and (small roll and pitch: Euler
/// rates taken as body rates) w_V = (rollRate, −pitchRate, yawRate), likewise the angular
/// acceleration. The specific force is f_V = a_V − g_V(roll_V, pitch_V). The packet has no time stamp: the receive time is used.
/// Speed: |vel| (the packet's velocity is in world axes and carries no sign of direction).
/// The conventions and what is assumed: docs/integrations.md.

#include <cstddef>
#include <cstdint>

#include "motioncue/bridges/bridge_sample.hpp"

namespace motioncue::bridges {

inline constexpr std::size_t kBeamngMotionSimBytes = 88;

/// Corrections a lab can apply when its BeamNG build signs an angle the other way (command
/// line --roll-sign, --pitch-sign, --yaw-sign; docs/integrations.md): each multiplies the
/// angle, its rate and its acceleration.
struct BeamngOptions {
  double roll_sign = 1.0;
  double pitch_sign = 1.0;
  double yaw_sign = 1.0;
};

/// Decodes one datagram into `out` (vehicle axes, SI, specific force). Real-time safe: no
/// allocation, no throw. `out` is written only when the result is Ok.
DecodeResult decode_beamng_motionsim(const std::uint8_t* data, std::size_t size, double gravity,
                                     const BeamngOptions& options, BridgeSample& out) noexcept;

}  // namespace motioncue::bridges
