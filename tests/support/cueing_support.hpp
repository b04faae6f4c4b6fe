#pragma once
// Cueing test helpers: the shipped tuning and vehicle, the thesis's Case 1 and 2 inputs
// (smoothed, docs/vehicle.md), and a single-bin DFT for frequency responses.

#include <complex>
#include <functional>

#include "motioncue/config/engine_config.hpp"
#include "motioncue/cueing/classical_washout.hpp"
#include "motioncue/engine/engine.hpp"
#include "motioncue/kinematics/inverse_kinematics.hpp"
#include "motioncue/vehicle/half_car.hpp"
#include "motioncue/vehicle/head_motion.hpp"
#include "motioncue/config/cueing_config.hpp"
#include "motioncue/config/vehicle_config.hpp"
#include "motioncue/vehicle/smooth_profile.hpp"
#include "support/test_support.hpp"

namespace motioncue::test {

inline const WashoutParams& default_washout() {
  static const WashoutParams p = load_washout_params(config_dir() / "cueing" / "default.toml");
  return p;
}
inline const VehicleParams& default_vehicle() {
  static const VehicleParams v = load_vehicle_params(config_dir() / "vehicles" / "passenger_car.toml");
  return v;
}

/// The thesis's cases (4.3) with the steps and ramp corners rounded over 0.2 s, starting
/// at t = 1 s: a_x = 5 m/s² for 4 s then down to 0 in 1 s; Case 2 adds a yaw rate of
/// 0.15 rad/s for 4 s, down to 0 in 1 s. Initial speed 10 m/s.
struct ThesisCase {
  SmoothProfile a_x, yaw_rate;
  double initial_speed = 10.0;
  double input_end = 6.0;  // s
};
inline ThesisCase thesis_case(int which) {
  ThesisCase c;
  c.a_x = SmoothProfile({{0, 0}, {1, 0}, {1, 5}, {5, 5}, {6, 0}}, 0.2);
  c.yaw_rate = which == 2 ? SmoothProfile({{0, 0}, {1, 0}, {1, 0.15}, {5, 0.15}, {6, 0}}, 0.2)
                          : SmoothProfile({{0, 0}}, 0.2);
  return c;
}

/// Runs a case through half-car → head → washout at step dt for `duration` seconds,
/// calling `sink(t, vehicle head motion, washout output)` after each step.
inline void run_case(int which, double dt, double duration,
                     const std::function<void(double, const HeadMotion&, const WashoutOutput&)>& sink,
                     const WashoutParams& wp = default_washout()) {
  const ThesisCase c = thesis_case(which);
  const VehicleParams& v = default_vehicle();
  HalfCar car(v.half_car, dt);
  car.reset(c.initial_speed);
  ClassicalWashout w(wp, dt);
  WashoutOutput out;
  const long n = std::lround(duration / dt);
  for (long i = 1; i <= n; ++i) {
    const double t = double(i) * dt;
    const VehicleState& s = car.step(c.a_x.value(t), c.yaw_rate.value(t));
    const HeadMotion h = head_motion(s, v.p_VoH_V, v.half_car.gravity);
    w.step(h, out);
    sink(t, h, out);
  }
}

/// Complex amplitude of y at ω from samples y(t_k), t_k = t0 + k·dt, over whole periods.
struct Dft {
  double omega, dt, t0;
  int n = 0;
  std::complex<double> acc{0.0, 0.0};
  void add(double t, double y) {
    acc += y * std::exp(std::complex<double>(0.0, -omega * t));
    ++n;
  }
  std::complex<double> amplitude() const { return acc * (2.0 / double(n)); }
};

/// Gain and phase (rad) of output/input for a sine input u = A sin(ωt) applied from t = 0,
/// measured after `settle` seconds over the smallest whole number of periods ≥ `min_span`.
inline std::complex<double> measure_response(double omega, double dt, double settle, double min_span,
                                             const std::function<double(double u, double t)>& system, double A) {
  const double period = 2 * M_PI / omega;
  const int periods = std::max(2, int(std::ceil(min_span / period)));
  const long n_settle = std::lround(settle / dt);
  const long n_meas = std::lround(periods * period / dt);
  Dft in{omega, dt, 0.0}, out{omega, dt, 0.0};
  for (long i = 1; i <= n_settle + n_meas; ++i) {
    const double t = double(i) * dt;
    const double u = A * std::sin(omega * t);
    const double y = system(u, t);
    if (i > n_settle) {
      in.add(t, u);
      out.add(t, y);
    }
  }
  return out.amplitude() / in.amplitude();
}

/// The OMCT frequencies ω_k = 10^(−1 + 0.2k), k = 0..11 (rad/s).
inline double omct_frequency(int k) { return std::pow(10.0, -1.0 + 0.2 * k); }

}  // namespace motioncue::test
