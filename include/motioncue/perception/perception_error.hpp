#pragma once
/// \file
/// Perception-error scoring: how far what the driver perceives on the simulator is from
/// what they would perceive in the vehicle. Both perceived signals come from the same
/// vestibular models (thesis 3.3, eqs. 3.2, 3.3, perception/vestibular_model.hpp), run on
/// the specific force and angular rate at the driver's head, head axes: in the vehicle
/// (EngineOutput::perceived_vehicle) and on the simulator's actual motion
/// (EngineOutput::perceived_simulator). Six axes: perceived specific force x, y, z (m/s²)
/// and perceived angular rate x, y, z (rad/s).
///
/// Per axis, with v(t) and s(t) the perceived vehicle and simulator signals, r the
/// perceived value at rest (K·g on z, 0 elsewhere), e = s − v and δ the perception
/// threshold of the axis (Tables 3-1, 3-2: 0.17, 0.17, 0.28 m/s²; 3.6, 3.0, 2.6 °/s):
///   rms_error      √(mean e²)
///   peak_error     max |e|
///   correlation    Pearson correlation of v and s (NaN when either is constant)
///   above_threshold_time   Σ dt over the samples with |e| > δ  (s)
///   false cue      |s − r| > δ and (s − r)(v − r) ≤ 0: the simulator makes the driver
///                  perceive motion in the direction opposite to the vehicle's, or where
///                  the vehicle has none; false_cues counts the onsets (samples where the
///                  condition becomes true), false_cue_time sums its duration (s).
///   error_index    √(mean over the six axes of (rms_error/δ)²): one dimensionless number,
///                  the RMS perception error in multiples of the threshold.
/// The thresholds apply to the model outputs because both models have unit gain in their
/// mid band (otolith K·τ_a/τ_L = 0.99 between 0.19 and 1.5 rad/s; canals ≈ 1 between
/// 0.1 and 10 rad/s), so a perceived difference of δ corresponds to a stimulus of about δ.
/// add() is noexcept and allocation-free (streaming sums), so the scorer can run in the
/// 1 kHz loop; scores() can be called any time.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "motioncue/perception/vestibular_model.hpp"
#include "motioncue/types.hpp"

namespace motioncue {

/// The six scored axes, in this order.
inline constexpr int kPerceptionAxes = 6;
/// "f_x", "f_y", "f_z", "w_x", "w_y", "w_z".
inline const char* perception_axis_name(int axis) noexcept {
  static constexpr const char* kNames[kPerceptionAxes] = {"f_x", "f_y", "f_z", "w_x", "w_y", "w_z"};
  return (axis >= 0 && axis < kPerceptionAxes) ? kNames[axis] : "unknown";
}
/// "mps2" for the specific-force axes, "radps" for the rate axes.
inline const char* perception_axis_unit(int axis) noexcept { return axis < 3 ? "mps2" : "radps"; }

/// Scores of one axis. Units: m/s² (f axes) or rad/s (w axes), time in s.
struct PerceptionAxisScore {
  double threshold = 0.0;             ///< δ of the axis
  double rms_error = 0.0;
  double peak_error = 0.0;
  double correlation = std::numeric_limits<double>::quiet_NaN();
  double above_threshold_time = 0.0;  ///< s with |s − v| > δ
  long false_cues = 0;                ///< onsets of a false cue
  double false_cue_time = 0.0;        ///< s
  double rms_vehicle = 0.0;           ///< √(mean (v − r)²), for scale
  double rms_simulator = 0.0;         ///< √(mean (s − r)²)
};

struct PerceptionScores {
  std::array<PerceptionAxisScore, kPerceptionAxes> axes{};
  long samples = 0;
  double duration = 0.0;     ///< s
  double error_index = 0.0;  ///< √(mean (rms_error/δ)²), dimensionless
};

/// Thresholds δ and the perceived values at rest r, per axis.
struct PerceptionReference {
  std::array<double, kPerceptionAxes> threshold{};
  std::array<double, kPerceptionAxes> rest{};

  /// From the vestibular parameters: δ from Tables 3-1/3-2, r = K·f_rest on the otolith
  /// axes (the otoliths' steady state for the at-rest specific force f_rest, m/s², head
  /// axes), 0 on the canal axes.
  static PerceptionReference from_models(const OtolithParams& o, const CanalParams& c,
                                         const Vector3& f_rest) noexcept {
    PerceptionReference r;
    for (int k = 0; k < 3; ++k) {
      r.threshold[std::size_t(k)] = o.threshold(k);
      r.threshold[std::size_t(k + 3)] = c.threshold(k);
      r.rest[std::size_t(k)] = o.gain(k) * f_rest(k);
      r.rest[std::size_t(k + 3)] = 0.0;
    }
    return r;
  }
};

class PerceptionErrorScorer {
 public:
  /// `dt`: the sample period (s) of add().
  PerceptionErrorScorer(const PerceptionReference& reference, double dt) noexcept : ref_(reference), dt_(dt) {}

  void reset() noexcept {
    n_ = 0;
    acc_ = {};
  }

  /// One sample of the perceived vehicle and simulator motion. Real-time safe.
  void add(const Perceived& vehicle, const Perceived& simulator) noexcept {
    ++n_;
    for (int k = 0; k < kPerceptionAxes; ++k) {
      const double v = k < 3 ? vehicle.f(k) : vehicle.w(k - 3);
      const double s = k < 3 ? simulator.f(k) : simulator.w(k - 3);
      Axis& a = acc_[std::size_t(k)];
      const double th = ref_.threshold[std::size_t(k)], r = ref_.rest[std::size_t(k)];
      const double e = s - v;
      a.sum_e2 += e * e;
      a.peak = std::max(a.peak, std::abs(e));
      if (std::abs(e) > th) a.above += 1;
      const double vd = v - r, sd = s - r;
      a.sum_v2 += vd * vd;
      a.sum_s2 += sd * sd;
      // Welford co-moments for the correlation (stable for long runs).
      const double n = double(n_);
      const double dv = vd - a.mean_v, ds = sd - a.mean_s;
      a.mean_v += dv / n;
      a.mean_s += ds / n;
      a.m2_v += dv * (vd - a.mean_v);
      a.m2_s += ds * (sd - a.mean_s);
      a.c_vs += dv * (sd - a.mean_s);
      const bool false_cue = std::abs(sd) > th && sd * vd <= 0.0;
      if (false_cue) {
        a.false_samples += 1;
        if (!a.in_false_cue) a.false_onsets += 1;
      }
      a.in_false_cue = false_cue;
    }
  }

  PerceptionScores scores() const noexcept {
    PerceptionScores out;
    out.samples = n_;
    out.duration = double(n_) * dt_;
    if (n_ == 0) return out;
    double index2 = 0.0;
    for (int k = 0; k < kPerceptionAxes; ++k) {
      const Axis& a = acc_[std::size_t(k)];
      PerceptionAxisScore& s = out.axes[std::size_t(k)];
      const double n = double(n_);
      s.threshold = ref_.threshold[std::size_t(k)];
      s.rms_error = std::sqrt(a.sum_e2 / n);
      s.peak_error = a.peak;
      const double denom = std::sqrt(a.m2_v * a.m2_s);
      // Constant signals (within rounding) have no correlation.
      const double tiny = 1e-24 * n;
      s.correlation = (a.m2_v > tiny && a.m2_s > tiny && denom > 0.0) ? a.c_vs / denom
                                                                       : std::numeric_limits<double>::quiet_NaN();
      s.above_threshold_time = double(a.above) * dt_;
      s.false_cues = a.false_onsets;
      s.false_cue_time = double(a.false_samples) * dt_;
      s.rms_vehicle = std::sqrt(a.sum_v2 / n);
      s.rms_simulator = std::sqrt(a.sum_s2 / n);
      const double q = s.threshold > 0.0 ? s.rms_error / s.threshold : 0.0;
      index2 += q * q;
    }
    out.error_index = std::sqrt(index2 / kPerceptionAxes);
    return out;
  }

  const PerceptionReference& reference() const noexcept { return ref_; }

 private:
  struct Axis {
    double sum_e2 = 0.0, peak = 0.0, sum_v2 = 0.0, sum_s2 = 0.0;
    double mean_v = 0.0, mean_s = 0.0, m2_v = 0.0, m2_s = 0.0, c_vs = 0.0;
    long above = 0, false_samples = 0, false_onsets = 0;
    bool in_false_cue = false;
  };
  PerceptionReference ref_;
  double dt_;
  long n_ = 0;
  std::array<Axis, kPerceptionAxes> acc_{};
};

}  // namespace motioncue
