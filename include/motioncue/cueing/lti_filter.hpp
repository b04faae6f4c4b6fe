#pragma once
/// \file
/// Linear time-invariant filters discretised exactly for a piecewise-linear input
/// (first-order hold, "triangle hold"): x_{k+1} = Φ x_k + Γ_a u_k + Γ_b (u_{k+1} − u_k),
/// with Φ = e^{AT}, Γ_a = ∫₀ᵀ e^{Aη} dη B, Γ_b = (1/T) ∫₀ᵀ e^{Aη}(T − η) dη B, from one
/// matrix exponential of the augmented system. Sampled at any rate, a smooth input gives
/// the same output to O(T²), which makes the washout independent of its step size.
/// Several outputs share one state, each y = C x + D u + E u̇ (u̇ the slope of the
/// interpolated input), so position, velocity and acceleration of a channel are exact
/// derivatives of one another.
/// Construction (configuration time) allocates; step() does not and never throws.
///
/// The dense linear algebra of construction, reset and the frequency responses (a matrix
/// exponential and LU factorisations) is compiled once, in the core library
/// (src/core/cueing/lti_filter.cpp), for state dimensions 1 to kMaxLtiOrder (3): instantiated
/// in every file that includes this header it cost each of them 10-20 s of compilation.

#include <complex>

#include <Eigen/Core>

namespace motioncue {

/// The largest state dimension N the library instantiates DiscreteLti's algebra for.
inline constexpr int kMaxLtiOrder = 3;

namespace detail {
/// First-order-hold discretisation: Φ = e^{AT}, Γ_a, Γ_b from one exponential of the
/// augmented (N + 2)-square matrix.
template <int N>
void lti_discretize_foh(const Eigen::Matrix<double, N, N>& A, const Eigen::Matrix<double, N, 1>& B, double dt,
                        Eigen::Matrix<double, N, N>& Phi, Eigen::Matrix<double, N, 1>& Ga,
                        Eigen::Matrix<double, N, 1>& Gb);
/// Steady state x = −A⁻¹ B u, or zero if A is singular. Fixed size: allocates nothing.
template <int N>
Eigen::Matrix<double, N, 1> lti_steady_state(const Eigen::Matrix<double, N, N>& A, const Eigen::Matrix<double, N, 1>& B,
                                             double u) noexcept;
/// (sI − A)⁻¹ rhs, by partial-pivoting LU.
template <int N>
Eigen::Matrix<std::complex<double>, N, 1> lti_shifted_solve(const Eigen::Matrix<double, N, N>& A, std::complex<double> s,
                                                            const Eigen::Matrix<std::complex<double>, N, 1>& rhs);

#define MOTIONCUE_LTI_EXTERN(N)                                                                                      \
  extern template void lti_discretize_foh<N>(const Eigen::Matrix<double, N, N>&, const Eigen::Matrix<double, N, 1>&, \
                                             double, Eigen::Matrix<double, N, N>&, Eigen::Matrix<double, N, 1>&,     \
                                             Eigen::Matrix<double, N, 1>&);                                          \
  extern template Eigen::Matrix<double, N, 1> lti_steady_state<N>(const Eigen::Matrix<double, N, N>&,                \
                                                                  const Eigen::Matrix<double, N, 1>&, double) noexcept; \
  extern template Eigen::Matrix<std::complex<double>, N, 1> lti_shifted_solve<N>(                                    \
      const Eigen::Matrix<double, N, N>&, std::complex<double>, const Eigen::Matrix<std::complex<double>, N, 1>&);
MOTIONCUE_LTI_EXTERN(1)
MOTIONCUE_LTI_EXTERN(2)
MOTIONCUE_LTI_EXTERN(3)
#undef MOTIONCUE_LTI_EXTERN
}  // namespace detail

/// Continuous-time single-input state space with M outputs y = C x + D u + E du/dt.
template <int N, int M>
struct ContinuousLti {
  Eigen::Matrix<double, N, N> A = Eigen::Matrix<double, N, N>::Zero();
  Eigen::Matrix<double, N, 1> B = Eigen::Matrix<double, N, 1>::Zero();
  Eigen::Matrix<double, M, N> C = Eigen::Matrix<double, M, N>::Zero();
  Eigen::Matrix<double, M, 1> D = Eigen::Matrix<double, M, 1>::Zero();
  Eigen::Matrix<double, M, 1> E = Eigen::Matrix<double, M, 1>::Zero();

  /// H_m(jω) = C_m (jωI − A)⁻¹ B + D_m + jω E_m.
  std::complex<double> response(int m, double omega) const {
    const std::complex<double> jw(0.0, omega);
    const Eigen::Matrix<std::complex<double>, N, 1> x =
        detail::lti_shifted_solve<N>(A, jw, B.template cast<std::complex<double>>());
    return (C.row(m).template cast<std::complex<double>>() * x)(0) + D(m) + jw * E(m);
  }
};

/// Phase-variable realisation of num_m(s)/den(s) for each output m. `den` holds the
/// coefficients of a monic denominator of degree N, lowest power first, without the
/// leading 1: s^N + den[N−1] s^{N−1} + … + den[0]. Each numerator (lowest power first)
/// may have degree up to N + 1 (one derivative of the input).
template <int N, int M>
ContinuousLti<N, M> phase_variable_lti(const Eigen::Matrix<double, N, 1>& den,
                                       const Eigen::Matrix<double, M, N + 2>& num) {
  ContinuousLti<N, M> c;
  for (int i = 0; i + 1 < N; ++i) c.A(i, i + 1) = 1.0;
  c.A.row(N - 1) = -den.transpose();
  c.B(N - 1) = 1.0;
  for (int m = 0; m < M; ++m) {
    Eigen::Matrix<double, N + 2, 1> p = num.row(m).transpose();
    // den as a full polynomial of degree N (monic).
    Eigen::Matrix<double, N + 2, 1> d = Eigen::Matrix<double, N + 2, 1>::Zero();
    d.template head<N>() = den;
    d(N) = 1.0;
    // p −= E·s·d  (removes degree N+1)
    c.E(m) = p(N + 1);
    for (int i = 0; i <= N; ++i) p(i + 1) -= c.E(m) * d(i);
    // p −= D·d  (removes degree N)
    c.D(m) = p(N);
    for (int i = 0; i <= N; ++i) p(i) -= c.D(m) * d(i);
    c.C.row(m) = p.template head<N>().transpose();
  }
  return c;
}

/// Second-order low-pass ω²/(s² + 2ζωs + ω²) with outputs value, rate, acceleration.
inline ContinuousLti<2, 3> lowpass2(double omega, double zeta) {
  Eigen::Matrix<double, 2, 1> den;
  den << omega * omega, 2.0 * zeta * omega;
  Eigen::Matrix<double, 3, 4> num = Eigen::Matrix<double, 3, 4>::Zero();
  num(0, 0) = num(1, 1) = num(2, 2) = omega * omega;
  return phase_variable_lti<2, 3>(den, num);
}

template <int N, int M>
class DiscreteLti {
  static_assert(N >= 1 && N <= kMaxLtiOrder,
                "DiscreteLti: the library instantiates state dimensions 1 to kMaxLtiOrder (lti_filter.cpp)");

 public:
  using Output = Eigen::Matrix<double, M, 1>;

  DiscreteLti() = default;
  /// Discretises `c` for sample period dt (s) with a first-order hold.
  DiscreteLti(const ContinuousLti<N, M>& c, double dt) : c_(c), dt_(dt) {
    detail::lti_discretize_foh<N>(c.A, c.B, dt, Phi_, Ga_, Gb_);
    reset(0.0);
  }

  /// Steady state for a constant input u (zero state if A is singular).
  void reset(double u) noexcept {
    x_ = detail::lti_steady_state<N>(c_.A, c_.B, u);
    u_ = u;
    y_ = c_.C * x_ + c_.D * u;
  }

  /// Advances one period to the new input sample u; returns the outputs at the new time.
  const Output& step(double u) noexcept {
    x_ = Phi_ * x_ + Ga_ * u_ + Gb_ * (u - u_);
    y_ = c_.C * x_ + c_.D * u + c_.E * ((u - u_) / dt_);
    u_ = u;
    return y_;
  }

  const Output& output() const noexcept { return y_; }
  const Eigen::Matrix<double, N, 1>& state() const noexcept { return x_; }
  double dt() const noexcept { return dt_; }
  const ContinuousLti<N, M>& continuous() const noexcept { return c_; }

  /// Exact frequency response of the discrete filter at ω (rad/s), output m:
  /// C (zI − Φ)⁻¹ [(Γ_a − Γ_b) + Γ_b z] + D + E (1 − z⁻¹)/T with z = e^{jωT}.
  std::complex<double> response(int m, double omega) const {
    using Vc = Eigen::Matrix<std::complex<double>, N, 1>;
    const std::complex<double> z = std::exp(std::complex<double>(0.0, omega * dt_));
    const Vc rhs = (Ga_ - Gb_).template cast<std::complex<double>>() + z * Gb_.template cast<std::complex<double>>();
    const Vc x = detail::lti_shifted_solve<N>(Phi_, z, rhs);
    return (c_.C.row(m).template cast<std::complex<double>>() * x)(0) + c_.D(m) +
           c_.E(m) * (1.0 - 1.0 / z) / dt_;
  }

 private:
  ContinuousLti<N, M> c_;
  double dt_ = 1.0;
  Eigen::Matrix<double, N, N> Phi_ = Eigen::Matrix<double, N, N>::Identity();
  Eigen::Matrix<double, N, 1> Ga_ = Eigen::Matrix<double, N, 1>::Zero();
  Eigen::Matrix<double, N, 1> Gb_ = Eigen::Matrix<double, N, 1>::Zero();
  Eigen::Matrix<double, N, 1> x_ = Eigen::Matrix<double, N, 1>::Zero();
  double u_ = 0.0;
  Output y_ = Output::Zero();
};

}  // namespace motioncue
