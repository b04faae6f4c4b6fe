#pragma once
/// \file
/// How the daemon's loop turns the newest accepted vehicle sample into the engine's input:
/// the sample is held between arrivals and blended with "at rest" by a cue gain g ∈ [0, 1]
/// that fades smoothly (a smoothstep over input_fade_time):
///  - g → 0 when no sane sample arrived for input_fade_after (the cue washes to neutral),
///    and back → 1 when samples resume;
///  - on a vehicle reset (reset_count changed), a sender restart (new session_id) or a new
///    source, the last sample before it is held while g → 0, then the new samples fade in
///    from 0 — a teleport or a restart never reaches the filters as a step.
/// The fades run on the monotonic clock, not on ticks: late ticks do not slow them down.
/// Pure logic on the daemon's monotonic clock. Real-time safe.

#include <algorithm>
#include <cstdint>

#include "motioncue/vehicle/vehicle_state.hpp"

namespace motioncue {

/// An accepted sample as the receive thread hands it over.
struct ReceivedSample {
  VehicleState state;        ///< time = the sender's utime (s)
  std::int64_t seq = -1;
  std::int32_t reset_count = 0;
  std::int64_t source_id = 0, session_id = 0;
  double receive_time = 0.0; ///< s, daemon CLOCK_MONOTONIC
};

class InputConditioner {
 public:
  /// `dt` (s): the nominal tick, the gain's step on the first tick.
  InputConditioner(double fade_after, double fade_time, double dt)
      : fade_after_(fade_after), fade_time_(std::max(fade_time, dt)), dt_(dt) {}

  void reset() noexcept {
    ramp_ = 0.0;
    age_ = 1e9;
    last_receive_ = 0.0;
    have_any_ = have_used_ = have_pending_ = false;
    resets_ = 0;
    last_tick_ = -1.0;
  }

  /// A newly accepted sample.
  void receive(const ReceivedSample& s) noexcept {
    last_receive_ = s.receive_time;
    have_any_ = true;
    if (have_pending_) {
      pending_ = s;  // still fading out: keep the newest post-reset sample waiting
      return;
    }
    if (have_used_ && (s.reset_count != used_.reset_count || s.session_id != used_.session_id ||
                       s.source_id != used_.source_id)) {
      pending_ = s;  // hold the old sample until the cue has faded out
      have_pending_ = true;
      ++resets_;
      return;
    }
    used_ = s;
    have_used_ = true;
  }

  /// Once per tick at time `now` (s, monotonic): moves the gain by the time since the last
  /// tick (a late tick moves it further: a fade takes fade_time whatever the ticks do).
  void tick(double now) noexcept {
    const double elapsed = last_tick_ < 0.0 ? dt_ : std::clamp(now - last_tick_, 0.0, fade_time_);
    last_tick_ = now;
    const double step = elapsed / fade_time_;
    age_ = have_any_ ? now - last_receive_ : 1e9;
    const bool fresh = have_used_ && age_ < fade_after_;
    const bool target_on = fresh && !have_pending_;
    ramp_ = std::clamp(ramp_ + (target_on ? step : -step), 0.0, 1.0);
    if (have_pending_ && ramp_ == 0.0) {  // faded out: switch to the post-reset samples
      used_ = pending_;
      have_pending_ = false;
    }
  }

  /// Smoothstep of the ramp: C¹, 0 and 1 at the ends.
  double gain() const noexcept { return ramp_ * ramp_ * (3.0 - 2.0 * ramp_); }
  bool fresh() const noexcept { return have_used_ && age_ < fade_after_; }
  double age() const noexcept { return age_; }
  bool have_sample() const noexcept { return have_used_; }
  const ReceivedSample& sample() const noexcept { return used_; }
  long resets() const noexcept { return resets_; }

 private:
  double fade_after_, fade_time_, dt_;
  double ramp_ = 0.0, age_ = 1e9, last_receive_ = 0.0, last_tick_ = -1.0;
  bool have_any_ = false, have_used_ = false, have_pending_ = false;
  ReceivedSample used_, pending_;
  long resets_ = 0;
};

}  // namespace motioncue
