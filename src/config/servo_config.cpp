#include "motioncue/config/servo_config.hpp"

#include "readers.hpp"

namespace motioncue {

namespace io {

ServoConfig read_servo(const TomlFile& f) {
  f.root({});
  f.allow_tables({"pid", "feedforward", "plant"});
  ServoConfig c;
  {
    auto s = f.section("pid", {"proportional_gain_mA_per_mm", "integral_gain_mA_per_mm_s",
                               "derivative_gain_mA_s_per_mm", "derivative_filter_ms"});
    // 1 mA/mm = 1 A/m, 1 mA/(mm·s) = 1 A/(m·s), 1 mA·s/mm = 1 A·s/m.
    c.servo.kp = s.as("kp").number("proportional_gain_mA_per_mm", Range::positive());
    c.servo.ki = s.as("ki").number("integral_gain_mA_per_mm_s", Range::non_negative());
    c.servo.kd = s.as("kd").number("derivative_gain_mA_s_per_mm", Range::non_negative());
    c.servo.derivative_filter_time = s.as("derivative_filter_time").number("derivative_filter_ms", Range::open_closed(0.0, 1000.0)) * 1e-3;
  }
  {
    auto s = f.section("feedforward", {"velocity", "force"});
    c.servo.velocity_feedforward = s.boolean("velocity");
    c.servo.force_feedforward = s.boolean("force");
  }
  if (auto e = ServoParams::validate(c.servo)) f.fail_field(*e);
  {
    auto s = f.section("plant", {"integrator", "linear_solver", "load_model", "reinit", "relative_tolerance",
                                 "position_tolerance_m", "velocity_tolerance_mps", "pressure_tolerance_bar",
                                 "max_steps_per_period", "initial_step_us", "rk4_step_us", "trapezoidal_step_us",
                                 "orifice_transition_pressure_bar", "sign_transition_current_mA",
                                 "pressure_saturation_ratio", "supply_pressure_low_ratio"});
    PlantSettings& p = c.plant;
    const std::string integ = s.choice("integrator", {"cvode", "rk4", "trapezoidal"});
    p.integrator = integ == "cvode" ? PlantIntegrator::Cvode
                   : integ == "rk4" ? PlantIntegrator::Rk4
                                    : PlantIntegrator::Trapezoidal;
    const std::string ls = s.optional_choice("linear_solver", {"block", "dense", "band"}).value_or("block");
    p.linear_solver = ls == "block" ? PlantLinearSolver::Block
                      : ls == "dense" ? PlantLinearSolver::Dense
                                      : PlantLinearSolver::Band;
    p.load_model = s.choice("load_model", {"reference", "coupled"}) == "reference" ? LoadModel::Reference
                                                                                    : LoadModel::Coupled;
    p.reinit = s.optional_choice("reinit", {"on_input_change", "never"}).value_or("on_input_change") == "never"
                   ? ReinitPolicy::Never
                   : ReinitPolicy::OnInputChange;
    p.relative_tolerance = s.number("relative_tolerance", Range::open_closed(0.0, 1e-2));
    p.position_tolerance = s.number("position_tolerance_m", Range::open_closed(0.0, 1e-3));
    p.velocity_tolerance = s.number("velocity_tolerance_mps", Range::open_closed(0.0, 0.1));
    p.pressure_tolerance = s.number("pressure_tolerance_bar", Range::open_closed(0.0, 1.0)) * 1e5;
    p.max_steps_per_period = s.integer("max_steps_per_period", 1, 100000);
    p.initial_step = s.optional_number("initial_step_us", Range::open_closed(0.0, 1e4)).value_or(p.initial_step * 1e6) * 1e-6;
    p.rk4_step = s.optional_number("rk4_step_us", Range::open_closed(0.0, 1e4)).value_or(p.rk4_step * 1e6) * 1e-6;
    p.trapezoidal_step =
        s.optional_number("trapezoidal_step_us", Range::open_closed(0.0, 1e4)).value_or(p.trapezoidal_step * 1e6) * 1e-6;
    p.orifice_transition_pressure =
        s.optional_number("orifice_transition_pressure_bar", Range::open_closed(0.0, 10.0))
            .value_or(p.orifice_transition_pressure * 1e-5) * 1e5;
    p.sign_transition_current = s.optional_number("sign_transition_current_mA", Range::open_closed(0.0, 1.0))
                                    .value_or(p.sign_transition_current * 1e3) * 1e-3;
    p.pressure_saturation_ratio =
        s.optional_number("pressure_saturation_ratio", Range::open_closed(0.0, 1.0)).value_or(p.pressure_saturation_ratio);
    p.supply_pressure_low_ratio = s.optional_number("supply_pressure_low_ratio", {0.0, 1.0, false, true})
                                      .value_or(p.supply_pressure_low_ratio);
  }
  if (auto e = PlantSettings::validate(c.plant)) f.fail_field(*e);
  return c;
}

}  // namespace io

}  // namespace motioncue
