#pragma once
/// \file
/// What one Engine tick produced (engine.hpp). Frames and units as in docs/notation.md.

#include "motioncue/cueing/washout_output.hpp"
#include "motioncue/engine/engine_status.hpp"
#include "motioncue/hydraulics/plant_state.hpp"
#include "motioncue/kinematics/fk_result.hpp"
#include "motioncue/kinematics/leg_state.hpp"
#include "motioncue/kinematics/pose.hpp"
#include "motioncue/perception/perceived.hpp"
#include "motioncue/vehicle/head_motion.hpp"
#include "motioncue/vehicle/vehicle_state.hpp"

namespace motioncue {

/// Everything one tick produced. Frames and units as in docs/notation.md.
struct EngineOutput {
  double time = 0.0;                ///< s, engine time (ticks × dt)
  long tick = 0;                    ///< ticks since reset, no gaps
  VehicleState vehicle;             ///< the sample used (angular acceleration filled in)
  HeadMotion vehicle_head;          ///< at the driver's head in the vehicle (the raw sample: what the driver would feel)
  /// The cueing's input: the head motion of the conditioned sample (input_conditioning.hpp),
  /// band-limited, spikes held, faded from rest.
  HeadMotion cue_input;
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

}  // namespace motioncue
