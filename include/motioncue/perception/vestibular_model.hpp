#pragma once
/// \file
/// Vestibular perception (thesis 3.3, Tables 3-1 and 3-2): what the driver perceives of a
/// specific force (otoliths) and an angular rate (semicircular canals), per axis, as linear
/// filters without the nonlinear attenuator (eqs. 3.2, 3.3). The perception thresholds are
/// carried alongside for scoring (perception_error.hpp).
///   otolith:  f'/f = K (τ_a s + 1) / ((τ_L s + 1)(τ_s s + 1))
///   canal:    ω'/ω = T_L T_a s² / ((T_L s + 1)(T_s s + 1)(T_a s + 1))
/// Run the same model on the vehicle's and the simulator's head motion to compare them.
/// Construction allocates; step() is real-time safe.

#include <array>
#include <cmath>

#include "motioncue/perception/perceived.hpp"
#include "motioncue/cueing/lti_filter.hpp"
#include "motioncue/types.hpp"

namespace motioncue {

struct OtolithParams {
  Vector3 tau_L = Vector3::Constant(5.33);   ///< s
  Vector3 tau_s = Vector3::Constant(0.66);   ///< s
  Vector3 tau_a = Vector3::Constant(13.2);   ///< s
  Vector3 gain = Vector3::Constant(0.4);     ///< K
  Vector3 threshold = Vector3(0.17, 0.17, 0.28);  ///< d_TH, m/s²
};

struct CanalParams {
  Vector3 T_L = Vector3(5.3, 6.1, 10.2);     ///< s
  Vector3 T_s = Vector3::Constant(0.1);      ///< s
  Vector3 T_a = Vector3::Constant(30.0);     ///< s
  Vector3 threshold = Vector3(3.6, 3.0, 2.6) * (M_PI / 180.0);  ///< δ_TH, rad/s
};

inline ContinuousLti<2, 1> otolith_lti(double tau_L, double tau_s, double tau_a, double K) {
  Eigen::Matrix<double, 2, 1> den;
  den << 1.0 / (tau_L * tau_s), 1.0 / tau_L + 1.0 / tau_s;
  Eigen::Matrix<double, 1, 4> num = Eigen::Matrix<double, 1, 4>::Zero();
  num(0, 0) = K / (tau_L * tau_s);
  num(0, 1) = K * tau_a / (tau_L * tau_s);
  return phase_variable_lti<2, 1>(den, num);
}

inline ContinuousLti<3, 1> canal_lti(double T_L, double T_s, double T_a) {
  const double a = 1.0 / T_L, b = 1.0 / T_s, c = 1.0 / T_a;
  Eigen::Matrix<double, 3, 1> den;  // (s + a)(s + b)(s + c)
  den << a * b * c, a * b + b * c + a * c, a + b + c;
  Eigen::Matrix<double, 1, 5> num = Eigen::Matrix<double, 1, 5>::Zero();
  num(0, 2) = 1.0 / T_s;  // T_L T_a / (T_L T_s T_a)
  return phase_variable_lti<3, 1>(den, num);
}

class VestibularModel {
 public:
  VestibularModel(const OtolithParams& o, const CanalParams& c, double dt) : oto_params_(o), canal_params_(c) {
    for (int k = 0; k < 3; ++k) {
      oto_[std::size_t(k)] = DiscreteLti<2, 1>(otolith_lti(o.tau_L(k), o.tau_s(k), o.tau_a(k), o.gain(k)), dt);
      canal_[std::size_t(k)] = DiscreteLti<3, 1>(canal_lti(c.T_L(k), c.T_s(k), c.T_a(k)), dt);
    }
  }
  explicit VestibularModel(double dt) : VestibularModel(OtolithParams{}, CanalParams{}, dt) {}

  /// Steady state for a constant specific force f (e.g. (0, 0, g) at rest) and no rotation.
  void reset(const Vector3& f) noexcept {
    for (int k = 0; k < 3; ++k) {
      oto_[std::size_t(k)].reset(f(k));
      canal_[std::size_t(k)].reset(0.0);
    }
    f_in_ = f;
    w_in_.setZero();
  }

  /// One sample of specific force f (m/s²) and angular rate w (rad/s), head axes. A sample
  /// with a non-finite value is replaced by the last finite one (after reset(): the rest it
  /// was reset to): in the filters' states a NaN would stay for the rest of the run.
  const Perceived& step(const Vector3& f, const Vector3& w) noexcept {
    if (f.allFinite() && w.allFinite()) f_in_ = f, w_in_ = w;
    for (int k = 0; k < 3; ++k) {
      out_.f(k) = oto_[std::size_t(k)].step(f_in_(k))(0);
      out_.w(k) = canal_[std::size_t(k)].step(w_in_(k))(0);
    }
    return out_;
  }

  const OtolithParams& otolith() const noexcept { return oto_params_; }
  const CanalParams& canal() const noexcept { return canal_params_; }
  const DiscreteLti<2, 1>& otolith_filter(int axis) const { return oto_[std::size_t(axis)]; }
  const DiscreteLti<3, 1>& canal_filter(int axis) const { return canal_[std::size_t(axis)]; }

 private:
  OtolithParams oto_params_;
  CanalParams canal_params_;
  std::array<DiscreteLti<2, 1>, 3> oto_;
  std::array<DiscreteLti<3, 1>, 3> canal_;
  Vector3 f_in_ = Vector3::Zero(), w_in_ = Vector3::Zero();  // the last finite sample
  Perceived out_;
};

}  // namespace motioncue
