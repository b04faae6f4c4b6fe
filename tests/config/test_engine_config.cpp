// Loading the engine configuration: every file it names is parsed once per load, and the
// values reach their stage through the parameter structs alone.
#include <catch2/catch.hpp>

#include <cstdlib>

#include "motioncue/config/config_paths.hpp"
#include "motioncue/config/engine_config.hpp"
#include "motioncue/config/parse_count.hpp"
#include "motioncue/engine/engine.hpp"
#include "support/test_support.hpp"

using namespace motioncue;

namespace {
struct Files {
  std::vector<std::filesystem::path> all;
  std::vector<long> counts() const {
    std::vector<long> n;
    for (const auto& f : all) n.push_back(toml_parse_count(f));
    return n;
  }
};
Files files_of(const EngineConfig& c) { return {{c.file, c.platform_file, c.cueing_file, c.vehicle_file, c.servo_file}}; }
}  // namespace

TEST_CASE("engine config: a load parses each of its five files exactly once", "[config]") {
  const EngineConfig first = load_engine_config(test::config_dir() / "motioncue.toml");
  const Files f = files_of(first);
  const std::vector<long> before = f.counts();
  (void)load_engine_config(test::config_dir() / "motioncue.toml");
  const std::vector<long> after = f.counts();
  for (std::size_t i = 0; i < f.all.size(); ++i) {
    INFO(f.all[i]);
    CHECK(after[i] - before[i] == 1);
  }
}

TEST_CASE("engine config: the leg length limit reaches the guard from the platform's parameters alone", "[config][guard]") {
  // platform file → EngineParams::platform.limits → the Engine's PlatformModel → the guard:
  // no copy on the way that a change of the one value could miss.
  EngineParams p = load_engine_config(test::config_dir() / "motioncue.toml");
  p.plant_enabled = false;
  const Engine a(p);
  p.platform.limits.leg_length_max -= 0.05;
  const Engine b(p);
  CHECK(a.usable_stroke_max() == Approx(p.platform.limits.leg_length_max + 0.05 - p.guard.stroke_margin));
  CHECK(b.usable_stroke_max() == Approx(p.platform.limits.leg_length_max - p.guard.stroke_margin));
  CHECK(b.usable_stroke_min() == a.usable_stroke_min());
}

TEST_CASE("engine params built in code: a stage's bad field is a ConfigError naming the field", "[config]") {
  EngineParams p = load_engine_config(test::config_dir() / "motioncue.toml");
  p.guard.stroke_margin = 0.3;
  try {
    const Engine e(p);
    FAIL("no ConfigError");
  } catch (const ConfigError& e) {
    CHECK(e.key() == "stroke_margin");
    CHECK(e.file().empty());
    CHECK_THAT(e.what(), Catch::Contains("stroke_margin: is 0.3"));
  }
  CHECK_THROWS_AS(Engine(p), std::invalid_argument);  // ConfigError is an invalid argument
}

TEST_CASE("config: every shipped engine file loads, and each MPC variant is the MPC", "[config]") {
  // config/ holds what a user copies; each file must load as shipped.
  int engines = 0;
  for (const auto& e : std::filesystem::directory_iterator(test::config_dir())) {
    if (e.path().extension() != ".toml") continue;
    INFO(e.path());
    const EngineConfig c = load_engine_config(e.path());
    ++engines;
    const bool mpc = e.path().filename().string().rfind("motioncue_mpc", 0) == 0;
    CHECK((c.cueing == CueingAlgorithm::Mpc) == mpc);
    if (e.path().filename() == "motioncue_mpc_preview.toml") CHECK(c.mpc.prediction == MpcPrediction::Preview);
    if (e.path().filename() == "motioncue_mpc_oracle.toml") CHECK(c.mpc.horizon_steps() == 400);
  }
  CHECK(engines == 6);  // default, conservative, aggressive, mpc, mpc_preview, mpc_oracle
}

// MOTIONCUE_CONFIG_DIR (docs/config.md): the first place the shipped configuration is looked
// for, and refused by name when it is not a folder.
TEST_CASE("config: MOTIONCUE_CONFIG_DIR points default_engine_config_path() at another tree", "[config]") {
  test::TempDir dir;
  test::write_file(dir.path / "motioncue.toml", "# not loaded here\n");
  ::setenv("MOTIONCUE_CONFIG_DIR", dir.path.c_str(), 1);
  CHECK(default_engine_config_path() == dir.path / "motioncue.toml");
  CHECK(default_config_dir() == dir.path);
  CHECK_THROWS_WITH(default_config_file("platforms/default.toml"),
                    Catch::Contains("missing") && Catch::Contains("MOTIONCUE_CONFIG_DIR"));
  ::setenv("MOTIONCUE_CONFIG_DIR", (dir.path / "motioncue.toml").c_str(), 1);
  CHECK_THROWS_WITH(default_config_dir(), Catch::Contains("MOTIONCUE_CONFIG_DIR") && Catch::Contains("not a folder"));
  ::unsetenv("MOTIONCUE_CONFIG_DIR");
  // Unset: the build tree's copy beside the test binary (build/bin/../share/motioncue/config).
  CHECK(std::filesystem::exists(default_engine_config_path()));
}
