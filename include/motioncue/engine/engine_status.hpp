#pragma once
/// \file
/// What one engine tick reports: the most severe condition as a code, and every condition
/// that occurred as flags. Real-time safe.

#include <cstdint>

#include "motioncue/detail/enum_name.hpp"

namespace motioncue {

/// Conditions of one tick (bit flags).
enum EngineFlag : std::uint32_t {
  kEngineInputRejected = 1u << 0,   ///< non-finite vehicle sample: replaced by the last good one
  kEngineInputLimited = 1u << 1,    ///< absurd magnitude clamped
  kEngineGuardActive = 1u << 2,     ///< the workspace guard limited a leg
  kEngineCurrentSaturated = 1u << 3,  ///< a valve current hit i_max
  kEnginePressureSaturated = 1u << 4, ///< a load pressure reached the supply pressure
  kEngineSupplyLow = 1u << 5,       ///< supply pressure below its threshold
  kEngineEndStop = 1u << 6,         ///< a piston is on its end stop (plant)
  kEngineFkFailed = 1u << 7,        ///< the actual pose could not be determined this tick
  kEngineDynamicsSingular = 1u << 8,  ///< inverse dynamics singular: forces held
  kEnginePlantFailed = 1u << 9,     ///< the plant's integrator failed this tick
  kEnginePumpExceeded = 1u << 10,   ///< the legs' total flow or supply power exceeded the pump's rating (plant)
  /// While cueing, the commanded motion is the forward kinematics of the guard's legs, not the
  /// washout's request: on a guard tick and on the ticks after one while the guard's error
  /// decays (informational: it raises no code of its own).
  kEngineCommandFromLegs = 1u << 11,
  kEngineMpcLate = 1u << 12,     ///< MPC: the plan due this tick had not arrived (the last one goes on)
  kEngineMpcFailed = 1u << 13,   ///< MPC: a solve gave no usable plan (the last one goes on)
  kEngineMpcFallback = 1u << 14, ///< MPC: no plan covers this tick: the head returns to neutral
  /// The input conditioning held a new sample's axis as an isolated spike (no code of its
  /// own: the input is still cued, without the spike).
  kEngineInputSpike = 1u << 15,
};

/// Most severe first (the value of `code` is the highest-ranked condition present).
enum class EngineCode : std::uint8_t {
  Ok = 0,
  InputLimited,       ///< warning
  GuardActive,        ///< warning: the platform is held inside its workspace
  Saturated,          ///< warning: current or pressure saturation, supply low, end stop, pump rating exceeded
  InputRejected,      ///< warning: a sample was bad
  FkFailed,           ///< error: actual pose unknown this tick
  DynamicsSingular,   ///< error
  PlantFailed,        ///< error
};

inline const char* to_string(EngineCode c) noexcept {
  return detail::enum_name(c, {"ok", "input_limited", "guard_active", "saturated", "input_rejected", "fk_failed", "dynamics_singular", "plant_failed"});
}

struct EngineStatus {
  EngineCode code = EngineCode::Ok;
  std::uint32_t flags = 0;
  bool ok() const noexcept { return code == EngineCode::Ok; }
  bool error() const noexcept { return code >= EngineCode::FkFailed; }
};

}  // namespace motioncue
