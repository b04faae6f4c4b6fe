#include "motioncue/config/platform_config.hpp"

#include <cmath>

#include "readers.hpp"

namespace motioncue {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

// Tables and keys of a platform file (docs/config.md). Later stages add their tables here.
#define MC_PLATFORM_TABLES "geometry", "limits", "payload", "legs", "friction", "environment", "hydraulics"

}  // namespace

namespace io {

PlatformParams read_platform(const TomlFile& f) {
  using io::Range;
  f.root({});
  f.allow_tables({MC_PLATFORM_TABLES});
  PlatformParams p;
  {
    auto s = f.section("geometry", {"base_joints_m", "platform_joints_m", "neutral_height_m", "base_joint_axes"});
    p.p_BoBi_B = s.as("p_BoBi_B").points6("base_joints_m");
    p.p_PoPi_P = s.as("p_PoPi_P").points6("platform_joints_m");
    p.neutral_height = s.number("neutral_height_m", Range::positive());
    p.k_B = s.as("k_B").optional_points6("base_joint_axes");
  }
  {
    auto s = f.section("limits", {"leg_length_min_m", "leg_length_max_m", "leg_velocity_max_mps",
                                  "leg_acceleration_max_mps2", "base_joint_cone_max_deg",
                                  "platform_joint_cone_max_deg"});
    auto& l = p.limits;
    l.leg_length_min = s.number("leg_length_min_m", Range::positive());
    l.leg_length_max = s.number("leg_length_max_m", Range::positive());
    l.leg_velocity_max = s.number("leg_velocity_max_mps", Range::positive());
    l.leg_acceleration_max = s.number("leg_acceleration_max_mps2", Range::positive());
    l.base_joint_cone_max = s.number("base_joint_cone_max_deg", {0.0, 90.0, true, true}) * kDegToRad;
    l.platform_joint_cone_max = s.number("platform_joint_cone_max_deg", {0.0, 90.0, true, true}) * kDegToRad;
  }
  {
    auto s = f.section("payload", {"mass_kg", "cg_m", "inertia_kgm2"});
    p.payload.mass = s.number("mass_kg", Range::positive());
    p.payload.p_PoPcm_P = s.as("payload.p_PoPcm_P").vec3("cg_m");
    p.payload.I_Pcm_P = s.as("payload.I_Pcm_P").mat3("inertia_kgm2");
  }
  {
    auto s = f.section("legs", {"lower_mass_kg", "lower_cg_from_base_joint_m", "lower_inertia_kgm2",
                                "upper_mass_kg", "upper_cg_from_platform_joint_m", "upper_inertia_kgm2"});
    p.lower.mass = s.as("lower.mass").number("lower_mass_kg", Range::positive());
    p.lower.cg_distance = s.as("lower.cg_distance").number("lower_cg_from_base_joint_m", Range::non_negative());
    p.lower.inertia_tta = s.as("lower.inertia_tta").vec3("lower_inertia_kgm2", Range::positive());
    p.upper.mass = s.as("upper.mass").number("upper_mass_kg", Range::positive());
    p.upper.cg_distance = s.as("upper.cg_distance").number("upper_cg_from_platform_joint_m", Range::non_negative());
    p.upper.inertia_tta = s.as("upper.inertia_tta").vec3("upper_inertia_kgm2", Range::positive());
  }
  {
    auto s = f.section("friction", {"universal_joint_Nms_per_rad", "prismatic_joint_Ns_per_m",
                                    "spherical_joint_Nms_per_rad"});
    p.friction.universal = s.as("friction.universal").number("universal_joint_Nms_per_rad", Range::non_negative());
    p.friction.prismatic = s.as("friction.prismatic").number("prismatic_joint_Ns_per_m", Range::non_negative());
    p.friction.spherical = s.as("friction.spherical").number("spherical_joint_Nms_per_rad", Range::non_negative());
  }
  {
    auto s = f.section("environment", {"gravity_mps2"}, /*required=*/false);
    p.gravity = s.optional_number("gravity_mps2", Range::closed(9.7, 9.9)).value_or(9.81);
  }
  if (auto e = PlatformModel::validate(p)) f.fail_field(*e);
  return p;
}

}  // namespace io

PlatformModel load_platform(const std::filesystem::path& file) {
  return PlatformModel(load_platform_params(file));
}

}  // namespace motioncue
