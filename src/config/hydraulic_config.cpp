#include "motioncue/config/hydraulic_config.hpp"

#include "motioncue/config/platform_config.hpp"
#include "readers.hpp"

namespace motioncue {
namespace {

constexpr double kBar = 1e5;         // Pa
constexpr double kLpm = 1e-3 / 60;   // m³/s
constexpr double kCm2 = 1e-4;        // m²

}  // namespace

namespace io {

HydraulicParams read_hydraulics(const TomlFile& f, const PlatformParams& platform) {
  auto s = f.section("hydraulics",
                     {"supply_pressure_bar", "bulk_modulus_bar", "piston_area_cm2", "total_volume_L",
                      "leakage_Lpm_per_bar", "valve_rated_flow_Lpm", "valve_rated_pressure_drop_bar",
                      "valve_rated_current_mA", "moving_mass_kg", "viscous_damping_Ns_per_m", "pump_flow_max_Lpm",
                      "pump_power_max_kW", "end_stop_stiffness_N_per_m", "end_stop_damping_Ns_per_m"});
  HydraulicParams p;
  p.supply_pressure = s.number("supply_pressure_bar", Range::open_closed(0.0, 1000.0)) * kBar;
  p.bulk_modulus = s.number("bulk_modulus_bar", Range::closed(1000.0, 30000.0)) * kBar;
  p.piston_area = s.number("piston_area_cm2", Range::positive()) * kCm2;
  p.total_volume = s.number("total_volume_L", Range::positive()) * 1e-3;
  p.leakage = s.number("leakage_Lpm_per_bar", Range::non_negative()) * kLpm / kBar;
  p.valve_rated_flow = s.number("valve_rated_flow_Lpm", Range::positive()) * kLpm;
  p.valve_rated_pressure_drop = s.number("valve_rated_pressure_drop_bar", Range::positive()) * kBar;
  p.valve_rated_current = s.number("valve_rated_current_mA", Range::positive()) * 1e-3;
  p.moving_mass = s.number("moving_mass_kg", Range::positive());
  p.viscous_damping = s.number("viscous_damping_Ns_per_m", Range::non_negative());
  p.pump_flow_max = s.number("pump_flow_max_Lpm", Range::positive()) * kLpm;
  p.pump_power_max = s.number("pump_power_max_kW", Range::positive()) * 1e3;
  p.end_stop_stiffness = s.optional_number("end_stop_stiffness_N_per_m", Range::positive()).value_or(p.end_stop_stiffness);
  p.end_stop_damping = s.optional_number("end_stop_damping_Ns_per_m", Range::non_negative()).value_or(p.end_stop_damping);
  // The end stops are the platform's leg length limits, read from [limits] of the same file.
  p.stroke_min = platform.limits.leg_length_min;
  p.stroke_max = platform.limits.leg_length_max;
  f.bind("stroke_min", "limits", "leg_length_min_m");
  f.bind("stroke_max", "limits", "leg_length_max_m");
  if (auto e = HydraulicParams::validate(p)) f.fail_field(*e);
  // The piston and rods are part of the leg's upper part, whose inertia the inverse dynamics
  // already carries; the plant takes M·L̈ of it back out (actuator_load.hpp). A larger M
  // would give the platform a negative mass somewhere.
  if (p.moving_mass > platform.upper.mass * (1.0 + 1e-12))
    f.fail(f.line_of("hydraulics", "moving_mass_kg"), "[hydraulics] moving_mass_kg",
           "is " + detail::fmt(p.moving_mass) + " kg; must be <= [legs] upper_mass_kg = " +
               detail::fmt(platform.upper.mass) + " kg (the piston and rods are part of the upper leg)");
  return p;
}

bool has_hydraulics(const TomlFile& f) { return f.line_of("hydraulics", "") > 0; }

}  // namespace io

HydraulicParams load_hydraulic_params(const std::filesystem::path& platform_file) {
  const io::TomlFile f(platform_file);
  return io::read_hydraulics(f, io::read_platform(f));
}

std::optional<HydraulicParams> load_hydraulic_params_if_present(const std::filesystem::path& platform_file) {
  const io::TomlFile f(platform_file);
  const PlatformParams platform = io::read_platform(f);
  if (!io::has_hydraulics(f)) return std::nullopt;
  return io::read_hydraulics(f, platform);
}

}  // namespace motioncue
