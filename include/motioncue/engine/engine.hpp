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
/// Construction validates and allocates everything (may throw). step() is noexcept,
/// allocation-free, silent and deterministic (same inputs, same outputs to the bit).

#include <memory>

#include "motioncue/cueing/classical_washout.hpp"
#include "motioncue/dynamics/inverse_dynamics.hpp"
#include "motioncue/engine/engine_config.hpp"
#include "motioncue/engine/engine_status.hpp"
#include "motioncue/engine/workspace_guard.hpp"
#include "motioncue/hydraulics/actuator_load.hpp"
#include "motioncue/hydraulics/capacity_monitor.hpp"
#include "motioncue/hydraulics/hydraulic_plant.hpp"
#include "motioncue/kinematics/forward_kinematics.hpp"
#include "motioncue/perception/vestibular_model.hpp"
#include "motioncue/servo/leg_servo.hpp"
#include "motioncue/vehicle/vehicle_state.hpp"

namespace motioncue {

/// Everything one tick produced. Frames and units as in docs/notation.md.
struct EngineOutput {
  double time = 0.0;                ///< s, engine time (ticks × dt)
  long tick = 0;                    ///< ticks since reset, no gaps
  VehicleState vehicle;             ///< the sample used (angular acceleration filled in)
  HeadMotion vehicle_head;          ///< at the driver's head in the vehicle
  WashoutOutput washout;            ///< the washout's request (before the guard)
  LegState legs_desired;            ///< IK of the washout's request
  LegState legs_command;            ///< after the workspace guard: what the actuators are told
  PlatformMotion command;           ///< the commanded platform motion (FK of legs_command)
  LegVector force = LegVector::Zero();  ///< N, inverse dynamics at the command (+ pushes the platform away)
  LegVector valve_current = LegVector::Zero();  ///< A (plant on)
  PlantState plant;                 ///< actual leg length, velocity, load pressure (plant on; = command when off)
  LegVector leg_acceleration = LegVector::Zero();  ///< m/s², actual: the plant's mean over the tick
  PlatformMotion actual;            ///< FK of the actual lengths; twist and acceleration through J⁻¹
  FkResult fk;                      ///< of the actual pose
  HeadMotion simulator_head;        ///< at the driver's head on the simulator (actual motion)
  Perceived perceived_vehicle;      ///< vestibular output for vehicle_head
  Perceived perceived_simulator;    ///< vestibular output for simulator_head
  double stroke_margin = 0.0;       ///< m, min distance of a commanded length to a stroke end
  EngineStatus status;
};

class Engine {
 public:
  explicit Engine(const EngineConfig& config);
  ~Engine();
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  /// Neutral pose, at rest, filters and counters cleared.
  void reset() noexcept;

  /// At rest at the leg lengths `lengths` (clamped into the guard's usable stroke), e.g. the
  /// park position of a motion base; filters and counters cleared. Real-time safe.
  void reset_at(const LegVector& lengths) noexcept;

  /// One tick with the newest vehicle sample. Real-time safe.
  EngineStatus step(const VehicleState& input) noexcept;

  /// One tick on a leg trajectory given by the caller (a motion base's engage or park
  /// ramp) instead of the washout: `desired` goes through the workspace guard, then the
  /// same inverse dynamics, servo, plant and forward kinematics as step(). The vehicle
  /// input is taken as at rest. Real-time safe.
  EngineStatus step_legs(const LegState& desired) noexcept;

  /// Restarts the washout at neutral (its filters at rest) so that cueing begins from the
  /// neutral pose, e.g. at the end of an engage ramp. The guard, servo and plant keep their
  /// state. Real-time safe.
  void restart_cueing() noexcept;

  /// Simulates a change of the supply pressure (Pa) from the next tick on.
  void set_supply_pressure(double pressure) noexcept;

  const EngineOutput& output() const noexcept { return out_; }
  const EngineConfig& config() const noexcept { return config_; }
  const PlatformModel& platform() const noexcept { return model_; }
  double dt() const noexcept { return config_.dt; }
  /// Ticks on which the guard acted since reset.
  long guard_active_ticks() const noexcept { return guard_ticks_; }
  /// Cueing ticks whose commanded motion was the FK of the guard's legs rather than the
  /// washout's request (kEngineCommandFromLegs) since reset.
  long command_from_legs_ticks() const noexcept { return command_from_legs_ticks_; }
  /// The hydraulic capacity check of the run so far (plant on).
  const CapacityReport& capacity() const noexcept { return capacity_.report(); }
  /// Null when the plant is off.
  const HydraulicPlant* plant() const noexcept { return plant_.get(); }

 private:
  void begin_tick(EngineStatus& status) noexcept;
  void finish_tick() noexcept;
  void commanded_motion() noexcept;
  void actual_motion(const LegVector& velocity_before) noexcept;

  EngineConfig config_;
  PlatformModel model_;
  ClassicalWashout washout_;
  WorkspaceGuard guard_;
  LegServo servo_;
  std::unique_ptr<HydraulicPlant> plant_;
  CapacityMonitor capacity_;
  ForwardKinematicsTracker fk_command_, fk_actual_;
  bool fk_command_fresh_ = false;
  bool cueing_ = false;  // this tick's legs come from the washout (step) or the caller (step_legs)
  InverseDynamicsData id_data_;
  InverseDynamicsResult id_result_;
  CoupledLoadData coupled_data_;
  CoupledLoad coupled_load_;
  LegGeometry geo_;
  VestibularModel vestibular_vehicle_, vestibular_simulator_;
  double supply_pressure_;
  VehicleState last_distinct_;      // for the derived angular acceleration
  bool have_last_ = false;
  Vector3 derived_dw_ = Vector3::Zero();
  long guard_ticks_ = 0;
  long command_from_legs_ticks_ = 0;
  EngineOutput out_;
};

}  // namespace motioncue
