#pragma once
/// \file
/// What the driver perceives (vestibular_model.hpp computes it).

#include "motioncue/types.hpp"

namespace motioncue {

/// Perceived specific force (m/s²) and angular rate (rad/s), head axes.
struct Perceived {
  Vector3 f = Vector3::Zero();
  Vector3 w = Vector3::Zero();
};

}  // namespace motioncue
