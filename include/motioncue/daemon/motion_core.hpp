#pragma once
/// \file
/// What the platform does in each motion-base state, one tick at a time — the part of the
/// daemon's loop that the log replay runs again (same code, same results):
///  - PARKED: held at the park position;
///  - ENGAGING: a minimum-jerk (quintic) ramp from park to neutral, rest to rest;
///  - ENGAGED: cueing — the engine on the held vehicle sample blended with rest by the cue
///    gain (the washout restarts at neutral on entry);
///  - PARKING and FAULT: a quintic ramp from the current position to park, through the
///    workspace guard (which absorbs the velocity the platform had).
///  - STARTING: nothing is commanded (the daemon publishes no command): held.
/// Every state goes through the engine's guard, servo and plant. Real-time safe.

#include "motioncue/daemon/daemon_params.hpp"
#include "motioncue/daemon/motion_base_state_machine.hpp"
#include "motioncue/engine/engine.hpp"
#include "motioncue/vehicle/angular_acceleration.hpp"

namespace motioncue {

class MotionCore {
 public:
  MotionCore(const EngineParams& engine, const DaemonParams& daemon);

  /// Parked at rest.
  void reset() noexcept;
  /// At rest where the legs are (`lengths`, m: the actual lengths a base reported, possibly
  /// outside the guard's usable stroke), before anything was commanded; the next PARKING
  /// ramps from there (the guard brings a leg outside its stroke back in smoothly), over
  /// park_time·√(d/D) for a largest leg distance d to park (D: the usable stroke), which
  /// keeps the ramp's peak velocity and acceleration within what park_time allows for D, and
  /// ends at once when the legs are at park already. The twin (plant on) starts there too.
  /// Real-time safe.
  void start_at(const LegVector& lengths) noexcept;

  /// One tick in `state` (entry actions run when it differs from the last tick's), with the
  /// cue gain and the held vehicle sample (used in ENGAGED only; `have_sample` false means
  /// none yet: at rest).
  EngineStatus step(BaseState state, double cue_gain, const VehicleState& sample, bool have_sample) noexcept;

  /// The current ramp (ENGAGING, PARKING, FAULT) has reached its end at rest.
  bool ramp_done() const noexcept { return ramp_done_; }
  /// At rest at the park position: every commanded leg within kAtParkLength of its park
  /// length and slower than kAtParkVelocity.
  bool at_park() const noexcept;
  static constexpr double kAtParkLength = 1e-4;    ///< m
  static constexpr double kAtParkVelocity = 1e-3;  ///< m/s
  const LegVector& park_lengths() const noexcept { return park_; }
  const Engine& engine() const noexcept { return engine_; }
  Engine& engine() noexcept { return engine_; }

 private:
  void start_ramp(const LegVector& to, double duration) noexcept;
  LegState ramp_point() const noexcept;

  DaemonParams params_;
  Engine engine_;
  LegVector park_, neutral_;
  BaseState last_state_ = BaseState::Parked;
  LegVector ramp_from_ = LegVector::Zero(), ramp_to_ = LegVector::Zero();
  double ramp_duration_ = 1.0, ramp_elapsed_ = 0.0;
  bool ramp_done_ = true;
  bool from_start_ = false;  // the next PARKING/FAULT ramp starts from start_at()
  // The vehicle's angular acceleration from distinct samples (the blended input then
  // carries it, scaled by the gain).
  AngularAccelerationEstimate angular_acceleration_;
};

}  // namespace motioncue
