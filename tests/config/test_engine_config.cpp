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
    const bool dead_zone = e.path().filename() == "motioncue_mpc_few_false_cues.toml";
    CHECK((c.mpc.false_cue_weight[4] > 0.0) == dead_zone);
  }
  CHECK(engines == 7);  // default, conservative, aggressive, mpc, mpc_preview, mpc_oracle, mpc_few_false_cues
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

TEST_CASE("engine config: [input_conditioning] reaches the engine, bad values name the file, line and key",
          "[config][input_conditioning]") {
  const EngineConfig c = load_engine_config(test::config_dir() / "motioncue.toml");
  CHECK(c.input.fade_in == 1.0);
  CHECK(c.input.specific_force[2].order == 2);
  CHECK(c.input.angular_rate[0].cutoff_hz == 15.0);
  CHECK(c.input.force_spike_rate == 400.0);
  CHECK(c.input.max_sample_gap == 0.25);
  test::TempDir dir;
  const std::string text = test::shipped_engine_text();
  const auto error_with = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const auto p = t.find(from);
    REQUIRE(p != std::string::npos);
    t.replace(p, from.size(), to);
    test::write_file(dir.path / "m.toml", t);
    try {
      (void)load_engine_config(dir.path / "m.toml");
    } catch (const ConfigError& e) {
      return std::make_pair(std::string(e.what()), test::line_of(t, to));
    }
    return std::make_pair(std::string(), 0);
  };
  {
    const auto [e, line] = error_with("force_lowpass_order = [2, 2, 2]", "force_lowpass_order = [2, 3, 2]");
    CHECK_THAT(e, Catch::Contains("m.toml:" + std::to_string(line)) && Catch::Contains("force_lowpass_order") &&
                      Catch::Contains("3"));
  }
  {
    const auto [e, line] = error_with("rate_cutoff_Hz = [15.0, 15.0, 15.0]", "rate_cutoff_Hz = [15.0, 15.0, 400.0]");
    CHECK_THAT(e, Catch::Contains("m.toml:" + std::to_string(line)) && Catch::Contains("rate_cutoff_Hz") &&
                      Catch::Contains("axis z") && Catch::Contains("250"));
  }
  {
    const auto [e, line] = error_with("fade_in_s = 1.0", "fade_in_s = 100.0");
    CHECK_THAT(e, Catch::Contains("m.toml:" + std::to_string(line)) && Catch::Contains("fade_in_s") && Catch::Contains("60"));
  }
  {
    const auto [e, line] = error_with("spike_hold_s = 0.05", "spike_holds = 0.05");
    CHECK_THAT(e, Catch::Contains("spike_holds"));
  }
}
