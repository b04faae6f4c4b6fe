#pragma once
/// \file
/// The whole thesis pipeline (Fig. 4-1) as one object that the daemon, the replay tool and
/// a vendor's own program all use the same way. Each step() advances one tick (1 ms):
///
///   vehicle state → driver's-head specific force → washout → platform reference pose,
///   twist, acceleration → workspace guard → inverse kinematics → inverse dynamics →
///   servo → hydraulic plant → actual leg lengths → forward kinematics → actual pose
///   (and the vestibular models on the vehicle's and the simulator's head motion).
///
/// Construction validates and allocates everything (may throw ConfigError naming the bad
/// field). step() is noexcept, allocation-free, silent and deterministic (same inputs,
/// same outputs to the bit). The stages live behind a pointer to an implementation, so
/// that this header stays light to compile.

#include <memory>

#include "motioncue/engine/engine_output.hpp"
#include "motioncue/engine/engine_params.hpp"
#include "motioncue/engine/engine_status.hpp"
#include "motioncue/vehicle/vehicle_state.hpp"

namespace motioncue {

class PlatformModel;
class HydraulicPlant;
class MpcCueing;
struct CapacityReport;
struct MpcStats;

class Engine {
 public:
  /// Takes the parameters by value (an EngineConfig loaded from files is one).
  explicit Engine(const EngineParams& params);
  ~Engine();
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  /// Neutral pose, at rest, filters and counters cleared.
  void reset() noexcept;

  /// At rest at the leg lengths `lengths` (where they are: a leg outside the guard's usable
  /// stroke is brought back in smoothly by the guard, never moved at once), e.g. the
  /// park position of a motion base; filters and counters cleared. Real-time safe.
  void reset_at(const LegVector& lengths) noexcept;

  /// One tick with the newest vehicle sample. Real-time safe.
  EngineStatus step(const VehicleState& input) noexcept;
  /// The same with a cue gain ∈ [0, 1] (the daemon's fades): the conditioned input is
  /// blended with rest, f = (0, 0, g), ω = 0, by `cue_gain` times the fade-in.
  EngineStatus step(const VehicleState& input, double cue_gain) noexcept;
  /// Input spikes held since the last reset (ticks; input_conditioning.hpp).
  long input_spikes() const noexcept;

  /// One tick on a leg trajectory given by the caller (a motion base's engage or park
  /// ramp) instead of the washout: `desired` goes through the workspace guard, then the
  /// same inverse dynamics, servo, plant and forward kinematics as step(). The vehicle
  /// input is taken as at rest. Real-time safe.
  EngineStatus step_legs(const LegState& desired) noexcept;

  /// Restarts the washout at neutral (its filters at rest) so that cueing begins from the
  /// neutral pose, e.g. at the end of an engage ramp. The guard, servo and plant keep their
  /// state. Real-time safe.
  void restart_cueing() noexcept;

  /// MPC cueing (cueing = Mpc): a solve that a tick requested is waiting. Real-time safe.
  bool cueing_solve_pending() const noexcept;
  /// Runs that solve now and hands its plan to the loop (not real-time: about a millisecond).
  /// Offline programs call it after every step() (CueingExecution::Inline); the daemon calls
  /// it from a worker thread. Returns whether it solved. No-op for the classical washout.
  bool solve_cueing();
  /// The MPC, or null for the classical washout (its statistics, preview, linear law).
  MpcCueing* mpc() noexcept;
  const MpcCueing* mpc() const noexcept;

  /// Simulates a change of the supply pressure (Pa) from the next tick on.
  void set_supply_pressure(double pressure) noexcept;

  const EngineOutput& output() const noexcept;
  const EngineParams& params() const noexcept;
  const PlatformModel& platform() const noexcept;
  double dt() const noexcept;
  /// m, the guard's usable stroke [L_min + margin, L_max − margin]: where it keeps the legs.
  double usable_stroke_min() const noexcept;
  double usable_stroke_max() const noexcept;
  /// Ticks on which the guard acted since reset.
  long guard_active_ticks() const noexcept;
  /// Cueing ticks whose commanded motion was the FK of the guard's legs rather than the
  /// washout's request (kEngineCommandFromLegs) since reset.
  long command_from_legs_ticks() const noexcept;
  /// The hydraulic capacity check of the run so far (plant on).
  const CapacityReport& capacity() const noexcept;
  /// Null when the plant is off.
  const HydraulicPlant* plant() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace motioncue
