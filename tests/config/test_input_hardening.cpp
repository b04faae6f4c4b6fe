// Issue 20: malformed input an adversarial user could give the config layer, each finding a
// test that failed before its fix: subnormal cells, a header of 10^6 columns (the
// duplicate check was quadratic: about 40 min), drives asking for unbounded work, time stamps
// too coarse for the tick, and toml++ 3.3.0's unreachable state on non-ASCII characters.
#include <catch2/catch.hpp>

#include <cfloat>
#include <cmath>
#include <sstream>

#include "motioncue/config/csv_table.hpp"
#include "motioncue/config/drive_limits.hpp"
#include "motioncue/config/engine_config.hpp"
#include "motioncue/config/scenario_config.hpp"
#include "support/config_error_support.hpp"
#include "support/test_support.hpp"

using namespace motioncue;
namespace fs = std::filesystem;

namespace {
CsvTable read_csv_text(const std::string& s) {
  std::istringstream in(s);
  return CsvTable::read(in, "test.csv");
}
const char* kHeader = "time_s,ax_mps2,ay_mps2,az_mps2,wx_radps,wy_radps,wz_radps\n";
std::string row(double t) {
  char b[128];
  std::snprintf(b, sizeof b, "%.17g,0,0,0,0,0,0\n", t);
  return b;
}
ConfigError csv_error(const std::string& text, double dt, const DriveLimits& limits = {}) {
  test::TempDir dir;
  const fs::path f = dir.path / "drive.csv";
  test::write_file(f, text);
  try {
    VehicleCsvOptions o;
    o.limits = limits;
    o.max_sample_gap = 1e300;  // the sample-gap check (issue 15) aside: the drive's limits are under test
    (void)load_vehicle_csv(f, dt, o);
  } catch (const ConfigError& e) {
    CHECK(e.file() == f.string());
    return e;
  }
  FAIL("no ConfigError");
  throw;
}
}  // namespace

TEST_CASE("csv: a subnormal cell is a number, an overflowing one is refused, an underflowing one is 0", "[csv][hardening]") {
  const auto t = read_csv_text("a\n1e-310\n-4.9e-324\n1e-400\n2.2250738585072014e-308\n1e400\n");
  CHECK(t.number(0, 0) == 1e-310);  // strtod's ERANGE on a subnormal was "not a number"
  CHECK(std::fpclassify(t.number(0, 0)) == FP_SUBNORMAL);
  CHECK(t.number(1, 0) == -4.9e-324);
  CHECK(t.number(2, 0) == 0.0);
  CHECK(t.number(3, 0) == DBL_MIN);
  CHECK_THROWS_WITH(t.number(4, 0), Catch::Contains("test.csv:6") && Catch::Contains("'1e400'") &&
                                        Catch::Contains("out of the range"));
}

TEST_CASE("csv: a header of a million columns is checked for duplicates in linear time", "[csv][hardening][slow]") {
  // Pairwise, this header took about 40 minutes (and fails by ctest's timeout); by a hash set,
  // well under a second. The duplicate is the last column, so every column is looked at.
  std::string h;
  const int n = 1000000;
  h.reserve(std::size_t(n) * 8);
  for (int i = 0; i < n; ++i) h += "c" + std::to_string(i) + ",";
  h += "c17\n";
  CHECK_THROWS_WITH(read_csv_text(h), Catch::Contains("test.csv:1") && Catch::Contains("c17") && Catch::Contains("twice"));
  h.replace(h.size() - 4, 3, "new");
  CHECK(read_csv_text(h).header().size() == std::size_t(n) + 1);
}

TEST_CASE("drive limits: span, ticks and time resolution", "[config][hardening]") {
  const DriveLimits l;
  CHECK_FALSE(drive_span_error(0.0, 36000.0, 1e-3, l));  // ten hours: the default bound
  CHECK(drive_span_error(0.0, 36000.001, 1e-3, l));
  CHECK(drive_span_error(0.0, 1e300, 1e-3, l));
  CHECK(drive_span_error(0.0, HUGE_VAL, 1e-3, l));
  CHECK(drive_span_error(0.0, 40.0, 1e-6, l));  // 4e7 ticks
  CHECK_FALSE(drive_span_error(0.0, 0.5e-3, 1e-3, l, /*complete=*/false));
  CHECK(drive_span_error(0.0, 0.5e-3, 1e-3, l));  // shorter than a tick
  // Unix time in seconds resolves 0.24 us: fine at 1 ms; the same in ms (1.7e12 "s") does not.
  CHECK_FALSE(drive_span_error(1.7e9, 1.7e9 + 16.0, 1e-3, l));
  CHECK_THAT(*drive_span_error(1.7e12, 1.7e12 + 16.0, 1e-3, l), Catch::Contains("resolved to"));
  CHECK_THAT(*drive_span_error(1e17, 1e17 + 16.0, 1e-3, l), Catch::Contains("resolved to 16 s"));
}

TEST_CASE("recorded drive: two rows spanning a day, or 0 and 1e300 s, are refused at the row, before allocating", "[csv][hardening]") {
  // Before: ~10 GB and std::bad_alloc; 0 and 1e300 overflowed the float-to-size_t cast.
  ConfigError e = csv_error(std::string(kHeader) + row(0.0) + row(86400.0), 1e-3);
  CHECK(e.line() == 3);
  CHECK(e.key() == "time_s");
  CHECK_THAT(e.what(), Catch::Contains("spans 86400 s") && Catch::Contains("--max-duration-s"));
  e = csv_error(std::string(kHeader) + row(0.0) + row(1e300), 1e-3);
  CHECK(e.line() == 3);
  // The tick count bound, configurable.
  DriveLimits few;
  few.max_ticks = 5000;
  e = csv_error(std::string(kHeader) + row(0.0) + row(4.0) + row(6.0) + row(8.0), 1e-3, few);
  CHECK(e.line() == 4);
  CHECK_THAT(e.what(), Catch::Contains("6000 ticks") && Catch::Contains("at most 5000") && Catch::Contains("--max-ticks"));
  // A longer limit lets the same day-long drive through the check (not loaded here).
  DriveLimits day;
  day.max_duration_s = 90000;
  day.max_ticks = 100000000;
  CHECK_FALSE(drive_span_error(0.0, 86400.0, 1e-3, day));
}

TEST_CASE("recorded drive: time stamps near 1e17 s, which cannot resolve the tick, are refused", "[csv][hardening]") {
  // Before: a 16 s drive replayed as 24 s with repeated time stamps, silently.
  const ConfigError e = csv_error(std::string(kHeader) + row(1e17) + row(1e17 + 16.0) + row(1e17 + 32.0), 1e-3);
  CHECK(e.line() == 2);
  CHECK_THAT(e.what(), Catch::Contains("resolved to 16 s") && Catch::Contains("from the drive's start"));
}

TEST_CASE("recorded drive: a drive shorter than one tick is refused at its last row", "[csv][hardening]") {
  const ConfigError e = csv_error(std::string(kHeader) + row(0.0) + row(0.0004), 1e-3);
  CHECK(e.line() == 3);
  CHECK_THAT(e.what(), Catch::Contains("less than one engine tick"));
}

TEST_CASE("scenario: duration_s beyond the limits (a day by default) is refused at its line", "[config][hardening]") {
  using test::load_modified_config;
  const auto scenario = [](double dt, DriveLimits l) { return [=](const fs::path& f) { return load_scenario(f, dt, l); }; };
  // Before: 86400 s was in range, and the replay needed ~10 GB.
  ConfigError e = load_modified_config("scenarios/thesis_case1.toml", "duration_s = 20.0", "duration_s = 86400.0",
                                       scenario(1e-3, {}));
  CHECK(e.key() == "[scenario] duration_s");
  CHECK(e.line() == test::line_of(test::read_file(test::config_dir() / "scenarios/thesis_case1.toml"), "duration_s"));
  CHECK_THAT(e.what(), Catch::Contains("86400") && Catch::Contains("--max-duration-s"));
  DriveLimits few;
  few.max_ticks = 1000;
  e = load_modified_config("scenarios/thesis_case1.toml", "duration_s = 20.0", "duration_s = 2.0", scenario(1e-3, few));
  CHECK_THAT(e.what(), Catch::Contains("2000 ticks") && Catch::Contains("--max-ticks"));
  CHECK_NOTHROW(load_scenario(test::config_dir() / "scenarios/thesis_case1.toml", 1e-3, {}));
}

TEST_CASE("toml: non-ASCII characters outside strings and comments are refused before toml++ parses", "[config][hardening]") {
  // toml++ 3.3.0 reaches __builtin_unreachable() (undefined behaviour; UBSan stops there) on
  // these; the Release build happened to print a syntax error.
  using test::load_modified_config;
  const auto engine = [](const fs::path& f) { return load_engine_config(f); };
  const auto scenario = [](const fs::path& f) { return load_scenario(f); };
  for (const char* bad : {"x\u00b0 = 1\n", "\u00b0x = 1\n", "[t\u00e9]\n", "y = 1 \u2013\n", "z = 1\u00b2\n"}) {
    INFO(bad);
    const ConfigError e = load_modified_config("scenarios/thesis_case1.toml", "[scenario]", std::string(bad) + "[scenario]", scenario);
    CHECK(e.line() == test::line_of(test::read_file(test::config_dir() / "scenarios/thesis_case1.toml"), "[scenario]"));
    CHECK_THAT(e.what(), Catch::Contains("non-ASCII character"));
  }
  // marzer/tomlplusplus#190: a line-ending backslash in a multi-line basic string, then §.
  ConfigError e = load_modified_config("scenarios/thesis_case1.toml", "description = \"Thesis Case 1",
                                       "description = \"\"\"\\\n\u00a7\"\"\"\nx = \"", scenario);
  CHECK_THAT(e.what(), Catch::Contains("non-ASCII character"));
  e = load_modified_config("motioncue.toml", "\n[", "\na\u00b5 = 2\n[", engine);
  CHECK_THAT(e.what(), Catch::Contains("non-ASCII character at column 2"));
}

TEST_CASE("toml: non-ASCII characters in comments, strings and quoted keys still load", "[config][hardening]") {
  test::TempDir dir;
  std::string text = test::read_file(test::config_dir() / "scenarios/thesis_case1.toml");
  const auto at = text.find("description = ");
  REQUIRE(at != std::string::npos);
  text.insert(at, "# 5 m/s\u00b2, 11\u00b0 \u2013 \u00e9t\u00e9\n");
  text.replace(text.find("description = \"Thesis Case 1") + 15, 13, "Th\u00e8se \u00b0 \\\" Case 1 \\\\ \u00b5");
  const fs::path f = dir.path / "s.toml";
  test::write_file(f, text);
  const Scenario s = load_scenario(f);
  CHECK_THAT(s.description, Catch::Contains("Th\u00e8se \u00b0 \" Case 1 \\ \u00b5"));
}

TEST_CASE("scenario: a brake whose onset outlasts the stop is a ConfigError at onset_s (found by fuzz_scenario)", "[config][hardening]") {
  // Before: the core's std::invalid_argument ("profile times must not decrease") escaped the
  // loader (22.22 m/s at 8 m/s² stops in 2.78 s; an onset of 3 s ended after the stop).
  const ConfigError e = test::load_modified_config("scenarios/hard_brake.toml", "onset_s = ", "onset_s = 3.0 #",
                                                   [](const fs::path& f) { return load_scenario(f); });
  CHECK(e.key() == "[brake_to_stop] onset_s");
  CHECK_THAT(e.what(), Catch::Contains("is 3 s") && Catch::Contains("stops 2.7775 s"));
}
