#include "motioncue/daemon/motion_core.hpp"

#include <algorithm>
#include <cmath>

#include "motioncue/platform_model.hpp"
#include "motioncue/smoothstep.hpp"

namespace motioncue {

MotionCore::MotionCore(const EngineParams& engine, const DaemonParams& daemon)
    : params_(daemon), engine_(engine) {
  if (auto e = DaemonParams::validate(daemon, engine)) throw ConfigError(*e);
  park_.setConstant(daemon.park_length);
  neutral_ = engine_.platform().neutral_lengths();
  reset();
}

void MotionCore::reset() noexcept {
  engine_.reset_at(park_);
  last_state_ = BaseState::Parked;
  ramp_from_ = ramp_to_ = park_;
  ramp_elapsed_ = ramp_duration_ = 1.0;
  ramp_done_ = true;
  from_start_ = false;
  angular_acceleration_.reset();
}

void MotionCore::start_at(const LegVector& lengths) noexcept {
  engine_.reset_at(lengths);
  last_state_ = BaseState::Starting;
  ramp_from_ = ramp_to_ = engine_.output().legs_command.length;
  ramp_elapsed_ = ramp_duration_ = 1.0;
  ramp_done_ = true;
  from_start_ = true;
  angular_acceleration_.reset();
}

bool MotionCore::at_park() const noexcept {
  const LegState& c = engine_.output().legs_command;
  return (c.length - park_).cwiseAbs().maxCoeff() < kAtParkLength && c.velocity.cwiseAbs().maxCoeff() < kAtParkVelocity;
}

void MotionCore::start_ramp(const LegVector& to, double duration) noexcept {
  ramp_from_ = engine_.output().legs_command.length;
  ramp_to_ = to;
  ramp_duration_ = duration;
  ramp_elapsed_ = 0.0;
  ramp_done_ = false;
}

// Minimum-jerk profile, rest to rest.
LegState MotionCore::ramp_point() const noexcept {
  const SmoothstepPoint s = quintic_smoothstep(ramp_elapsed_, ramp_duration_);
  const LegVector d = ramp_to_ - ramp_from_;
  LegState p;
  p.length = ramp_from_ + s.value * d;
  p.velocity = s.rate * d;
  p.acceleration = s.acceleration * d;
  return p;
}

EngineStatus MotionCore::step(BaseState state, double cue_gain, const VehicleState& sample, bool have_sample) noexcept {
  const double dt = engine_.dt();
  if (state != last_state_) {  // entry actions
    switch (state) {
      case BaseState::Engaging: start_ramp(neutral_, params_.engage_time); break;
      case BaseState::Engaged: engine_.restart_cueing(); break;
      case BaseState::Parking:
      case BaseState::Fault: {
        double duration = params_.park_time;
        if (from_start_) {
          const double d = (engine_.output().legs_command.length - park_).cwiseAbs().maxCoeff();
          const double D = engine_.usable_stroke_max() - engine_.usable_stroke_min();
          duration = std::max(dt, params_.park_time * std::sqrt(std::min(1.0, d / D)));
          from_start_ = false;
        }
        start_ramp(park_, duration);
        break;
      }
      case BaseState::Parked:
      case BaseState::Starting: break;
    }
    last_state_ = state;
  }
  // The vehicle's angular acceleration, from the distinct samples.
  if (have_sample) angular_acceleration_.update(sample);
  switch (state) {
    case BaseState::Engaged: {
      // The held sample with the cue gain: the engine's conditioning blends it with rest,
      // f = (0, 0, g), ω = 0 (a fade never drops the driver by 1 g).
      if (!have_sample) return engine_.step(VehicleState{}, 0.0);
      VehicleState v = sample;
      v.dw_IV_V = angular_acceleration_.value();
      v.has_angular_acceleration = true;
      return engine_.step(v, cue_gain);
    }
    case BaseState::Engaging:
    case BaseState::Parking:
    case BaseState::Fault: {
      ramp_elapsed_ += dt;
      const LegState p = ramp_point();
      const EngineStatus s = engine_.step_legs(p);
      const LegState& c = engine_.output().legs_command;
      ramp_done_ = ramp_elapsed_ >= ramp_duration_ && (c.length - ramp_to_).cwiseAbs().maxCoeff() < 1e-4 &&
                   c.velocity.cwiseAbs().maxCoeff() < 1e-3;
      return s;
    }
    case BaseState::Starting: {  // hold where it is
      LegState p;
      p.length = engine_.output().legs_command.length;
      return engine_.step_legs(p);
    }
    case BaseState::Parked:
    default: {
      LegState p;
      p.length = park_;
      return engine_.step_legs(p);
    }
  }
}

}  // namespace motioncue
