// One test per kind of bad platform file: each message must name the file, the line and
// the key (and the value where there is one), and no model may come out of it.
#include <catch2/catch.hpp>

#include "motioncue/config/platform_config.hpp"
#include "support/config_error_support.hpp"

using namespace motioncue;

namespace {

const std::string& default_text() {
  static const std::string t = test::read_file(test::config_dir() / "platforms" / "default.toml");
  return t;
}

// Replaces `from` (which must occur) in the default file by `to`, loads it, and returns
// the ConfigError it must raise.
ConfigError load_modified(const std::string& from, const std::string& to) {
  return test::load_modified_config("platforms/default.toml", from, to, [](const auto& f) { return load_platform(f); });
}

int line_in_default(const std::string& needle) { return test::line_of(default_text(), needle); }

}  // namespace

TEST_CASE("the shipped default platform loads", "[config]") {
  const PlatformModel m = load_platform(test::config_dir() / "platforms" / "default.toml");
  CHECK(m.moving_mass() == Approx(1140.0));
  CHECK(m.limits().leg_length_max - m.limits().leg_length_min == Approx(0.5));
}

TEST_CASE("config error: unknown key, with a suggestion", "[config]") {
  const auto e = load_modified("mass_kg = 900.0", "mass_kgs = 900.0");
  CHECK(e.key() == "[payload] mass_kgs");
  CHECK(e.line() == line_in_default("mass_kg = 900.0"));
  CHECK_THAT(e.what(), Catch::Contains("unknown key") && Catch::Contains("mass_kg"));
}

TEST_CASE("config error: wrong unit in the key name", "[config]") {
  const auto e = load_modified("leg_length_min_m = 1.30", "leg_length_min_mm = 1300");
  CHECK(e.key() == "[limits] leg_length_min_mm");
  CHECK(e.line() == line_in_default("leg_length_min_m = 1.30"));
  CHECK_THAT(e.what(), Catch::Contains("leg_length_min_m") && Catch::Contains("unit"));
}

TEST_CASE("config error: missing required key", "[config]") {
  const auto e = load_modified("upper_mass_kg = 12.0", "");
  CHECK(e.key() == "[legs] upper_mass_kg");
  CHECK(e.line() == line_in_default("[legs]"));
  CHECK_THAT(e.what(), Catch::Contains("missing key"));
}

TEST_CASE("config error: wrong type", "[config]") {
  const auto e = load_modified("mass_kg = 900.0", "mass_kg = \"heavy\"");
  CHECK(e.key() == "[payload] mass_kg");
  CHECK(e.line() == line_in_default("mass_kg = 900.0"));
  CHECK_THAT(e.what(), Catch::Contains("string") && Catch::Contains("heavy") && Catch::Contains("number"));
}

TEST_CASE("config error: non-positive mass", "[config]") {
  const auto e = load_modified("lower_mass_kg = 28.0", "lower_mass_kg = -3.0");
  CHECK(e.key() == "[legs] lower_mass_kg");
  CHECK(e.line() == line_in_default("lower_mass_kg = 28.0"));
  CHECK_THAT(e.what(), Catch::Contains("-3") && Catch::Contains("> 0"));
}

TEST_CASE("config error: non-symmetric inertia", "[config]") {
  const auto e = load_modified("[  0.0, 420.0,   0.0]", "[ 15.0, 420.0,   0.0]");
  CHECK(e.key() == "[payload] inertia_kgm2");
  CHECK(e.line() == line_in_default("inertia_kgm2 = ["));
  CHECK_THAT(e.what(), Catch::Contains("symmetric"));
}

TEST_CASE("config error: non-positive-definite inertia", "[config]") {
  const auto e = load_modified("[320.0,   0.0,   0.0]", "[-320.0,   0.0,   0.0]");
  CHECK(e.key() == "[payload] inertia_kgm2");
  CHECK_THAT(e.what(), Catch::Contains("positive definite"));
}

TEST_CASE("config error: min length not below max length", "[config]") {
  const auto e = load_modified("leg_length_max_m = 1.80", "leg_length_max_m = 1.20");
  CHECK(e.key() == "[limits] leg_length_max_m");
  CHECK(e.line() == line_in_default("leg_length_max_m = 1.80"));
  CHECK_THAT(e.what(), Catch::Contains("1.2") && Catch::Contains("leg_length_min_m"));
}

TEST_CASE("config error: neutral pose violates the limits", "[config]") {
  const auto e = load_modified("neutral_height_m = 1.3159", "neutral_height_m = 1.7");
  CHECK(e.key() == "[geometry] neutral_height_m");
  CHECK(e.line() == line_in_default("neutral_height_m = 1.3159"));
  CHECK_THAT(e.what(), Catch::Contains("outside the stroke"));
}

TEST_CASE("config error: legs that cross", "[config]") {
  // Swap platform joints 1 and 2: legs 1 and 2 then cross.
  std::string from = "  [ 0.8314, -0.1767, 0.0],\n  [ 0.8314,  0.1767, 0.0],";
  std::string to = "  [ 0.8314,  0.1767, 0.0],\n  [ 0.8314, -0.1767, 0.0],";
  const auto e = load_modified(from, to);
  CHECK(e.key() == "[geometry] platform_joints_m");
  CHECK(e.line() == line_in_default("platform_joints_m = ["));
  CHECK_THAT(e.what(), Catch::Contains("cross"));
}

TEST_CASE("config error: a joint list with five points", "[config]") {
  const auto e = load_modified("  [ 0.4446, -1.2216, 0.0],\n]", "]");
  CHECK(e.key() == "[geometry] base_joints_m");
  CHECK_THAT(e.what(), Catch::Contains("six") && Catch::Contains("found 5"));
}

TEST_CASE("config error: TOML syntax error names the line", "[config]") {
  const auto e = load_modified("mass_kg = 900.0", "mass_kg = = 900.0");
  CHECK(e.line() == line_in_default("mass_kg = 900.0"));
  CHECK_THAT(e.what(), Catch::Contains("syntax"));
}

TEST_CASE("config error: unknown table", "[config]") {
  const auto e = load_modified("[friction]", "[fricton]");
  CHECK(e.key() == "[fricton]");
  CHECK_THAT(e.what(), Catch::Contains("did you mean [friction]"));
}

TEST_CASE("config error: missing file", "[config]") {
  CHECK_THROWS_AS(load_platform("does/not/exist.toml"), ConfigError);
}

TEST_CASE("config error: a leg part's centre of gravity beyond the leg", "[config]") {
  const auto e = load_modified("lower_cg_from_base_joint_m = 0.38", "lower_cg_from_base_joint_m = 5.0");
  CHECK(e.key() == "[legs] lower_cg_from_base_joint_m");
  CHECK(e.line() == line_in_default("lower_cg_from_base_joint_m = 0.38"));
  CHECK_THAT(e.what(), Catch::Contains("is 5 m") && Catch::Contains("leg_length_min_m = 1.3"));
}

TEST_CASE("config error: gravity other than the Earth's", "[config]") {
  const auto e = load_modified("gravity_mps2 = 9.81", "gravity_mps2 = 0.0");
  CHECK(e.key() == "[environment] gravity_mps2");
  CHECK(e.line() == line_in_default("gravity_mps2 = 9.81"));
  CHECK_THAT(e.what(), Catch::Contains("[9.7, 9.9]"));
}
