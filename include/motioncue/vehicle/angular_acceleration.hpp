#pragma once
/// \file
/// The vehicle's angular acceleration when a sample does not carry one: the slope of the
/// angular rate between the last two distinct samples (the derivative of the linearly
/// interpolated rate), held while a sample repeats (same time stamp). A sample that carries
/// its angular acceleration sets it. When the sender's clock steps back, the sample becomes
/// the new reference and the next distinct sample gives the slope again (the estimate is
/// never frozen on the value before the step). Non-finite samples are ignored. Real-time safe.

#include "motioncue/vehicle/vehicle_state.hpp"

namespace motioncue {

class AngularAccelerationEstimate {
 public:
  void reset() noexcept {
    have_last_ = false;
    dw_.setZero();
  }

  /// Takes `v` into account; returns the estimate (rad/s², vehicle axes) for it.
  const Vector3& update(const VehicleState& v) noexcept {
    if (!v.finite()) return dw_;
    if (!have_last_ || v.time > last_.time) {
      if (v.has_angular_acceleration) dw_ = v.dw_IV_V;
      else if (have_last_) dw_ = (v.w_IV_V - last_.w_IV_V) / (v.time - last_.time);
      last_ = v;
      have_last_ = true;
    } else if (v.time < last_.time) {  // the clock stepped back: re-reference
      if (v.has_angular_acceleration) dw_ = v.dw_IV_V;
      last_ = v;
    }
    return dw_;
  }

  const Vector3& value() const noexcept { return dw_; }

 private:
  VehicleState last_;
  bool have_last_ = false;
  Vector3 dw_ = Vector3::Zero();
};

}  // namespace motioncue
