#include "motioncue/engine/engine_config.hpp"

#include "motioncue/io/config_paths.hpp"
#include "motioncue/io/cueing_config.hpp"
#include "motioncue/io/hydraulic_config.hpp"
#include "motioncue/io/platform_config.hpp"
#include "../io/toml_reader.hpp"

namespace motioncue {

namespace fs = std::filesystem;

fs::path default_engine_config_path() { return default_config_file("motioncue.toml"); }

EngineConfig load_engine_config(const fs::path& file) {
  using io::Range;
  io::TomlFile f(file);
  f.root({});
  f.allow_tables({"files", "engine", "guard", "twin", "daemon"});  // [daemon]: load_daemon_params()
  EngineConfig c;
  c.file = file;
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
    auto s = f.section("guard", {"stroke_margin_m", "braking_fraction", "tracking_frequency_radps",
                                 "approach_frequency_radps"}, false);
    c.guard.stroke_margin = s.optional_number("stroke_margin_m", Range::non_negative()).value_or(c.guard.stroke_margin);
    c.guard.braking_fraction = s.optional_number("braking_fraction", Range::positive()).value_or(c.guard.braking_fraction);
    c.guard.tracking_frequency =
        s.optional_number("tracking_frequency_radps", Range::positive()).value_or(c.guard.tracking_frequency);
    c.guard.approach_frequency =
        s.optional_number("approach_frequency_radps", Range::positive()).value_or(c.guard.approach_frequency);
  }
  c.platform = load_platform_params(c.platform_file);
  c.hydraulics = load_hydraulic_params(c.platform_file);
  {
    // [twin]: the simulated actuators differ from the servo's model by these factors.
    auto s = f.section("twin", {"valve_flow_factor", "bulk_modulus_factor", "leakage_factor", "moving_mass_factor",
                                "viscous_damping_factor"},
                       false);
    HydraulicParams t = c.hydraulics;
    bool any = false;
    const auto scale = [&](const char* key, double& v) {
      if (const auto k = s.optional_number(key, Range::open_closed(0.0, 10.0))) {
        v *= *k;
        any = true;
      }
    };
    scale("valve_flow_factor", t.valve_rated_flow);
    scale("bulk_modulus_factor", t.bulk_modulus);
    scale("leakage_factor", t.leakage);
    scale("moving_mass_factor", t.moving_mass);
    scale("viscous_damping_factor", t.viscous_damping);
    if (any) {
      if (auto e = HydraulicParams::validate(t)) {
        // Name the [twin] factor behind the bad scaled value.
        std::string key = "valve_flow_factor";
        if (e->key.find("bulk_modulus") != std::string::npos) key = "bulk_modulus_factor";
        else if (e->key.find("leakage") != std::string::npos) key = "leakage_factor";
        else if (e->key.find("moving_mass") != std::string::npos) key = "moving_mass_factor";
        else if (e->key.find("damping") != std::string::npos) key = "viscous_damping_factor";
        f.fail(f.line_of("twin", key), "[twin] " + key,
               "gives the twin an invalid actuator: " + e->key + " " + e->message);
      }
      c.twin_hydraulics = t;
    }
  }
  c.servo = load_servo_config(c.servo_file);
  c.washout = load_washout_params(c.cueing_file);
  c.vehicle = load_vehicle_params(c.vehicle_file);
  if (std::abs(c.washout.gravity - c.platform.gravity) > 1e-9) {
    io::TomlFile cf(c.cueing_file);
    // Not given in the cueing file (its 9.81 is a default): the platform's applies.
    const bool given = cf.line_of("reference", "gravity_mps2") != cf.line_of("reference", "");
    if (!given) {
      c.washout.gravity = c.platform.gravity;
    } else {
      cf.fail(cf.line_of("reference", "gravity_mps2"), "[reference] gravity_mps2",
            "is " + detail::fmt(c.washout.gravity) + "; must equal the platform's [environment] gravity_mps2 = " +
                detail::fmt(c.platform.gravity) + " (" + c.platform_file.string() + ")");
    }
  }
  if (auto e = GuardParams::validate(c.guard, c.platform.limits)) {
    const auto dot = e->key.find('.');
    f.fail(f.line_of(e->key.substr(0, dot), e->key.substr(dot + 1)), "[guard] " + e->key.substr(dot + 1), e->message);
  }
  return c;
}

}  // namespace motioncue
