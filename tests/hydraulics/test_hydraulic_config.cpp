// One test per kind of bad [hydraulics] table: each message names the file, the line and
// the key (and the value where there is one), and no parameters come out of it.
#include <catch2/catch.hpp>

#include "motioncue/config/hydraulic_config.hpp"
#include "motioncue/config/platform_config.hpp"
#include "support/config_error_support.hpp"

using namespace motioncue;

namespace {

const std::string& default_text() {
  static const std::string t = test::read_file(test::config_dir() / "platforms" / "default.toml");
  return t;
}

ConfigError load_modified(const std::string& from, const std::string& to) {
  return test::load_modified_config("platforms/default.toml", from, to, [](const auto& f) { return load_hydraulic_params(f); });
}

int line_in_default(const std::string& needle) { return test::line_of(default_text(), needle); }

}  // namespace

TEST_CASE("the shipped [hydraulics] table loads, in SI", "[config][hydraulics]") {
  const auto file = test::config_dir() / "platforms" / "default.toml";
  const HydraulicParams p = load_hydraulic_params(file);
  CHECK(p.supply_pressure == Approx(2.1e7));
  CHECK(p.bulk_modulus == Approx(1.2e9));
  CHECK(p.piston_area == Approx(25e-4));
  CHECK(p.total_volume == Approx(1.35e-3));
  CHECK(p.leakage == Approx(0.2 * 1e-3 / 60 / 1e5));
  CHECK(p.valve_rated_flow == Approx(63e-3 / 60));
  CHECK(p.valve_rated_pressure_drop == Approx(7e6));
  CHECK(p.valve_rated_current == Approx(0.015));
  CHECK(p.moving_mass == Approx(12.0));
  CHECK(p.pump_flow_max == Approx(2.5e-3));
  CHECK(p.pump_power_max == Approx(5e4));
  CHECK(p.stroke_min == Approx(1.30));  // the end stops come from [limits]
  CHECK(p.stroke_max == Approx(1.80));
  // K from the data-sheet triple: Q_N/(i_N·√Δp_N).
  CHECK(p.valve_gain() == Approx(63e-3 / 60 / (0.015 * std::sqrt(7e6))));
  // The platform loader accepts the table (and ignores it).
  CHECK_NOTHROW(load_platform(file));
}

TEST_CASE("hydraulics config error: unknown key, with a suggestion", "[config][hydraulics]") {
  const auto e = load_modified("moving_mass_kg = 12.0", "moving_mas_kg = 12.0");
  CHECK(e.key() == "[hydraulics] moving_mas_kg");
  CHECK(e.line() == line_in_default("moving_mass_kg = 12.0"));
  CHECK_THAT(e.what(), Catch::Contains("unknown key") && Catch::Contains("moving_mass_kg"));
}

TEST_CASE("hydraulics config error: wrong unit in the key name", "[config][hydraulics]") {
  const auto e = load_modified("supply_pressure_bar = 210.0", "supply_pressure_MPa = 21.0");
  CHECK(e.key() == "[hydraulics] supply_pressure_MPa");
  CHECK(e.line() == line_in_default("supply_pressure_bar = 210.0"));
  CHECK_THAT(e.what(), Catch::Contains("unit") && Catch::Contains("supply_pressure_bar"));
}

TEST_CASE("hydraulics config error: missing key", "[config][hydraulics]") {
  const auto e = load_modified("pump_power_max_kW = 50.0", "");
  CHECK(e.key() == "[hydraulics] pump_power_max_kW");
  CHECK(e.line() == line_in_default("[hydraulics]"));
  CHECK_THAT(e.what(), Catch::Contains("missing key"));
}

TEST_CASE("hydraulics config error: missing table", "[config][hydraulics]") {
  const std::string& t = default_text();
  const auto e = load_modified(t.substr(t.find("[hydraulics]")), "");
  CHECK(e.key() == "[hydraulics]");
  CHECK_THAT(e.what(), Catch::Contains("missing table"));
}

TEST_CASE("hydraulics config error: wrong type", "[config][hydraulics]") {
  const auto e = load_modified("valve_rated_current_mA = 15.0", "valve_rated_current_mA = \"15 mA\"");
  CHECK(e.key() == "[hydraulics] valve_rated_current_mA");
  CHECK(e.line() == line_in_default("valve_rated_current_mA = 15.0"));
  CHECK_THAT(e.what(), Catch::Contains("string") && Catch::Contains("number"));
}

TEST_CASE("hydraulics config error: non-positive value", "[config][hydraulics]") {
  const auto e = load_modified("piston_area_cm2 = 25.0", "piston_area_cm2 = 0.0");
  CHECK(e.key() == "[hydraulics] piston_area_cm2");
  CHECK(e.line() == line_in_default("piston_area_cm2 = 25.0"));
  CHECK_THAT(e.what(), Catch::Contains("is 0") && Catch::Contains("> 0"));
}

TEST_CASE("hydraulics config error: negative leakage", "[config][hydraulics]") {
  const auto e = load_modified("leakage_Lpm_per_bar = 0.2", "leakage_Lpm_per_bar = -0.1");
  CHECK(e.key() == "[hydraulics] leakage_Lpm_per_bar");
  CHECK(e.line() == line_in_default("leakage_Lpm_per_bar = 0.2"));
  CHECK_THAT(e.what(), Catch::Contains("-0.1") && Catch::Contains(">= 0"));
}

TEST_CASE("hydraulics config error: bulk modulus outside the physical range", "[config][hydraulics]") {
  const auto e = load_modified("bulk_modulus_bar = 12000.0", "bulk_modulus_bar = 120.0");
  CHECK(e.key() == "[hydraulics] bulk_modulus_bar");
  CHECK(e.line() == line_in_default("bulk_modulus_bar = 12000.0"));
  CHECK_THAT(e.what(), Catch::Contains("120") && Catch::Contains("[1000, 30000]"));
}

TEST_CASE("hydraulics config error: rated pressure drop above the supply", "[config][hydraulics]") {
  const auto e = load_modified("valve_rated_pressure_drop_bar = 70.0", "valve_rated_pressure_drop_bar = 350.0");
  CHECK(e.key() == "[hydraulics] valve_rated_pressure_drop_bar");
  CHECK(e.line() == line_in_default("valve_rated_pressure_drop_bar = 70.0"));
  CHECK_THAT(e.what(), Catch::Contains("350") && Catch::Contains("supply pressure"));
}

TEST_CASE("hydraulics config error: oil volume smaller than the swept volume", "[config][hydraulics]") {
  const auto e = load_modified("total_volume_L = 1.35", "total_volume_L = 0.9");
  CHECK(e.key() == "[hydraulics] total_volume_L");
  CHECK(e.line() == line_in_default("total_volume_L = 1.35"));
  CHECK_THAT(e.what(), Catch::Contains("0.9") && Catch::Contains("swept volume") && Catch::Contains("1.25"));
}

TEST_CASE("hydraulics config error: a bad platform table is still reported first", "[config][hydraulics]") {
  const auto e = load_modified("upper_mass_kg = 12.0", "upper_mass_kg = -1.0");
  CHECK(e.key() == "[legs] upper_mass_kg");
}

TEST_CASE("hydraulics config error: a moving mass above the leg's upper part", "[config][hydraulics]") {
  // The piston and rods are part of [legs] upper_mass_kg (12 kg): 80 kg would count mass
  // the inverse dynamics does not have.
  const auto e = load_modified("moving_mass_kg = 12.0", "moving_mass_kg = 80.0");
  CHECK(e.key() == "[hydraulics] moving_mass_kg");
  CHECK(e.line() == line_in_default("moving_mass_kg = 12.0"));
  CHECK_THAT(e.what(), Catch::Contains("is 80 kg") && Catch::Contains("upper_mass_kg = 12 kg"));
}

TEST_CASE("a platform file without [hydraulics] is a platform, and a bad [hydraulics] is refused either way",
          "[config][hydraulics]") {
  std::string text = test::read_file(test::config_dir() / "platforms" / "default.toml");
  const auto pos = text.find("[hydraulics]");
  REQUIRE(pos != std::string::npos);
  test::TempDir dir;
  test::write_file(dir.path / "kin.toml", text.substr(0, pos));
  CHECK(!load_hydraulic_params_if_present(dir.path / "kin.toml"));
  const auto e = test::load_modified_config("platforms/default.toml", "supply_pressure_bar = 210.0",
                                            "supply_pressure_bar = nan",
                                            [](const auto& f) { return load_hydraulic_params_if_present(f); });
  CHECK(e.key() == "[hydraulics] supply_pressure_bar");
  CHECK_THAT(e.what(), Catch::Contains("nan"));
}
