// The dense algebra of DiscreteLti and ContinuousLti (include/motioncue/cueing/lti_filter.hpp),
// compiled once for state dimensions 1 to kMaxLtiOrder (3: what the washout, the vestibular
// models, the half-car and the input conditioning use; each dimension more costs about 15 s of
// compilation at -O3).

#include "motioncue/cueing/lti_filter.hpp"

#include <Eigen/LU>
#include <unsupported/Eigen/MatrixFunctions>

namespace motioncue::detail {

template <int N>
void lti_discretize_foh(const Eigen::Matrix<double, N, N>& A, const Eigen::Matrix<double, N, 1>& B, double dt,
                        Eigen::Matrix<double, N, N>& Phi, Eigen::Matrix<double, N, 1>& Ga,
                        Eigen::Matrix<double, N, 1>& Gb) {
  constexpr int K = N + 2;
  Eigen::Matrix<double, K, K> G = Eigen::Matrix<double, K, K>::Zero();
  G.template topLeftCorner<N, N>() = A * dt;
  G.template block<N, 1>(0, N) = B * dt;
  G(N, N + 1) = 1.0;
  const Eigen::Matrix<double, K, K> X = G.exp();
  Phi = X.template topLeftCorner<N, N>();
  Ga = X.template block<N, 1>(0, N);
  Gb = X.template block<N, 1>(0, N + 1);
}

template <int N>
Eigen::Matrix<double, N, 1> lti_steady_state(const Eigen::Matrix<double, N, N>& A, const Eigen::Matrix<double, N, 1>& B,
                                             double u) noexcept {
  const Eigen::FullPivLU<Eigen::Matrix<double, N, N>> lu(A);
  return lu.isInvertible() ? Eigen::Matrix<double, N, 1>(-(lu.solve(B * u))) : Eigen::Matrix<double, N, 1>::Zero();
}

template <int N>
Eigen::Matrix<std::complex<double>, N, 1> lti_shifted_solve(const Eigen::Matrix<double, N, N>& A, std::complex<double> s,
                                                            const Eigen::Matrix<std::complex<double>, N, 1>& rhs) {
  using Mc = Eigen::Matrix<std::complex<double>, N, N>;
  const Mc S = s * Mc::Identity() - A.template cast<std::complex<double>>();
  return S.partialPivLu().solve(rhs);
}

#define MOTIONCUE_LTI_INSTANTIATE(N)                                                                          \
  template void lti_discretize_foh<N>(const Eigen::Matrix<double, N, N>&, const Eigen::Matrix<double, N, 1>&, \
                                      double, Eigen::Matrix<double, N, N>&, Eigen::Matrix<double, N, 1>&,     \
                                      Eigen::Matrix<double, N, 1>&);                                          \
  template Eigen::Matrix<double, N, 1> lti_steady_state<N>(const Eigen::Matrix<double, N, N>&,                \
                                                           const Eigen::Matrix<double, N, 1>&, double) noexcept; \
  template Eigen::Matrix<std::complex<double>, N, 1> lti_shifted_solve<N>(                                    \
      const Eigen::Matrix<double, N, N>&, std::complex<double>, const Eigen::Matrix<std::complex<double>, N, 1>&);
MOTIONCUE_LTI_INSTANTIATE(1)
MOTIONCUE_LTI_INSTANTIATE(2)
MOTIONCUE_LTI_INSTANTIATE(3)

}  // namespace motioncue::detail
