#pragma once
/// \file
/// Fixed-size Eigen types shared by every stage. Units are SI throughout
/// (m, s, rad, kg, N); frames follow docs/notation.md.

#include <array>
#include <cstddef>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace motioncue {

/// Number of legs of a Stewart platform.
inline constexpr std::size_t kLegs = 6;
/// Number of pose coordinates: x, y, z, roll, pitch, yaw.
inline constexpr int kPoseAxes = 6;

using Vector3 = Eigen::Matrix<double, 3, 1>;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix3 = Eigen::Matrix<double, 3, 3>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

/// One value per leg, leg i at index i - 1.
using LegVector = Vector6;
/// One 3-vector per leg.
using LegPoints = std::array<Vector3, kLegs>;

}  // namespace motioncue
