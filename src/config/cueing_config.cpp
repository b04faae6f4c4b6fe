#include "motioncue/config/cueing_config.hpp"

#include <cmath>

#include "readers.hpp"

namespace motioncue {
namespace {

constexpr double kDeg = M_PI / 180.0;

}  // namespace

namespace io {

WashoutParams read_washout(const TomlFile& f, bool* gravity_given) {
  f.root({});
  f.allow_tables({"translational", "rotational", "tilt", "reference", "input_limits"});
  WashoutParams p;
  f.section("translational", {"x", "y", "z"});
  const char* trans[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    auto s = f.section(std::string("translational.") + trans[k],
                       {"gain", "deadband_mps2", "limit_mps2", "hp_frequency_radps", "hp_damping",
                        "hp_first_order_frequency_radps"});
    auto& c = p.translational[std::size_t(k)];
    c.scaling.gain = s.number("gain", Range::closed(0.0, 1.0));
    c.scaling.deadband = s.optional_number("deadband_mps2", Range::non_negative()).value_or(0.0);
    c.scaling.limit = s.number("limit_mps2", Range::positive());
    c.hp_frequency = s.number("hp_frequency_radps", Range::positive());
    c.hp_damping = s.number("hp_damping", Range::positive());
    c.hp_first_order_frequency = s.number("hp_first_order_frequency_radps", Range::non_negative());
  }
  f.section("rotational", {"roll", "pitch", "yaw"});
  const char* rot[3] = {"roll", "pitch", "yaw"};
  for (int k = 0; k < 3; ++k) {
    auto s = f.section(std::string("rotational.") + rot[k],
                       {"gain", "deadband_radps", "limit_radps", "hp_order", "hp_frequency_radps", "hp_damping"});
    auto& c = p.rotational[std::size_t(k)];
    c.scaling.gain = s.number("gain", Range::closed(0.0, 1.0));
    c.scaling.deadband = s.optional_number("deadband_radps", Range::non_negative()).value_or(0.0);
    c.scaling.limit = s.number("limit_radps", Range::positive());
    c.hp_order = s.integer("hp_order", 1, 2);
    c.hp_frequency = s.number("hp_frequency_radps", Range::positive());
    c.hp_damping = s.optional_number("hp_damping", Range::positive()).value_or(1.0);
  }
  {
    auto s = f.section("tilt", {"x", "y", "smoothing_frequency_radps"});
    p.tilt_smoothing_frequency = s.number("smoothing_frequency_radps", Range::positive());
  }
  const char* tilt[2] = {"x", "y"};
  for (int k = 0; k < 2; ++k) {
    auto s = f.section(std::string("tilt.") + tilt[k],
                       {"gain", "lp_frequency_radps", "lp_damping", "rate_limit_degps", "max_angle_deg"});
    auto& c = p.tilt[std::size_t(k)];
    c.gain = s.number("gain", Range::closed(0.0, 1.0));
    c.lp_frequency = s.number("lp_frequency_radps", Range::positive());
    c.lp_damping = s.number("lp_damping", Range::positive());
    c.rate_limit = s.number("rate_limit_degps", Range::positive()) * kDeg;
    c.max_angle = s.number("max_angle_deg", Range::positive()) * kDeg;
  }
  {
    auto s = f.section("reference", {"head_in_platform_m", "translational_frame", "gravity_mps2"});
    p.p_PoH_P = s.vec3("head_in_platform_m");
    const std::string frame =
        s.optional_choice("translational_frame", {"simulator_attitude", "reid_nahon"}).value_or("simulator_attitude");
    p.translational_frame =
        frame == "reid_nahon" ? TranslationalFrame::ReidNahon : TranslationalFrame::SimulatorAttitude;
    const std::optional<double> g = s.optional_number("gravity_mps2", Range::closed(9.7, 9.9));
    p.gravity = g.value_or(9.81);
    if (gravity_given) *gravity_given = g.has_value();
  }
  {
    auto s = f.section("input_limits", {"specific_force_mps2", "angular_rate_radps", "angular_acceleration_radps2"},
                       /*required=*/false);
    p.input_limits.specific_force = s.optional_number("specific_force_mps2", Range::positive()).value_or(30.0);
    p.input_limits.angular_rate = s.optional_number("angular_rate_radps", Range::positive()).value_or(3.0);
    p.input_limits.angular_acceleration =
        s.optional_number("angular_acceleration_radps2", Range::positive()).value_or(30.0);
  }
  if (auto e = WashoutParams::validate(p)) f.fail_field(*e);
  return p;
}

}  // namespace io

}  // namespace motioncue
