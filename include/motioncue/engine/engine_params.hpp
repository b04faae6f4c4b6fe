#pragma once
/// \file
/// Everything the Engine needs, as one value: the platform, the actuators (and the twin's),
/// the servo, the washout, the vehicle, the guard, the tick and whether the plant runs.
/// Plain structs: build it in code, or load it from the engine TOML with
/// motioncue/config/engine_config.hpp (EngineConfig is an EngineParams plus the files it
/// came from). The Engine takes it by value and never reads a file.

#include <optional>

#include "motioncue/cueing/mpc_params.hpp"
#include "motioncue/cueing/washout_params.hpp"
#include "motioncue/engine/guard_params.hpp"
#include "motioncue/hydraulics/hydraulic_params.hpp"
#include "motioncue/platform_params.hpp"
#include "motioncue/servo/servo_config.hpp"
#include "motioncue/vehicle/input_conditioning_params.hpp"
#include "motioncue/vehicle/vehicle_params.hpp"

namespace motioncue {

/// Which cueing algorithm turns the vehicle's motion into the platform's (docs/cueing.md).
enum class CueingAlgorithm {
  Classical,  ///< the classical washout with tilt coordination (thesis 3.4)
  Mpc,        ///< model-predictive cueing over the vestibular models (mpc_cueing.hpp)
};

/// Where the MPC's solves run (they never run inside Engine::step()).
enum class CueingExecution {
  Inline,  ///< the caller solves between ticks (Engine::solve_cueing): replay, OMCT, offline loops
  Thread,  ///< a worker thread solves (the daemon runs one)
};

struct EngineParams {
  PlatformParams platform;
  HydraulicParams hydraulics;            ///< the actuators as the servo's model knows them
  /// The digital twin's actuators when they differ from `hydraulics` (the `[twin]` table:
  /// "what if the real valve is 10 % weaker?"); empty: the twin is the model. The servo's
  /// feedforward keeps using `hydraulics`.
  std::optional<HydraulicParams> twin_hydraulics;
  ServoConfig servo;                     ///< PID, feedforward and the plant's numerical settings
  /// The classical washout's tuning. Its [reference] (head point, gravity) and
  /// [input_limits] are the simulator's reference for either algorithm.
  WashoutParams washout;
  CueingAlgorithm cueing = CueingAlgorithm::Classical;
  MpcParams mpc;                         ///< the MPC's tuning (cueing = Mpc)
  CueingExecution cueing_execution = CueingExecution::Thread;
  /// Ticks between an MPC request and the tick its plan drives first (less than one MPC
  /// step); the solve has this long.
  int cueing_delay_ticks = 5;
  VehicleParams vehicle;
  /// What of the vehicle's signal reaches the cueing: low-pass, spike rejection, fade-in
  /// (the engine file's [input_conditioning]).
  InputConditioningParams input;
  GuardParams guard;
  double dt = 1e-3;                      ///< s, the tick (1 kHz)
  /// true: the hydraulic plant runs (a digital twin: actual lengths from the plant);
  /// false: commanded lengths and feedforward forces only (a real motion base).
  bool plant_enabled = true;
  /// false, with the plant off: no inverse dynamics each tick, EngineOutput::force stays the
  /// platform's static forces at rest (set by reset()). For analyses of the motion alone
  /// (the OMCT's cueing chain sets it: a third of a plant-off tick); not a TOML key. The
  /// plant needs the forces, so with the plant on they are computed whatever this says.
  bool leg_forces = true;

  /// The hydraulic parameters the plant integrates.
  const HydraulicParams& plant_hydraulics() const noexcept { return twin_hydraulics ? *twin_hydraulics : hydraulics; }
};

}  // namespace motioncue
