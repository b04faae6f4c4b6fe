#include <catch2/catch.hpp>

#include "motioncue/config/cueing_config.hpp"
#include "motioncue/config/vehicle_config.hpp"
#include "support/config_error_support.hpp"

using namespace motioncue;

namespace {
template <class Load>
ConfigError load_modified(const std::string& rel, const std::string& from, const std::string& to, Load load) {
  return test::load_modified_config(rel, from, to, load);
}
const auto washout = [](const std::filesystem::path& f) { return load_washout_params(f); };
const auto vehicle = [](const std::filesystem::path& f) { return load_vehicle_params(f); };
int line_in(const std::string& rel, const std::string& needle) {
  return test::line_of(test::read_file(test::config_dir() / rel), needle);
}
}  // namespace

TEST_CASE("shipped cueing and vehicle files load", "[config][cueing]") {
  const WashoutParams p = load_washout_params(test::config_dir() / "cueing" / "default.toml");
  CHECK(p.tilt[0].rate_limit == Approx(3.0 * M_PI / 180));
  const VehicleParams v = load_vehicle_params(test::config_dir() / "vehicles" / "passenger_car.toml");
  CHECK(v.half_car.wheelbase == Approx(2.70));
}

TEST_CASE("cueing config: a gain above 1 names the axis table and line", "[config][cueing]") {
  const auto e = load_modified("cueing/default.toml", "gain = 0.6\ndeadband_radps = 0.0\nlimit_radps = 0.5\nhp_order = 2\nhp_frequency_radps = 1.0\nhp_damping = 1.0\n\n[rotational.pitch]",
                               "gain = 1.6\ndeadband_radps = 0.0\nlimit_radps = 0.5\nhp_order = 2\nhp_frequency_radps = 1.0\nhp_damping = 1.0\n\n[rotational.pitch]", washout);
  CHECK(e.key() == "[rotational.roll] gain");
  CHECK(e.line() == line_in("cueing/default.toml", "[rotational.roll]") + 1);
  CHECK_THAT(e.what(), Catch::Contains("1.6") && Catch::Contains("[0, 1]"));
}

TEST_CASE("cueing config: a damping ratio out of range", "[config][cueing]") {
  const auto e = load_modified("cueing/default.toml", "hp_damping = 1.0\nhp_first_order_frequency_radps = 1.0",
                               "hp_damping = 12.0\nhp_first_order_frequency_radps = 1.0", washout);
  CHECK(e.key() == "[translational.z] hp_damping");
  CHECK_THAT(e.what(), Catch::Contains("12") && Catch::Contains("[0.05, 5]"));
}

TEST_CASE("cueing config: a negative break frequency, an unknown axis, a bad frame", "[config][cueing]") {
  auto e = load_modified("cueing/default.toml", "lp_frequency_radps = 3.0", "lp_frequency_radps = -3.0", washout);
  CHECK(e.key() == "[tilt.x] lp_frequency_radps");
  CHECK(e.line() > 0);
  e = load_modified("cueing/default.toml", "[translational.z]", "[translational.w]", washout);
  CHECK_THAT(e.what(), Catch::Contains("w") && Catch::Contains("unknown"));
  e = load_modified("cueing/default.toml", "\"simulator_attitude\"", "\"sideways\"", washout);
  CHECK(e.key() == "[reference] translational_frame");
  CHECK_THAT(e.what(), Catch::Contains("reid_nahon"));
  e = load_modified("cueing/default.toml", "rate_limit_degps = 3.0", "rate_limit_radps = 3.0", washout);
  CHECK_THAT(e.what(), Catch::Contains("rate_limit_degps"));
}

TEST_CASE("vehicle config: bad values name key and line", "[config][vehicle]") {
  auto e = load_modified("vehicles/passenger_car.toml", "cg_to_front_axle_m = 1.15", "cg_to_front_axle_m = 3.5", vehicle);
  CHECK(e.key() == "[geometry] cg_to_front_axle_m");
  CHECK(e.line() == line_in("vehicles/passenger_car.toml", "cg_to_front_axle_m = 1.15"));
  CHECK_THAT(e.what(), Catch::Contains("3.5") && Catch::Contains("wheelbase"));
  e = load_modified("vehicles/passenger_car.toml", "sprung_mass_kg = 1350.0", "sprung_mass_kg = 0", vehicle);
  CHECK(e.key() == "[mass] sprung_mass_kg");
  e = load_modified("vehicles/passenger_car.toml", "head_from_cg_m = [-0.25, 0.37, 0.60]", "head_from_cg_m = [-0.25, 0.37]", vehicle);
  CHECK_THAT(e.what(), Catch::Contains("three numbers"));
}
