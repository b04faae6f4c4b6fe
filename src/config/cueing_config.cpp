#include "motioncue/config/cueing_config.hpp"

#include <cmath>

#include "readers.hpp"

namespace motioncue {
namespace {

constexpr double kDeg = M_PI / 180.0;

// An array of exactly N non-negative numbers under `key` (bound to `field`), each times
// `scale`; `axes` names them in the error for a wrong count.
template <std::size_t N>
void read_array(const io::TomlSection& s, const char* key, const char* field, const char* axes, std::array<double, N>& out,
                double scale = 1.0) {
  const std::vector<double> v = s.as(field).numbers(key, N, io::Range::non_negative());
  if (v.size() != N) s.fail(key, "has " + std::to_string(v.size()) + " values; must have " + std::to_string(N) + " (" + axes + ")");
  for (std::size_t k = 0; k < N; ++k) out[k] = v[k] * scale;
}

}  // namespace

namespace io {

// [reference] and [input_limits]: the simulator's reference, shared by both algorithms.
void read_reference(const TomlFile& f, WashoutParams& p, bool* gravity_given, bool frame) {
  {
    auto s = frame ? f.section("reference", {"head_in_platform_m", "translational_frame", "gravity_mps2"})
                   : f.section("reference", {"head_in_platform_m", "gravity_mps2"});
    p.p_PoH_P = s.vec3("head_in_platform_m");
    if (frame) {
      const std::string fr =
          s.optional_choice("translational_frame", {"simulator_attitude", "reid_nahon"}).value_or("simulator_attitude");
      p.translational_frame = fr == "reid_nahon" ? TranslationalFrame::ReidNahon : TranslationalFrame::SimulatorAttitude;
    }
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
}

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
  read_reference(f, p, gravity_given, /*frame=*/true);
  if (auto e = WashoutParams::validate(p)) f.fail_field(*e);
  return p;
}

MpcParams read_mpc(const TomlFile& f, WashoutParams& reference, bool* gravity_given, double dt) {
  f.root({});
  f.allow_tables({"mpc", "reference", "input_limits"});
  MpcParams p;
  {
    auto s = f.section("mpc", {"step_ms", "blocks_steps", "prediction", "decay_time_s", "trend_time_s", "trend_filter_s",
                               "max_iterations", "weights", "limits"});
    p.step = s.as("step").number("step_ms", Range::positive()) * 1e-3;
    const std::vector<double> b = s.as("blocks").numbers("blocks_steps", 1, Range::closed(1.0, 1000.0));
    p.blocks.clear();
    for (double v : b) {
      if (v != std::floor(v)) s.fail("blocks_steps", "has " + detail::fmt(v) + "; each block is a whole number of steps");
      p.blocks.push_back(int(v));
    }
    const std::string pred = s.choice("prediction", {"hold", "decay", "preview"});
    p.prediction = pred == "hold" ? MpcPrediction::Hold : pred == "decay" ? MpcPrediction::Decay : MpcPrediction::Preview;
    p.decay_time = s.optional_number("decay_time_s", Range::positive()).value_or(p.decay_time);
    if (s.has("trend_time_s")) read_array(s, "trend_time_s", "trend_time", "f_x, f_y, f_z, w_x, w_y, w_z", p.trend_time);
    p.trend_filter_time = s.as("trend_filter_time").optional_number("trend_filter_s", Range::positive()).value_or(p.trend_filter_time);
    p.max_iterations = s.optional_integer("max_iterations", 10, 100000).value_or(p.max_iterations);
  }
  {
    auto s = f.section("mpc.weights", {"perception", "neutral_position", "neutral_velocity", "acceleration", "jerk",
                                       "terminal_position", "terminal_velocity", "false_cue", "false_cue_margin",
                                       "perceived_rate_error"});
    const char* six = "f_x, f_y, f_z, w_x, w_y, w_z";
    read_array(s, "perception", "perception_weight", six, p.perception_weight);
    read_array(s, "jerk", "jerk_weight", six, p.jerk_weight);
    if (s.has("false_cue")) read_array(s, "false_cue", "false_cue_weight", six, p.false_cue_weight);
    p.false_cue_margin = s.as("false_cue_margin").optional_number("false_cue_margin", Range::positive()).value_or(p.false_cue_margin);
    if (s.has("perceived_rate_error"))
      read_array(s, "perceived_rate_error", "perceived_rate_error_weight", "x, y, z", p.perceived_rate_error_weight);
    p.neutral_position_weight = s.as("neutral_position_weight").number("neutral_position", Range::non_negative());
    p.neutral_velocity_weight = s.as("neutral_velocity_weight").number("neutral_velocity", Range::non_negative());
    p.acceleration_weight = s.as("acceleration_weight").optional_number("acceleration", Range::non_negative()).value_or(0.0);
    p.terminal_position_weight = s.as("terminal_position_weight").number("terminal_position", Range::non_negative());
    p.terminal_velocity_weight = s.as("terminal_velocity_weight").number("terminal_velocity", Range::non_negative());
  }
  {
    auto s = f.section("mpc.limits", {"stroke_margin_m", "leg_velocity_max_mps", "leg_acceleration_max_mps2",
                                      "approach_rate_per_s", "stroke_use_max", "roll_rate_max_degps",
                                      "pitch_rate_max_degps", "perceived_rate_error_max_degps", "lateral_stroke_use_max"});
    p.stroke_margin = s.number("stroke_margin_m", Range::non_negative());
    p.leg_velocity_max = s.number("leg_velocity_max_mps", Range::positive());
    p.leg_acceleration_max = s.number("leg_acceleration_max_mps2", Range::positive());
    p.approach_rate = s.as("approach_rate").number("approach_rate_per_s", Range::positive());
    p.stroke_use_max = s.number("stroke_use_max", Range::positive());
    p.lateral_stroke_use_max =
        s.optional_number("lateral_stroke_use_max", Range::non_negative()).value_or(p.lateral_stroke_use_max);
    p.roll_rate_max = s.as("roll_rate_max").number("roll_rate_max_degps", Range::positive()) * kDeg;
    p.pitch_rate_max = s.as("pitch_rate_max").number("pitch_rate_max_degps", Range::positive()) * kDeg;
    if (s.has("perceived_rate_error_max_degps"))
      read_array(s, "perceived_rate_error_max_degps", "perceived_rate_error_max", "x, y, z; 0: no cap", p.perceived_rate_error_max,
                 kDeg);
  }
  read_reference(f, reference, gravity_given, /*frame=*/false);
  if (auto e = WashoutParams::validate(reference)) f.fail_field(*e);
  if (auto e = MpcParams::validate(p, dt)) f.fail_field(*e);
  return p;
}

}  // namespace io

}  // namespace motioncue
