// motioncue._core: the engine, its configuration, whole drives, perception scores and the
// OMCT for Python (pybind11; docs/python.md). Units are SI and in every name, as in C++.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <optional>

#include "motioncue/config/config_paths.hpp"
#include "motioncue/config/engine_config.hpp"
#include "motioncue/config/scenario_config.hpp"
#include "motioncue/config/vehicle_csv.hpp"
#include "motioncue/engine/engine.hpp"
#include "motioncue/perception/perception_error.hpp"
#include "motioncue/tools/omct.hpp"
#include "motioncue/tools/replay.hpp"
#include "motioncue/tools/timeseries.hpp"
#include "motioncue/vehicle/scenario.hpp"

namespace py = pybind11;
using namespace motioncue;
namespace fs = std::filesystem;

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// The shipped configuration: $MOTIONCUE_CONFIG_DIR, else the build tree's copy (the module
// lives in BUILD/python/motioncue), else the source tree's config/.
fs::path shipped_config_dir() {
  if (const char* env = std::getenv("MOTIONCUE_CONFIG_DIR"); env && *env) return env;
  for (const char* d : {MOTIONCUE_PY_BUILD_CONFIG_DIR, MOTIONCUE_PY_SOURCE_CONFIG_DIR})
    if (fs::is_directory(d)) return d;
  throw ConfigError("", 0, "", "the shipped configuration folder was not found; set MOTIONCUE_CONFIG_DIR");
}

EngineConfig load_config(std::optional<fs::path> file, std::optional<std::string> plant,
                         std::optional<std::string> integrator, std::optional<std::string> load_model) {
  const fs::path f = file ? *file : shipped_config_dir() / "motioncue.toml";
  EngineConfig c = load_engine_config(f);
  if (plant) {
    if (*plant != "on" && *plant != "off") throw ConfigError("", 0, "plant", "is \"" + *plant + "\"; must be \"on\" or \"off\"");
    c.plant_enabled = *plant == "on";
  }
  if (integrator) {
    if (*integrator == "cvode") c.servo.plant.integrator = PlantIntegrator::Cvode;
    else if (*integrator == "rk4") c.servo.plant.integrator = PlantIntegrator::Rk4;
    else if (*integrator == "trapezoidal") c.servo.plant.integrator = PlantIntegrator::Trapezoidal;
    else throw ConfigError("", 0, "integrator", "is \"" + *integrator + "\"; must be \"cvode\", \"rk4\" or \"trapezoidal\"");
  }
  if (load_model) {
    if (*load_model == "reference") c.servo.plant.load_model = LoadModel::Reference;
    else if (*load_model == "coupled") c.servo.plant.load_model = LoadModel::Coupled;
    else throw ConfigError("", 0, "load_model", "is \"" + *load_model + "\"; must be \"reference\" or \"coupled\"");
  }
  return c;
}

// An (N, 3) or (N,) float64 array's data, checked.
const double* column_data(const std::optional<Array>& a, py::ssize_t n, int width, const char* name) {
  if (!a) return nullptr;
  const bool ok = width == 1 ? (a->ndim() == 1 && a->shape(0) == n) : (a->ndim() == 2 && a->shape(0) == n && a->shape(1) == width);
  if (!ok)
    throw py::value_error(std::string(name) + ": shape must be (" + std::to_string(n) + (width == 1 ? ",)" : ", 3)") +
                          " like a_mps2's first dimension");
  return a->data();
}

// Vehicle states from arrays, one per tick.
class ArraySource final : public VehicleStateSource {
 public:
  const double *t = nullptr, *a = nullptr, *w = nullptr, *dw = nullptr, *roll = nullptr, *pitch = nullptr, *speed = nullptr;
  std::size_t n = 0, i = 0;
  double dt = 1e-3;
  bool next(VehicleState& v) override {
    if (i >= n) return false;
    v = VehicleState{};
    v.time = t ? t[i] : double(i + 1) * dt;
    for (int k = 0; k < 3; ++k) {
      v.a_IVo_V[k] = a[3 * i + std::size_t(k)];
      v.w_IV_V[k] = w[3 * i + std::size_t(k)];
      if (dw) v.dw_IV_V[k] = dw[3 * i + std::size_t(k)];
    }
    v.has_angular_acceleration = dw != nullptr;
    if (roll) v.roll = roll[i];
    if (pitch) v.pitch = pitch[i];
    if (speed) v.speed = speed[i];
    ++i;
    return true;
  }
  std::size_t expected_ticks() const override { return n; }
};

// A drive (states) as arrays: the inverse of ArraySource.
py::dict drive_arrays(const std::vector<VehicleState>& s) {
  const py::ssize_t n = py::ssize_t(s.size());
  Array t(n), roll(n), pitch(n), speed(n);
  Array a({n, py::ssize_t(3)}), w({n, py::ssize_t(3)}), dw({n, py::ssize_t(3)});
  bool all_dw = !s.empty();
  for (py::ssize_t i = 0; i < n; ++i) {
    const VehicleState& v = s[std::size_t(i)];
    t.mutable_at(i) = v.time;
    roll.mutable_at(i) = v.roll;
    pitch.mutable_at(i) = v.pitch;
    speed.mutable_at(i) = v.speed;
    for (py::ssize_t k = 0; k < 3; ++k) {
      a.mutable_at(i, k) = v.a_IVo_V[k];
      w.mutable_at(i, k) = v.w_IV_V[k];
      dw.mutable_at(i, k) = v.dw_IV_V[k];
    }
    all_dw = all_dw && v.has_angular_acceleration;
  }
  py::dict d;
  d["time_s"] = t;
  d["a_mps2"] = a;
  d["w_radps"] = w;
  d["dw_radps2"] = all_dw ? py::object(dw) : py::object(py::none());
  d["roll_rad"] = roll;
  d["pitch_rad"] = pitch;
  d["speed_mps"] = speed;
  return d;
}

py::dict row_dict(const EngineOutput& o) {
  std::vector<double> row(report::timeseries_width());
  report::timeseries_row(o, row.data());
  py::dict d;
  const auto& table = report::timeseries_table();
  for (std::size_t k = 0; k < table.size(); ++k) {
    if (table[k].kind == report::ColumnKind::Integer)
      d[table[k].name.c_str()] = py::int_(static_cast<long long>(row[k]));
    else
      d[table[k].name.c_str()] = py::float_(row[k]);
  }
  return d;
}

py::dict summary_dict(const report::ReplaySummary& s) {
  py::dict d;
  d["name"] = s.name;
  d["duration_s"] = s.duration_s;
  d["ticks"] = s.ticks;
  d["plant_enabled"] = s.plant_enabled;
  d["max_leg_length_error_m"] = s.max_leg_length_error_m;
  d["max_position_error_m"] = s.max_position_error_m;
  d["max_angle_error_rad"] = s.max_angle_error_rad;
  d["min_stroke_margin_m"] = s.min_stroke_margin_m;
  d["max_leg_force_N"] = s.max_leg_force_N;
  d["peak_hydraulic_power_W"] = s.peak_hydraulic_power_W;
  d["guard_active_s"] = s.guard_active_s;
  d["command_from_legs_ticks"] = s.command_from_legs_ticks;
  d["guard_first_active_s"] = s.first_guard_active_s;
  d["input_spike_ticks"] = s.input_spike_ticks;
  d["pump_exceeded_ticks"] = s.pump_exceeded_ticks;
  d["first_pump_exceeded_s"] = s.first_pump_exceeded_s;
  d["engine_wall_time_s"] = s.wall_time_s;
  d["real_time_factor"] = s.real_time_factor;
  d["stroke_use_per_leg"] = std::vector<double>(s.stroke_use.data(), s.stroke_use.data() + kLegs);
  d["peak_stroke_use_per_leg"] = std::vector<double>(s.peak_stroke_use.data(), s.peak_stroke_use.data() + kLegs);
  py::dict by_status;
  for (int c = 0; c <= int(EngineCode::PlantFailed); ++c) by_status[to_string(EngineCode(c))] = s.status_counts[c];
  d["ticks_by_status"] = by_status;
  return d;
}

struct DriveResult {
  py::dict timeseries;
  py::dict summary;
  PerceptionScores scores;
  double engine_time_s = 0.0;
  double call_time_s = 0.0;
  long ticks = 0;
};

DriveResult run_drive_arrays(const EngineConfig& config, const Array& a_mps2, const Array& w_radps,
                             const std::optional<Array>& dw_radps2, const std::optional<Array>& roll_rad,
                             const std::optional<Array>& pitch_rad, const std::optional<Array>& speed_mps,
                             const std::optional<Array>& time_s, int decimate, bool timeseries, const std::string& name) {
  const auto call_start = std::chrono::steady_clock::now();
  if (decimate < 1) throw py::value_error("decimate: is " + std::to_string(decimate) + "; must be >= 1");
  if (a_mps2.ndim() != 2 || a_mps2.shape(1) != 3) throw py::value_error("a_mps2: shape must be (N, 3)");
  const py::ssize_t n = a_mps2.shape(0);
  if (n < 1) throw py::value_error("a_mps2: the drive has no samples (N = 0)");
  ArraySource src;
  src.n = std::size_t(n);
  src.dt = config.dt;
  src.a = a_mps2.data();
  src.w = column_data(w_radps, n, 3, "w_radps");
  src.dw = column_data(dw_radps2, n, 3, "dw_radps2");
  src.roll = column_data(roll_rad, n, 1, "roll_rad");
  src.pitch = column_data(pitch_rad, n, 1, "pitch_rad");
  src.speed = column_data(speed_mps, n, 1, "speed_mps");
  src.t = column_data(time_s, n, 1, "time_s");
  Engine engine(config);  // may throw ConfigError
  report::ReplayScorer scorer(config, name);
  const std::size_t width = report::timeseries_width();
  const py::ssize_t rows = timeseries ? (n + decimate - 1) / decimate : 0;
  py::array_t<double> table({py::ssize_t(width), rows});  // column-major: one contiguous row per column
  double* out = table.mutable_data();
  {
    py::gil_scoped_release release;
    std::vector<double> row(width);
    std::size_t until_row = 0, r = 0;  // ticks until the next kept row (no division per tick)
    const std::size_t step = std::size_t(decimate), stride = std::size_t(rows);
    // The loop is timed as a whole: a clock read before and after every tick would cost 4 %
    // of a plant-off tick (docs/python.md).
    const auto loop_start = std::chrono::steady_clock::now();
    report::run_drive(engine, config, src, [&](const EngineOutput& o, double took) {
      scorer.add(o, took);
      if (timeseries && until_row-- == 0) {
        report::timeseries_row(o, row.data());
        for (std::size_t k = 0; k < width; ++k) out[k * stride + r] = row[k];
        ++r;
        until_row = step - 1;
      }
    }, /*time_ticks=*/false);
    scorer.add_engine_seconds(std::chrono::duration<double>(std::chrono::steady_clock::now() - loop_start).count());
  }
  DriveResult res;
  const report::ReplaySummary s = scorer.summary(engine, 0.0);
  res.summary = summary_dict(s);
  res.scores = s.perception;
  res.engine_time_s = scorer.engine_seconds();
  res.ticks = scorer.ticks();
  if (timeseries) {
    const auto& cols = report::timeseries_table();
    for (std::size_t k = 0; k < width; ++k) {
      py::array col = table[py::int_(k)];
      if (cols[k].kind == report::ColumnKind::Integer) col = col.attr("astype")("int64");
      res.timeseries[cols[k].name.c_str()] = col;
    }
  }
  res.call_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - call_start).count();
  return res;
}

PerceptionScores score_arrays(const Array& vehicle, const Array& simulator, double dt_s, double gravity_mps2) {
  if (vehicle.ndim() != 2 || vehicle.shape(1) != 6 || simulator.ndim() != 2 || simulator.shape(1) != 6 ||
      vehicle.shape(0) != simulator.shape(0))
    throw py::value_error("perceived_vehicle, perceived_simulator: shapes must both be (N, 6): f_x, f_y, f_z (m/s^2), "
                          "w_x, w_y, w_z (rad/s)");
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) throw py::value_error("dt_s: must be a finite time > 0 s");
  PerceptionErrorScorer sc(PerceptionReference::from_models(OtolithParams{}, CanalParams{}, Vector3(0.0, 0.0, gravity_mps2)),
                           dt_s);
  const double* v = vehicle.data();
  const double* s = simulator.data();
  for (py::ssize_t i = 0; i < vehicle.shape(0); ++i) {
    Perceived pv, ps;
    for (int k = 0; k < 3; ++k) {
      pv.f[k] = v[6 * i + k];
      pv.w[k] = v[6 * i + 3 + k];
      ps.f[k] = s[6 * i + k];
      ps.w[k] = s[6 * i + 3 + k];
    }
    sc.add(pv, ps);
  }
  return sc.scores();
}

py::dict omct_arrays(const EngineConfig& config, const std::optional<std::vector<std::string>>& names, bool short_run,
                     int jobs) {
  std::vector<OmctTest> tests;
  if (names)
    for (const auto& n : *names) tests.push_back(omct_test(n));
  else
    tests = omct_tests();
  const OmctOptions opt = short_run ? OmctOptions::short_run() : OmctOptions::full_run();
  opt.validate();
  std::vector<OmctPoint> pts;
  {
    py::gil_scoped_release release;
    pts = run_omct(config, tests, opt, jobs);
  }
  const OmctLinearModel linear(config);
  const py::ssize_t n = py::ssize_t(pts.size());
  Array omega(n), amp(n), cg(n), cp(n), wg(n), wp(n), lg(n), lp(n);
  py::list test, limits_c, limits_w;
  const auto deg = [](std::complex<double> z) { return std::arg(z) * 180.0 / M_PI; };
  for (py::ssize_t i = 0; i < n; ++i) {
    const OmctPoint& p = pts[std::size_t(i)];
    const std::complex<double> lin = linear.response(*p.test, p.omega, opt);
    test.append(p.test->name);
    omega.mutable_at(i) = p.omega;
    amp.mutable_at(i) = p.amplitude;
    cg.mutable_at(i) = std::abs(p.cueing);
    cp.mutable_at(i) = deg(p.cueing);
    wg.mutable_at(i) = p.has_whole ? std::abs(p.whole) : std::nan("");
    wp.mutable_at(i) = p.has_whole ? deg(p.whole) : std::nan("");
    lg.mutable_at(i) = std::abs(lin);
    lp.mutable_at(i) = deg(lin);
    limits_c.append(omct_limit_names(p.cueing_limits));
    limits_w.append(p.has_whole ? omct_limit_names(p.whole_limits) : std::string("n/a"));
  }
  py::dict d;
  d["test"] = test;
  d["omega_radps"] = omega;
  d["amplitude"] = amp;
  d["cueing_gain"] = cg;
  d["cueing_phase_deg"] = cp;
  d["whole_gain"] = wg;
  d["whole_phase_deg"] = wp;
  d["linear_gain"] = lg;
  d["linear_phase_deg"] = lp;
  d["cueing_limits"] = limits_c;
  d["whole_limits"] = limits_w;
  return d;
}

VehicleState state_from(const Array& a_mps2, const Array& w_radps, const std::optional<Array>& dw, double roll,
                        double pitch, double speed, std::optional<double> time, double default_time) {
  if (a_mps2.size() != 3 || w_radps.size() != 3 || (dw && dw->size() != 3))
    throw py::value_error("a_mps2, w_radps, dw_radps2: three values each (vehicle axes x, y, z)");
  VehicleState v;
  v.time = time ? *time : default_time;
  for (int k = 0; k < 3; ++k) {
    v.a_IVo_V[k] = a_mps2.data()[k];
    v.w_IV_V[k] = w_radps.data()[k];
    if (dw) v.dw_IV_V[k] = dw->data()[k];
  }
  v.has_angular_acceleration = bool(dw);
  v.roll = roll;
  v.pitch = pitch;
  v.speed = speed;
  return v;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "motioncue's engine for Python: configuration, Engine, whole drives, perception scores, OMCT (SI units)";

  // ConfigError: a ValueError with .file, .line (0: unknown), .key and .message.
  static py::exception<ConfigError> config_error(m, "ConfigError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ConfigError& e) {
      const py::object cls = py::reinterpret_borrow<py::object>(config_error.ptr());
      py::object err = cls(e.what());
      err.attr("file") = e.file();
      err.attr("line") = e.line();
      err.attr("key") = e.key();
      PyErr_SetObject(config_error.ptr(), err.ptr());
    }
  });

  py::class_<EngineConfig>(m, "EngineConfig", "An engine configuration (the TOML files, loaded and checked).")
      .def_property_readonly("file", [](const EngineConfig& c) { return c.file; }, "The engine TOML it came from.")
      .def_property_readonly("dt_s", [](const EngineConfig& c) { return c.dt; }, "The engine tick (s).")
      .def_property(
          "plant_enabled", [](const EngineConfig& c) { return c.plant_enabled; },
          [](EngineConfig& c, bool on) { c.plant_enabled = on; }, "The hydraulic plant runs (else actual = command).")
      .def_property_readonly("integrator", [](const EngineConfig& c) { return std::string(to_string(c.servo.plant.integrator)); },
                             "The plant's integrator: cvode, rk4 or trapezoidal.")
      .def_property_readonly("cueing", [](const EngineConfig& c) { return c.cueing == CueingAlgorithm::Mpc ? "mpc" : "classical"; },
                             "The cueing algorithm: classical or mpc.")
      .def_property_readonly("gravity_mps2", [](const EngineConfig& c) { return c.washout.gravity; }, "g (m/s^2).")
      .def("copy", [](const EngineConfig& c) { return EngineConfig(c); }, "An independent copy.")
      .def("__repr__", [](const EngineConfig& c) {
        return "<motioncue.EngineConfig " + c.file.string() + " plant=" +
               (c.plant_enabled ? to_string(c.servo.plant.integrator) : "off") + ">";
      });

  m.def("load_engine_config", &load_config, py::arg("file") = py::none(), py::kw_only(), py::arg("plant") = py::none(),
        py::arg("integrator") = py::none(), py::arg("load_model") = py::none(),
        "Loads an engine TOML and every file it names (default: the shipped motioncue.toml); plant ('on'/'off'), "
        "integrator ('cvode'/'rk4'/'trapezoidal') and load_model ('reference'/'coupled') override it as "
        "`motioncue replay` does. Raises ConfigError naming file, line and key.");
  m.def("shipped_config_dir", &shipped_config_dir, "The folder of the shipped configuration files.");

  py::class_<Scenario>(m, "Scenario", "A scripted drive of the built-in half-car (config/scenarios/*.toml).")
      .def_readonly("name", &Scenario::name)
      .def_readonly("description", &Scenario::description)
      .def_readonly("manoeuvre", &Scenario::manoeuvre)
      .def_property_readonly("duration_s", [](const Scenario& s) { return s.duration; })
      .def_property_readonly("initial_speed_mps", [](const Scenario& s) { return s.initial_speed; });
  m.def(
      "load_scenario",
      [](const fs::path& f, double dt, double max_duration_s, std::int64_t max_ticks) {
        return load_scenario(f, dt, DriveLimits{max_duration_s, max_ticks});
      },
      py::arg("file"), py::arg("dt_s") = 1e-3, py::arg("max_duration_s") = DriveLimits{}.max_duration_s,
      py::arg("max_ticks") = DriveLimits{}.max_ticks,
      "Loads a scenario TOML, to be sampled at the tick dt_s (s); a duration_s beyond max_duration_s (s) or "
      "max_ticks ticks is refused (the bound on the work a drive may ask for). Raises ConfigError.");
  m.def(
      "scenario_drive",
      [](const Scenario& s, const EngineConfig& c) {
        return drive_arrays(scenario_vehicle_states(s, c.vehicle.half_car, c.dt));
      },
      py::arg("scenario"), py::arg("config"),
      "The scenario's vehicle states through the configuration's half-car, one per tick: a dict of time_s (N,), "
      "a_mps2 (N, 3), w_radps (N, 3), dw_radps2 (N, 3), roll_rad, pitch_rad, speed_mps (N,): run_drive's arguments.");
  m.def(
      "load_vehicle_csv", [](const fs::path& f, double dt) { return drive_arrays(load_vehicle_csv(f, dt)); },
      py::arg("file"), py::arg("dt_s"),
      "A recorded drive (CSV) interpolated at the tick dt_s, as scenario_drive's dict (dw_radps2 None when the "
      "file has no angular accelerations). Raises ConfigError naming the line.");

  py::class_<EngineStatus>(m, "EngineStatus", "What one tick reports: the most severe code and every flag.")
      .def_property_readonly("code", [](const EngineStatus& s) { return std::string(to_string(s.code)); },
                             "ok, input_limited, guard_active, saturated, input_rejected, fk_failed, "
                             "dynamics_singular or plant_failed.")
      .def_property_readonly("flags", [](const EngineStatus& s) { return std::uint32_t(s.flags); },
                             "EngineFlag bits (docs/engine.md).")
      .def_property_readonly("is_error", [](const EngineStatus& s) { return int(s.code) >= int(EngineCode::FkFailed); })
      .def("__repr__", [](const EngineStatus& s) {
        return "<EngineStatus " + std::string(to_string(s.code)) + " flags=" + std::to_string(s.flags) + ">";
      });

  py::class_<Engine>(m, "Engine", "The whole pipeline; one step() is one tick (dt_s).")
      .def(py::init([](const EngineConfig& c) { return std::make_unique<Engine>(c); }), py::arg("config"),
           "Builds the engine (raises ConfigError).")
      .def(
          "step",
          [](Engine& e, const Array& a, const Array& w, const std::optional<Array>& dw, double roll, double pitch,
             double speed, std::optional<double> time) {
            const VehicleState v = state_from(a, w, dw, roll, pitch, speed, time, e.output().time + e.dt());
            const EngineStatus s = e.step(v);
            e.solve_cueing();
            return s;
          },
          py::arg("a_mps2"), py::arg("w_radps"), py::kw_only(), py::arg("dw_radps2") = py::none(),
          py::arg("roll_rad") = 0.0, py::arg("pitch_rad") = 0.0, py::arg("speed_mps") = 0.0, py::arg("time_s") = py::none(),
          "One tick with a vehicle sample: a_mps2 the CG's acceleration (vehicle axes, gravity excluded, m/s^2), "
          "w_radps its angular rate (rad/s), optionally dw_radps2 (rad/s^2; else derived), roll_rad, pitch_rad, "
          "speed_mps. The MPC's solve runs inline after it, as in replay.")
      .def("reset", &Engine::reset, "Neutral pose, at rest, filters and counters cleared.")
      .def("output", [](const Engine& e) { return row_dict(e.output()); },
           "The last tick as a dict of the time series' columns (names with units, docs/replay.md).")
      .def_property_readonly("dt_s", &Engine::dt)
      .def_property_readonly("tick", [](const Engine& e) { return e.output().tick; })
      .def_property_readonly("time_s", [](const Engine& e) { return e.output().time; })
      .def_property_readonly("legs_command_m",
                             [](const Engine& e) {
                               const LegVector& l = e.output().legs_command.length;
                               return std::vector<double>(l.data(), l.data() + kLegs);
                             },
                             "The commanded leg lengths (m), inside the usable stroke.")
      .def_property_readonly("force_N",
                             [](const Engine& e) {
                               const LegVector& f = e.output().force;
                               return std::vector<double>(f.data(), f.data() + kLegs);
                             },
                             "The legs' feedforward forces (N).")
      .def_property_readonly("usable_stroke_min_m", &Engine::usable_stroke_min)
      .def_property_readonly("usable_stroke_max_m", &Engine::usable_stroke_max);

  py::class_<PerceptionAxisScore>(m, "PerceptionAxisScore", "One axis: m/s^2 (f axes) or rad/s (w axes), time in s.")
      .def_readonly("threshold", &PerceptionAxisScore::threshold)
      .def_readonly("rms_error", &PerceptionAxisScore::rms_error)
      .def_readonly("peak_error", &PerceptionAxisScore::peak_error)
      .def_readonly("correlation", &PerceptionAxisScore::correlation)
      .def_readonly("above_threshold_time_s", &PerceptionAxisScore::above_threshold_time)
      .def_readonly("false_cues", &PerceptionAxisScore::false_cues)
      .def_readonly("false_cue_time_s", &PerceptionAxisScore::false_cue_time)
      .def_readonly("rms_vehicle", &PerceptionAxisScore::rms_vehicle)
      .def_readonly("rms_simulator", &PerceptionAxisScore::rms_simulator);
  py::class_<PerceptionScores>(m, "PerceptionScores", "Perception error of a drive (docs/evaluation.md).")
      .def_property_readonly("axes",
                             [](const PerceptionScores& s) {
                               py::dict d;
                               for (int k = 0; k < kPerceptionAxes; ++k)
                                 d[perception_axis_name(k)] = s.axes[std::size_t(k)];
                               return d;
                             },
                             "f_x, f_y, f_z, w_x, w_y, w_z -> PerceptionAxisScore.")
      .def_readonly("samples", &PerceptionScores::samples)
      .def_property_readonly("duration_s", [](const PerceptionScores& s) { return s.duration; })
      .def_readonly("error_index", &PerceptionScores::error_index, "RMS error in multiples of the thresholds.");
  m.def("perception_scores", &score_arrays, py::arg("perceived_vehicle"), py::arg("perceived_simulator"), py::arg("dt_s"),
        py::kw_only(), py::arg("gravity_mps2") = WashoutParams{}.gravity,
        "Scores perceived motion (N, 6): f_x, f_y, f_z (m/s^2), w_x, w_y, w_z (rad/s), head axes, sampled every dt_s.");

  py::class_<DriveResult>(m, "DriveResult", "run_drive's result.")
      .def_readonly("timeseries", &DriveResult::timeseries,
                    "Column name (with unit) -> 1-D array, every decimate-th tick; status, guard_active, engine_flags int64.")
      .def_readonly("summary", &DriveResult::summary, "summary.json's figures (SI, names with units).")
      .def_readonly("scores", &DriveResult::scores)
      .def_readonly("engine_time_s", &DriveResult::engine_time_s,
                    "Wall time of the tick loop: the engine's ticks with their scoring, timed as a whole (s). "
                    "The C++ replay's engine_wall_time_s times each tick alone.")
      .def_readonly("call_time_s", &DriveResult::call_time_s, "Wall time of the whole call (s).")
      .def_readonly("ticks", &DriveResult::ticks);
  m.def("run_drive", &run_drive_arrays, py::arg("config"), py::arg("a_mps2"), py::arg("w_radps"), py::kw_only(),
        py::arg("dw_radps2") = py::none(), py::arg("roll_rad") = py::none(), py::arg("pitch_rad") = py::none(),
        py::arg("speed_mps") = py::none(), py::arg("time_s") = py::none(), py::arg("decimate") = 1,
        py::arg("timeseries") = true, py::arg("name") = "drive",
        "A whole drive in one call (no Python per tick, the GIL released): one sample per tick, a_mps2 and w_radps "
        "(N, 3), the rest optional as in Engine.step. Returns the time series as arrays and the summary.");

  m.def(
      "replay",
      [](const EngineConfig& c, const std::string& kind, const fs::path& path, const fs::path& out_dir,
         int decimate, bool figures) {
        if (decimate < 1 || decimate > 1000000)
          throw ConfigError("", 0, "decimate", "is " + std::to_string(decimate) + "; must be 1 to 1000000");
        std::vector<std::string> warnings;
        const report::ReplayInput in = report::replay_input(kind, path.string(), c, DriveLimits{}, &warnings);
        report::ReplayOptions o;
        o.out_dir = out_dir;
        o.decimate = decimate;
        o.figures = figures;
        o.progress = false;
        {
          py::gil_scoped_release nogil;  // a whole drive in C++: other Python threads (a Dask worker's) run
          report::run_replay(c, in, o);
        }
        return warnings;
      },
      py::arg("config"), py::arg("kind"), py::arg("path"), py::arg("out_dir"), py::kw_only(), py::arg("decimate") = 1,
      py::arg("figures") = false,
      "`motioncue replay` of one drive in this process: kind 'scenario' (a scenario TOML) or 'input' (a vehicle "
      "CSV); writes the report (summary.json, timeseries.csv every decimate-th tick, the figures when asked) into "
      "out_dir, created when missing; its files appear only when the run succeeds. The same library call as the CLI's, so the "
      "same summary to the bit. Returns the CSV reader's warnings. Raises ConfigError naming file, line and key.");

  m.def(
      "omct_tests", [] {
        std::vector<std::string> n;
        for (const auto& t : omct_tests()) n.push_back(t.name);
        return n;
      },
      "The ten OMCT test names.");
  m.def("omct", &omct_arrays, py::arg("config"), py::kw_only(), py::arg("tests") = py::none(), py::arg("short") = false,
        py::arg("jobs") = 0,
        "The Objective Motion Cueing Test: every test at the twelve frequencies; a dict of arrays (omega_radps, "
        "gains SI/SI, phases in degrees; cueing = commanded motion, whole = actual, linear = the exact linear chain).");
  m.def("timeseries_units", [] {
    py::dict d;
    for (const auto& c : report::timeseries_table()) d[c.name.c_str()] = c.unit;
    return d;
  }, "Column name -> unit of the time series.");
}
