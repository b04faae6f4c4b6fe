#include "motioncue/config/vehicle_config.hpp"

#include <cmath>

#include "readers.hpp"

namespace motioncue {

namespace io {

VehicleParams read_vehicle(const TomlFile& f) {
  f.root({});
  f.allow_tables({"vehicle", "mass", "geometry", "suspension", "driver"});
  VehicleParams v;
  {
    auto s = f.section("vehicle", {"name", "description"});
    v.name = s.string("name");
    (void)s.optional_string("description");
  }
  HalfCarParams& p = v.half_car;
  {
    auto s = f.section("mass", {"sprung_mass_kg", "unsprung_mass_per_wheel_kg"});
    p.sprung_mass = s.number("sprung_mass_kg", Range::positive());
    p.unsprung_mass = s.as("unsprung_mass").number("unsprung_mass_per_wheel_kg", Range::non_negative());
  }
  {
    auto s = f.section("geometry", {"wheelbase_m", "cg_to_front_axle_m", "track_m", "cg_to_left_wheels_m", "cg_height_m"});
    p.wheelbase = s.number("wheelbase_m", Range::positive());
    p.cg_to_front_axle = s.number("cg_to_front_axle_m", Range::positive());
    p.track = s.number("track_m", Range::positive());
    p.cg_to_left_wheels = s.number("cg_to_left_wheels_m", Range::positive());
    p.cg_height = s.number("cg_height_m", Range::positive());
  }
  {
    auto s = f.section("suspension", {"front_axle_rate_N_per_m", "rear_axle_rate_N_per_m", "left_side_rate_N_per_m",
                                      "right_side_rate_N_per_m", "body_mode_frequency_Hz", "body_mode_damping"});
    p.front_axle_rate = s.number("front_axle_rate_N_per_m", Range::positive());
    p.rear_axle_rate = s.number("rear_axle_rate_N_per_m", Range::positive());
    p.left_side_rate = s.number("left_side_rate_N_per_m", Range::positive());
    p.right_side_rate = s.number("right_side_rate_N_per_m", Range::positive());
    p.body_mode_frequency = s.number("body_mode_frequency_Hz", Range::positive()) * 2.0 * M_PI;
    p.body_mode_damping = s.number("body_mode_damping", Range::positive());
  }
  {
    auto s = f.section("driver", {"head_from_cg_m"});
    v.p_VoH_V = s.vec3("head_from_cg_m");
    if (v.p_VoH_V.norm() > 10.0) s.fail("head_from_cg_m", "is more than 10 m from the CG; expected metres");
  }
  if (auto e = HalfCarParams::validate(p)) f.fail_field(*e);
  return v;
}

}  // namespace io

}  // namespace motioncue
