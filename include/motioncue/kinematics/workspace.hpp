#pragma once
/// \file
/// Workspace of the platform: whether a pose respects every limit of PlatformLimits
/// (leg stroke, base and platform joint cone angles), the largest excursion along each
/// of the six axes from neutral, and 2-D slices of the reachable set (thesis Fig. 2-4, 2-5).
/// check_workspace() and in_workspace() are real-time safe; the excursion and slice
/// functions allocate and are for configuration time and reports.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "motioncue/kinematics/inverse_kinematics.hpp"

namespace motioncue {

/// Which limit binds.
enum class WorkspaceLimit { None, LegLengthMin, LegLengthMax, BaseJointCone, PlatformJointCone };

inline const char* to_string(WorkspaceLimit l) noexcept {
  switch (l) {
    case WorkspaceLimit::None: return "none";
    case WorkspaceLimit::LegLengthMin: return "leg_length_min";
    case WorkspaceLimit::LegLengthMax: return "leg_length_max";
    case WorkspaceLimit::BaseJointCone: return "base_joint_cone";
    case WorkspaceLimit::PlatformJointCone: return "platform_joint_cone";
  }
  return "unknown";
}

/// Margins to every limit at one pose. Negative margins are violations.
struct WorkspaceCheck {
  bool inside = false;
  double stroke_margin = 0.0;          ///< m, min over legs of min(L − L_min, L_max − L)
  double base_cone_margin = 0.0;       ///< rad, min over legs of (cone_max − cone angle)
  double platform_cone_margin = 0.0;   ///< rad
  WorkspaceLimit limiting = WorkspaceLimit::None;  ///< the limit closest to binding (or violated)
  int leg = 0;                         ///< 1-based leg of `limiting`
};

/// Checks `pose` against every limit. Cone angles: base joint, the angle between the leg
/// direction and its neutral direction in {B}; platform joint, the same in {P}.
inline WorkspaceCheck check_workspace(const PlatformModel& model, const PlatformPose& pose) noexcept {
  LegGeometry geo;
  leg_geometry(model, pose, geo);
  const auto& lim = model.limits();
  WorkspaceCheck c;
  c.stroke_margin = c.base_cone_margin = c.platform_cone_margin = std::numeric_limits<double>::infinity();
  // Normalised margins pick the limiting constraint: stroke in units of half the stroke,
  // cones in units of their maximum.
  double worst = std::numeric_limits<double>::infinity();
  const double half_stroke = 0.5 * (lim.leg_length_max - lim.leg_length_min);
  for (std::size_t i = 0; i < kLegs; ++i) {
    const double L = geo.length[static_cast<Eigen::Index>(i)];
    const double m_min = L - lim.leg_length_min, m_max = lim.leg_length_max - L;
    const Vector3& s0 = model.neutral_directions()[i];
    const double cb = std::acos(std::clamp(geo.s_B[i].dot(s0), -1.0, 1.0));
    const double cp = std::acos(std::clamp((pose.R_BP.transpose() * geo.s_B[i]).dot(s0), -1.0, 1.0));
    const double m_b = lim.base_joint_cone_max - cb, m_p = lim.platform_joint_cone_max - cp;
    c.stroke_margin = std::min({c.stroke_margin, m_min, m_max});
    c.base_cone_margin = std::min(c.base_cone_margin, m_b);
    c.platform_cone_margin = std::min(c.platform_cone_margin, m_p);
    const std::array<std::pair<double, WorkspaceLimit>, 4> norm{{
        {m_min / half_stroke, WorkspaceLimit::LegLengthMin},
        {m_max / half_stroke, WorkspaceLimit::LegLengthMax},
        {m_b / lim.base_joint_cone_max, WorkspaceLimit::BaseJointCone},
        {m_p / lim.platform_joint_cone_max, WorkspaceLimit::PlatformJointCone}}};
    for (const auto& [v, which] : norm)
      if (v < worst) {
        worst = v;
        c.limiting = which;
        c.leg = int(i) + 1;
      }
  }
  c.inside = c.stroke_margin >= 0.0 && c.base_cone_margin >= 0.0 && c.platform_cone_margin >= 0.0;
  if (!std::isfinite(worst)) c.inside = false;
  return c;
}

/// True when `pose` respects every limit of the platform.
inline bool in_workspace(const PlatformModel& model, const PlatformPose& pose) noexcept {
  return check_workspace(model, pose).inside;
}

/// Largest excursion from neutral along one axis, the other five held at neutral.
struct AxisExcursion {
  double negative = 0.0;  ///< m or rad (≤ 0)
  double positive = 0.0;  ///< m or rad (≥ 0)
  WorkspaceLimit negative_limit = WorkspaceLimit::None;
  WorkspaceLimit positive_limit = WorkspaceLimit::None;
  int negative_leg = 0, positive_leg = 0;
};

namespace detail {
/// First exit of the workspace along base + r·dir, r ∈ [0, r_max]: scan, then bisect.
inline double first_exit(const PlatformModel& model, const Vector6& base, const Vector6& dir,
                         double r_max, double scan_step, double tol) {
  const auto inside = [&](double r) {
    return in_workspace(model, PlatformPose::from_xyzrpy(base + r * dir));
  };
  if (!inside(0.0)) return 0.0;
  double lo = 0.0;
  for (double r = scan_step; r <= r_max; r += scan_step) {
    if (!inside(r)) {
      double hi = r;
      while (hi - lo > tol) {
        const double mid = 0.5 * (lo + hi);
        (inside(mid) ? lo : hi) = mid;
      }
      return lo;
    }
    lo = r;
  }
  return r_max;
}
}  // namespace detail

/// Excursions along x, y, z (m) and roll, pitch, yaw (rad), in that order, to within
/// 1e-6 m or rad.
inline std::array<AxisExcursion, 6> axis_excursions(const PlatformModel& model) {
  std::array<AxisExcursion, 6> out{};
  for (int k = 0; k < kPoseAxes; ++k) {
    const bool lin = k < 3;
    const double r_max = lin ? 2.0 : M_PI / 2, step = lin ? 0.005 : 0.005;
    Vector6 dir = Vector6::Zero();
    dir(k) = 1.0;
    const double pos = detail::first_exit(model, Vector6::Zero(), dir, r_max, step, 1e-7);
    const double neg = detail::first_exit(model, Vector6::Zero(), -dir, r_max, step, 1e-7);
    out[k].positive = pos;
    out[k].negative = -neg;
    Vector6 q = Vector6::Zero();
    q(k) = pos + 1e-6;
    auto c = check_workspace(model, PlatformPose::from_xyzrpy(q));
    out[k].positive_limit = c.limiting;
    out[k].positive_leg = c.leg;
    q(k) = -neg - 1e-6;
    c = check_workspace(model, PlatformPose::from_xyzrpy(q));
    out[k].negative_limit = c.limiting;
    out[k].negative_leg = c.leg;
  }
  return out;
}

/// Boundary of a 2-D slice of the workspace through `base` (xyzrpy) in the plane of pose
/// coordinates (axis_a, axis_b) (0..5 = x, y, z, roll, pitch, yaw): for `rays` directions
/// θ, the first exit r(θ) along base + r·(cos θ e_a + sin θ e_b). Returns (a, b) points.
inline std::vector<std::array<double, 2>> slice_boundary(const PlatformModel& model, int axis_a,
                                                         int axis_b, const Vector6& base, int rays) {
  std::vector<std::array<double, 2>> pts;
  pts.reserve(std::size_t(rays) + 1);
  const bool lin = axis_a < 3 && axis_b < 3;
  for (int j = 0; j <= rays; ++j) {
    const double th = 2.0 * M_PI * double(j % rays) / double(rays);
    Vector6 dir = Vector6::Zero();
    dir(axis_a) = std::cos(th);
    dir(axis_b) = std::sin(th);
    const double r = detail::first_exit(model, base, dir, lin ? 2.0 : M_PI / 2, 0.002, 1e-6);
    pts.push_back({base(axis_a) + r * dir(axis_a), base(axis_b) + r * dir(axis_b)});
  }
  return pts;
}

}  // namespace motioncue
