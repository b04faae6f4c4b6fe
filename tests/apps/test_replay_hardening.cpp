// Issue 20: `motioncue replay` on malformed input, as a separate process: exit 2 for every
// kind of bad input (never a crash: a crafted LCM log was SIGSEGV, exit 139), the file named
// once, and no report folder left behind.
#include <catch2/catch.hpp>

#include "support/lcm_log_bytes.hpp"
#include "support/test_support.hpp"

using namespace motioncue;
namespace fs = std::filesystem;

namespace {
test::CommandRun hardened_cli(const std::string& args, const fs::path& dir) {
  return test::run_command(std::string("'") + MOTIONCUE_CLI + "' " + args, dir);
}
long count(const std::string& s, const std::string& needle) {
  long n = 0;
  for (auto at = s.find(needle); at != std::string::npos; at = s.find(needle, at + 1)) ++n;
  return n;
}
}  // namespace

TEST_CASE("replay: a CSV shorter than one tick exits 2 and names the file once", "[replay][hardening]") {
  test::TempDir dir;
  const fs::path f = dir.path / "short.csv";
  test::write_file(f, "time_s,ax_mps2,ay_mps2,az_mps2,wx_radps,wy_radps,wz_radps\n0,0,0,0,0,0,0\n0.0004,0,0,0,0,0,0\n");
  const auto r = hardened_cli("replay --input '" + f.string() + "' --no-figures --out '" + (dir.path / "out").string() + "'", dir.path);
  INFO(r.err);
  CHECK(r.status == 2);  // was 1
  CHECK(count(r.err, f.string()) == 1);  // was twice
  CHECK_THAT(r.err, Catch::Contains(f.string() + ":3: time_s") && Catch::Contains("less than one engine tick"));
  CHECK_FALSE(fs::exists(dir.path / "out"));
}

TEST_CASE("replay: a scenario of a day, or a CSV spanning one, exits 2 at once naming the line (was std::bad_alloc)",
          "[replay][hardening]") {
  test::TempDir dir;
  std::string text = test::read_file(test::config_dir() / "scenarios" / "thesis_case1.toml");
  text.replace(text.find("duration_s = 20.0"), 17, "duration_s = 86400.0");
  const fs::path sc = dir.path / "day.toml";
  test::write_file(sc, text);
  auto r = hardened_cli("replay --scenario '" + sc.string() + "' --no-figures --out '" + (dir.path / "a").string() + "'", dir.path);
  INFO(r.err);
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains(sc.string() + ":" + std::to_string(test::line_of(text, "duration_s")) +
                                    ": [scenario] duration_s") &&
                        Catch::Contains("--max-duration-s"));
  const fs::path csv = dir.path / "day.csv";
  test::write_file(csv, "time_s,ax_mps2,ay_mps2,az_mps2,wx_radps,wy_radps,wz_radps\n0,0,0,0,0,0,0\n1e300,0,0,0,0,0,0\n");
  r = hardened_cli("replay --input '" + csv.string() + "' --no-figures --out '" + (dir.path / "b").string() + "'", dir.path);
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains(csv.string() + ":3: time_s"));
  // The bound is the user's: a tighter one refuses Case 1 itself (20 s, 20 000 ticks).
  r = hardened_cli("replay --scenario '" + (test::config_dir() / "scenarios" / "thesis_case1.toml").string() +
                        "' --max-ticks 19999 --no-figures --out '" + (dir.path / "c").string() + "'",
                    dir.path);
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("at most 19999 ticks"));
  CHECK_FALSE(fs::exists(dir.path / "a"));
  CHECK_FALSE(fs::exists(dir.path / "c"));
}

#if MOTIONCUE_WITH_DAEMON
TEST_CASE("replay --lcm-log: a crafted header exits 2 with the byte offset (was SIGSEGV), no commands exits 2 with no folder",
          "[replay][hardening]") {
  test::TempDir dir;
  const fs::path bad = dir.path / "crafted.lcm";
  test::write_file(bad, test::lcm_log_event(0, "MOTIONCUE_ACTUATORS", "x", 0x7fffffff));
  auto r = hardened_cli("replay --lcm-log '" + bad.string() + "' --no-figures --out '" + (dir.path / "a").string() + "'", dir.path);
  INFO(r.err);
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains(bad.string() + ": byte offset 0: event 1 is cut short"));
  const fs::path none = dir.path / "no_commands.lcm";
  test::write_file(none, test::lcm_log_event(0, "SOMETHING_ELSE", "hello"));
  r = hardened_cli("replay --lcm-log '" + none.string() + "' --no-figures --out '" + (dir.path / "b").string() + "'", dir.path);
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains(none.string() + ": holds no actuator command"));
  CHECK_FALSE(fs::exists(dir.path / "a"));
  CHECK_FALSE(fs::exists(dir.path / "b"));
}
#else
TEST_CASE("replay --lcm-log in a build without the daemon exits 2 naming the build switch, no folder", "[replay][hardening]") {
  test::TempDir dir;
  const fs::path log = dir.path / "any.lcm";
  test::write_file(log, "not read");
  auto r = hardened_cli("replay --lcm-log '" + log.string() + "' --no-figures --out '" + (dir.path / "a").string() + "'", dir.path);
  INFO(r.err);
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("--lcm-log") && Catch::Contains("MOTIONCUE_BUILD_DAEMON=OFF"));
  CHECK_FALSE(fs::exists(dir.path / "a"));
}
#endif
