#pragma once
/// \file
/// What a forward-kinematics solve reports (forward_kinematics.hpp solves).

#include <limits>

#include "motioncue/detail/enum_name.hpp"

namespace motioncue {

enum class FkStatus {
  Converged,     ///< residual and step below tolerance
  NotConverged,  ///< iteration limit or divergence: the leg lengths may have no solution
  NearSingular,  ///< converged, but J is close to singular: the pose is ill-determined
  JumpedBranch,  ///< converged to a different assembly mode (det J changed sign) or too far
  InvalidInput,  ///< a leg length is not finite or not positive
};

inline const char* to_string(FkStatus s) noexcept {
  return detail::enum_name(s, {"converged", "not_converged", "near_singular", "jumped_branch", "invalid_input"});
}

struct FkResult {
  FkStatus status = FkStatus::NotConverged;
  int iterations = 0;
  double residual = std::numeric_limits<double>::infinity();  ///< m, max |L(pose) − L*|
  /// Conditioning of the scaled J at the solution: the LU pivot ratio min|u_ii|/max|u_ii|,
  /// replaced by the reciprocal condition estimate (‖J‖₁‖J⁻¹‖₁)⁻¹ when the ratio is below 1e-2.
  double rcond = 0.0;
  bool ok() const noexcept { return status == FkStatus::Converged; }
};

}  // namespace motioncue
