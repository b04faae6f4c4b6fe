#pragma once
/// \file
/// The cueing algorithms' input check (classical washout and MPC alike): a head motion with
/// a non-finite field is replaced by the last good one (so nothing non-finite reaches a
/// filter or a plan), and a magnitude beyond the limits is clamped per axis, on the
/// specific force's deviation from rest (0, 0, g). Real-time safe.

#include <algorithm>
#include <cmath>

#include "motioncue/cueing/washout_output.hpp"
#include "motioncue/cueing/washout_params.hpp"
#include "motioncue/vehicle/head_motion.hpp"

namespace motioncue {

class HeadInputGate {
 public:
  HeadInputGate(const WashoutInputLimits& limits, double gravity) : lim_(limits), g_(gravity) { reset(); }

  /// The last good sample is the driver at rest.
  void reset() noexcept {
    last_good_ = HeadMotion{};
    last_good_.f_H = Vector3(0.0, 0.0, g_);
  }

  /// `in`: the head motion to use; `f_dev`: its specific force minus (0, 0, g).
  WashoutStatus check(const HeadMotion& raw, HeadMotion& in, Vector3& f_dev) noexcept {
    WashoutStatus status = WashoutStatus::Ok;
    in = raw;
    if (!(in.f_H.allFinite() && in.w_H.allFinite() && in.dw_H.allFinite())) {
      in = last_good_;
      status = WashoutStatus::InputRejected;
    }
    const Vector3 f_rest(0.0, 0.0, g_);
    f_dev = in.f_H - f_rest;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(f_dev(k)) > lim_.specific_force || std::abs(in.w_H(k)) > lim_.angular_rate ||
          std::abs(in.dw_H(k)) > lim_.angular_acceleration) {
        if (status == WashoutStatus::Ok) status = WashoutStatus::InputLimited;
        f_dev(k) = clamp(f_dev(k), lim_.specific_force);
        in.w_H(k) = clamp(in.w_H(k), lim_.angular_rate);
        in.dw_H(k) = clamp(in.dw_H(k), lim_.angular_acceleration);
      }
    }
    if (status != WashoutStatus::InputRejected) {
      last_good_ = in;
      last_good_.f_H = f_dev + f_rest;
    }
    return status;
  }

 private:
  static double clamp(double v, double lim) noexcept { return std::max(-lim, std::min(lim, v)); }

  WashoutInputLimits lim_;
  double g_;
  HeadMotion last_good_;
};

}  // namespace motioncue
