#include "motioncue/config/engine_config.hpp"

#include <cmath>
#include <tuple>

#include "motioncue/config/config_paths.hpp"
#include "readers.hpp"

namespace motioncue {

namespace fs = std::filesystem;

fs::path default_engine_config_path() { return default_config_file("motioncue.toml"); }

namespace io {

EngineConfig read_engine(const TomlFile& f) {
  f.root({});
  f.allow_tables({"files", "engine", "cueing", "input_conditioning", "guard", "twin", "daemon"});  // [daemon]: the daemon's own (daemon_config.hpp)
  EngineConfig c;
  c.file = f.path();
  const fs::path dir = f.directory();
  {
    auto s = f.section("files", {"platform", "cueing", "vehicle", "servo"});
    const auto path_of = [&](const char* key) {
      const fs::path p = s.string(key);
      const fs::path full = p.is_absolute() ? p : dir / p;
      if (!fs::is_regular_file(full))
        s.fail(key, "names \"" + p.string() + "\", which does not exist (looked for " + full.string() + ")");
      return full;
    };
    c.platform_file = path_of("platform");
    c.cueing_file = path_of("cueing");
    c.vehicle_file = path_of("vehicle");
    c.servo_file = path_of("servo");
  }
  {
    auto s = f.section("engine", {"tick_rate_Hz", "plant"});
    const double rate = s.optional_number("tick_rate_Hz", Range::closed(100.0, 10000.0)).value_or(1000.0);
    c.dt = 1.0 / rate;
    c.plant_enabled = s.optional_choice("plant", {"on", "off"}).value_or("on") == "on";
  }
  {
    // [cueing]: which algorithm; for the MPC where its solves run and how long they have.
    auto s = f.section("cueing", {"algorithm", "execution", "delay_ms"}, false);
    c.cueing = s.optional_choice("algorithm", {"classical", "mpc"}).value_or("classical") == "mpc"
                   ? CueingAlgorithm::Mpc
                   : CueingAlgorithm::Classical;
    c.cueing_execution = s.optional_choice("execution", {"thread", "inline"}).value_or("thread") == "inline"
                             ? CueingExecution::Inline
                             : CueingExecution::Thread;
    const double delay = s.optional_number("delay_ms", Range::non_negative()).value_or(5.0) * 1e-3;
    const double ticks = delay / c.dt;
    if (std::abs(ticks - std::round(ticks)) > 1e-6)
      s.fail("delay_ms", "is " + detail::fmt(delay * 1e3) + " ms; must be a whole number of engine ticks (" +
                             detail::fmt(c.dt * 1e3) + " ms)");
    c.cueing_delay_ticks = int(std::lround(ticks));
    f.bind("delay", "cueing", "delay_ms");
  }
  {
    auto s = f.section("guard", {"stroke_margin_m", "braking_fraction", "tracking_frequency_radps",
                                 "approach_frequency_radps"}, false);
    c.guard.stroke_margin = s.optional_number("stroke_margin_m", Range::non_negative()).value_or(c.guard.stroke_margin);
    c.guard.braking_fraction = s.optional_number("braking_fraction", Range::positive()).value_or(c.guard.braking_fraction);
    c.guard.tracking_frequency =
        s.optional_number("tracking_frequency_radps", Range::positive()).value_or(c.guard.tracking_frequency);
    c.guard.approach_frequency =
        s.optional_number("approach_frequency_radps", Range::positive()).value_or(c.guard.approach_frequency);
  }
  {
    // [input_conditioning]: what of the vehicle's signal reaches the cueing (defaults: the
    // shipped platform's, input_conditioning_params.hpp).
    auto s = f.section("input_conditioning", {"fade_in_s", "force_lowpass_order", "force_cutoff_Hz", "rate_lowpass_order",
                                              "rate_cutoff_Hz", "force_spike_rate_mps3", "rate_spike_rate_radps2",
                                              "spike_hold_s", "max_sample_gap_s"},
                       false);
    InputConditioningParams& p = c.input;
    p.fade_in = s.optional_number("fade_in_s", Range::non_negative()).value_or(p.fade_in);
    for (auto [set, key_order, key_cutoff] :
         {std::tuple{&p.specific_force, "force_lowpass_order", "force_cutoff_Hz"},
          std::tuple{&p.angular_rate, "rate_lowpass_order", "rate_cutoff_Hz"}}) {
      if (auto o = s.optional_integers(key_order, 0, 2)) {
        if (o->size() != 3)
          s.fail(key_order, "has " + std::to_string(o->size()) + " values; give three orders (x, y, z), each 0, 1 or 2");
        for (std::size_t k = 0; k < 3; ++k) (*set)[k].order = int((*o)[k]);
      }
      if (auto w = s.optional_vec3(key_cutoff, Range::positive()))
        for (std::size_t k = 0; k < 3; ++k) (*set)[k].cutoff_hz = (*w)[Eigen::Index(k)];
    }
    f.bind("force_cutoff", "input_conditioning", "force_cutoff_Hz");
    f.bind("rate_cutoff", "input_conditioning", "rate_cutoff_Hz");
    f.bind("force_lowpass_order", "input_conditioning", "force_lowpass_order");
    f.bind("rate_lowpass_order", "input_conditioning", "rate_lowpass_order");
    p.force_spike_rate = s.optional_number("force_spike_rate_mps3", Range::non_negative()).value_or(p.force_spike_rate);
    p.rate_spike_rate = s.optional_number("rate_spike_rate_radps2", Range::non_negative()).value_or(p.rate_spike_rate);
    p.spike_hold = s.optional_number("spike_hold_s", Range::positive()).value_or(p.spike_hold);
    p.max_sample_gap = s.optional_number("max_sample_gap_s", Range::positive()).value_or(p.max_sample_gap);
    if (auto e = InputConditioningParams::validate(p, c.dt)) f.fail_field(*e);
  }
  // Each named file parsed once: the platform file gives the platform and the actuators.
  {
    const TomlFile pf(c.platform_file);
    c.platform = read_platform(pf);
    c.hydraulics = read_hydraulics(pf, c.platform);
  }
  {
    // [twin]: the simulated actuators differ from the servo's model by these factors.
    auto s = f.section("twin", {"valve_flow_factor", "bulk_modulus_factor", "leakage_factor", "moving_mass_factor",
                                "viscous_damping_factor"},
                       false);
    HydraulicParams t = c.hydraulics;
    bool any = false;
    // Each factor binds to the field it scales, so that the scaled value's error is
    // reported at the factor's line.
    const auto scale = [&](const char* key, const char* field, double& v) {
      if (const auto k = s.as(field).optional_number(key, Range::open_closed(0.0, 10.0))) {
        v *= *k;
        any = true;
      }
    };
    scale("valve_flow_factor", "valve_rated_flow", t.valve_rated_flow);
    scale("bulk_modulus_factor", "bulk_modulus", t.bulk_modulus);
    scale("leakage_factor", "leakage", t.leakage);
    scale("moving_mass_factor", "moving_mass", t.moving_mass);
    scale("viscous_damping_factor", "viscous_damping", t.viscous_damping);
    if (any) {
      if (auto e = HydraulicParams::validate(t)) {
        e->message = "gives the twin an invalid actuator: " + e->field + " " + e->message;
        f.fail_field(*e);
      }
      c.twin_hydraulics = t;
    }
  }
  c.servo = read_servo(TomlFile(c.servo_file));
  c.vehicle = read_vehicle(TomlFile(c.vehicle_file));
  {
    const TomlFile cf(c.cueing_file);
    bool gravity_given = false;
    if (c.cueing == CueingAlgorithm::Mpc) {
      c.mpc = read_mpc(cf, c.washout, &gravity_given, c.dt);
      // The delay is checked against the MPC's step here, where both are known.
      const int step_ticks = int(std::lround(c.mpc.step / c.dt));
      if (c.cueing_delay_ticks >= step_ticks)
        f.fail_field(ParamError{"delay", "is " + std::to_string(c.cueing_delay_ticks) + " ticks; must be less than one MPC step (" +
                                             std::to_string(step_ticks) + " ticks, " + c.cueing_file.string() + ")"});
    } else {
      c.washout = read_washout(cf, &gravity_given);
    }
    // Not given in the cueing file (its 9.81 is a default): the platform's applies.
    if (!gravity_given) {
      c.washout.gravity = c.platform.gravity;
    } else if (std::abs(c.washout.gravity - c.platform.gravity) > 1e-9) {
      cf.fail_field(ParamError{"reference.gravity", "is " + detail::fmt(c.washout.gravity) +
                                                        "; must equal the platform's [environment] gravity_mps2 = " +
                                                        detail::fmt(c.platform.gravity) + " (" +
                                                        c.platform_file.string() + ")"});
    }
  }
  if (auto e = GuardParams::validate(c.guard, c.platform.limits)) f.fail_field(*e);
  return c;
}

}  // namespace io

}  // namespace motioncue
