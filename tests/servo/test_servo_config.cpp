// One test per kind of bad servo file (config/servo/*.toml): each message names the file,
// the line and the key, and no config comes out of it.
#include <catch2/catch.hpp>

#include "motioncue/config/servo_config.hpp"
#include "support/config_error_support.hpp"

using namespace motioncue;

namespace {

const std::string& servo_default_text() {
  static const std::string t = test::read_file(test::config_dir() / "servo" / "default.toml");
  return t;
}

ConfigError servo_load_modified(const std::string& from, const std::string& to) {
  return test::load_modified_config("servo/default.toml", from, to, [](const auto& f) { return load_servo_config(f); });
}

int servo_line_in_default(const std::string& needle) { return test::line_of(servo_default_text(), needle); }

}  // namespace

TEST_CASE("the shipped servo file loads, in SI", "[config][servo]") {
  const ServoConfig c = load_servo_config(test::config_dir() / "servo" / "default.toml");
  CHECK(c.servo.kp == Approx(1.0));   // 1 mA/mm = 1 A/m
  CHECK(c.servo.ki == Approx(10.0));  // 10 mA/(mm·s) = 10 A/(m·s)
  CHECK(c.servo.kd == 0.0);
  CHECK(c.servo.derivative_filter_time == Approx(2e-3));
  CHECK(c.servo.velocity_feedforward);
  CHECK(c.servo.force_feedforward);
  CHECK(c.plant.integrator == PlantIntegrator::Cvode);
  CHECK(c.plant.linear_solver == PlantLinearSolver::Block);
  CHECK(c.plant.load_model == LoadModel::Reference);
  CHECK(c.plant.relative_tolerance == Approx(1e-5));
  CHECK(c.plant.position_tolerance == Approx(1e-8));
  CHECK(c.plant.velocity_tolerance == Approx(1e-6));
  CHECK(c.plant.pressure_tolerance == Approx(10.0));  // 1e-4 bar
  CHECK(c.plant.rk4_step == Approx(250e-6));
  CHECK(c.plant.trapezoidal_step == Approx(100e-6));
  CHECK(c.plant.orifice_transition_pressure == Approx(1e5));
  CHECK(c.plant.sign_transition_current == Approx(1.5e-6));
  // The file's plant settings are the built-in defaults.
  const PlantSettings d;
  CHECK(c.plant.relative_tolerance == d.relative_tolerance);
  CHECK(c.plant.max_steps_per_period == d.max_steps_per_period);
}

TEST_CASE("servo config error: zero proportional gain", "[config][servo]") {
  const auto e = servo_load_modified("proportional_gain_mA_per_mm = 1.0", "proportional_gain_mA_per_mm = 0.0");
  CHECK(e.key() == "[pid] proportional_gain_mA_per_mm");
  CHECK(e.line() == servo_line_in_default("proportional_gain_mA_per_mm = 1.0"));
  CHECK_THAT(e.what(), Catch::Contains("> 0"));
}

TEST_CASE("servo config error: negative integral gain", "[config][servo]") {
  const auto e = servo_load_modified("integral_gain_mA_per_mm_s = 10.0", "integral_gain_mA_per_mm_s = -10.0");
  CHECK(e.key() == "[pid] integral_gain_mA_per_mm_s");
  CHECK(e.line() == servo_line_in_default("integral_gain_mA_per_mm_s = 10.0"));
  CHECK_THAT(e.what(), Catch::Contains("-10") && Catch::Contains(">= 0"));
}

TEST_CASE("servo config error: derivative filter of zero", "[config][servo]") {
  const auto e = servo_load_modified("derivative_filter_ms = 2.0", "derivative_filter_ms = 0");
  CHECK(e.key() == "[pid] derivative_filter_ms");
  CHECK_THAT(e.what(), Catch::Contains("(0, 1000]"));
}

TEST_CASE("servo config error: a switch that is not a boolean", "[config][servo]") {
  const auto e = servo_load_modified("velocity = true", "velocity = \"yes\"");
  CHECK(e.key() == "[feedforward] velocity");
  CHECK(e.line() == servo_line_in_default("velocity = true"));
  CHECK_THAT(e.what(), Catch::Contains("true or false"));
}

TEST_CASE("servo config error: unknown integrator", "[config][servo]") {
  const auto e = servo_load_modified("integrator = \"cvode\"", "integrator = \"euler\"");
  CHECK(e.key() == "[plant] integrator");
  CHECK(e.line() == servo_line_in_default("integrator = \"cvode\""));
  CHECK_THAT(e.what(), Catch::Contains("euler") && Catch::Contains("cvode, rk4, trapezoidal"));
}

TEST_CASE("servo config error: tolerance out of range", "[config][servo]") {
  const auto e = servo_load_modified("relative_tolerance = 1e-5", "relative_tolerance = 0.1");
  CHECK(e.key() == "[plant] relative_tolerance");
  CHECK(e.line() == servo_line_in_default("relative_tolerance = 1e-5"));
  CHECK_THAT(e.what(), Catch::Contains("0.1") && Catch::Contains("(0, 0.01]"));
}

TEST_CASE("servo config error: work cap of zero steps", "[config][servo]") {
  const auto e = servo_load_modified("max_steps_per_period = 200", "max_steps_per_period = 0");
  CHECK(e.key() == "[plant] max_steps_per_period");
  CHECK_THAT(e.what(), Catch::Contains("integer in [1, 100000]"));
}

TEST_CASE("servo config error: band solver with the coupled load model", "[config][servo]") {
  std::string from = "linear_solver = \"block\"";
  std::string text = servo_default_text();
  text.replace(text.find(from), from.size(), "linear_solver = \"band\"");
  from = "load_model = \"reference\"";
  text.replace(text.find(from), from.size(), "load_model = \"coupled\"");
  test::TempDir dir;
  const auto file = dir.path / "bad.toml";
  test::write_file(file, text);
  try {
    (void)load_servo_config(file);
    FAIL("no ConfigError");
  } catch (const ConfigError& e) {
    CHECK(e.key() == "[plant] linear_solver");
    CHECK(e.line() == servo_line_in_default("linear_solver = \"block\""));
    CHECK_THAT(e.what(), Catch::Contains("couples all six legs"));
  }
}

TEST_CASE("servo config error: unknown table", "[config][servo]") {
  const auto e = servo_load_modified("[feedforward]", "[feed_forward]");
  CHECK(e.key() == "[feed_forward]");
  CHECK_THAT(e.what(), Catch::Contains("did you mean [feedforward]"));
}
