// motioncue replay, run as a separate process: the thesis cases end to end, determinism,
// parallel drives, and bad input that must leave no result behind.
#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "motioncue/config/csv_table.hpp"
#include "motioncue/version.hpp"
#include "support/test_support.hpp"

using namespace motioncue;
namespace fs = std::filesystem;

namespace {
using Run = test::CommandRun;
Run motioncue_cli(const std::string& args, const fs::path& dir) {
  return test::run_command(std::string("'") + MOTIONCUE_CLI + "' " + args, dir);
}
std::string scenario(const char* name) { return "'" + (test::config_dir() / "scenarios" / name).string() + "'"; }

// A number of summary.json, top-level or in the object `in` (parsed with nlohmann-json, as
// every JSON we read).
double json_number(const std::string& json, const std::string& key, const std::string& in = "") {
  const nlohmann::json top = nlohmann::json::parse(json);
  const nlohmann::json& j = in.empty() ? top : top.at(in);
  REQUIRE(j.contains(key));
  return j.at(key).get<double>();
}
CsvTable csv(const fs::path& file) {
  std::ifstream in(file);
  return CsvTable::read(in, file.string());
}
}  // namespace

TEST_CASE("replay: thesis Case 1 with the hydraulic plant writes a full report", "[replay][thesis][slow]") {
  test::TempDir dir;
  const Run r = motioncue_cli("replay --scenario " + scenario("thesis_case1.toml") + " --out '" + (dir.path / "c1").string() + "'", dir.path);
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Catch::Contains("report:") && Catch::Contains("real time"));
  const std::string js = test::read_file(dir.path / "c1" / "summary.json");
  for (const char* k : {"max_leg_length_error_m", "max_position_error_m", "max_angle_error_rad", "min_stroke_margin_m",
                        "max_leg_force_N", "peak_hydraulic_power_W", "guard_active_s", "real_time_factor"})
    CHECK(js.find(std::string("\"") + k + "\"") != std::string::npos);
  CHECK(json_number(js, "max_leg_length_error_m") < 2e-3);   // the thesis: 2 mm (Fig. 4-9, 4-10)
  CHECK(json_number(js, "max_position_error_m") < 1.5e-3);   // Fig. 4-17
  CHECK(json_number(js, "max_angle_error_rad") < 0.15 * M_PI / 180);  // Fig. 4-18
  CHECK(json_number(js, "min_stroke_margin_m") > 0.02);
  CHECK(json_number(js, "real_time_factor") > 1.0);
  const CsvTable t = csv(dir.path / "c1" / "timeseries.csv");
  CHECK(t.rows() == 20000);
  for (const char* c : {"time_s", "x_m", "pitch_rad", "leg1_length_cmd_m", "leg6_length_m", "leg3_force_N",
                        "x_act_m", "yaw_act_rad", "perceived_f_veh_x_mps2", "perceived_w_sim_z_radps"})
    CHECK(t.find(c) >= 0);
  // The shape of Fig. 4-11 and 4-15 in the file itself: nose-up tilt near −11°, back to level.
  const auto pitch = t.numbers("pitch_rad");
  CHECK(*std::min_element(pitch.begin(), pitch.end()) * 180 / M_PI < -9.0);
  CHECK(std::abs(pitch.back()) < 1e-3);
  for (const char* png : {"fig4_03_04_vehicle_motion.png", "fig4_05_06_actuator_forces.png",
                          "fig4_07_08_actuator_lengths.png", "fig4_09_10_length_errors.png",
                          "fig4_11_16_platform_pose.png", "fig4_17_18_pose_errors.png", "hydraulics.png", "perception.png"}) {
    const std::string data = test::read_file(dir.path / "c1" / png);
    INFO(png);
    REQUIRE(data.size() > 1000);
    CHECK(data.substr(1, 3) == "PNG");
  }
  // Nothing temporary is left behind.
  for (const auto& e : fs::directory_iterator(dir.path / "c1"))
    CHECK(e.path().filename().string().rfind(".motioncue-partial", 0) != 0);
}

TEST_CASE("replay: the plant overrides reach the engine and the summary names them", "[replay][slow]") {
  test::TempDir dir;
  const auto out = [&](const char* n) { return " --no-figures --quiet --out '" + (dir.path / n).string() + "'"; };
  Run r = motioncue_cli("replay --scenario " + scenario("thesis_case1.toml") + " --integrator rk4 --load-model coupled" +
                            out("a"),
                        dir.path);
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(test::read_file(dir.path / "a" / "summary.json"), Catch::Contains("\"plant\": \"on (rk4, coupled load)\""));
  r = motioncue_cli("replay --scenario " + scenario("thesis_case1.toml") + " --plant off" + out("b"), dir.path);
  REQUIRE(r.status == 0);
  const std::string js = test::read_file(dir.path / "b" / "summary.json");
  CHECK_THAT(js, Catch::Contains("\"plant\": \"off\""));
  CHECK(json_number(js, "max_leg_length_error_m") == 0.0);  // the "actual" motion is the command
  r = motioncue_cli("replay --scenario " + scenario("thesis_case1.toml") + " --load-model stiff" + out("c"), dir.path);
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("--load-model") && Catch::Contains("stiff"));
  CHECK(!fs::exists(dir.path / "c" / "summary.json"));
}

TEST_CASE("replay: a report folder reused without figures keeps no figure of the earlier run", "[replay][slow]") {
  test::TempDir dir;
  const std::string out = " --out '" + (dir.path / "r").string() + "'";
  REQUIRE(motioncue_cli("replay --quiet --scenario " + scenario("thesis_case1.toml") + out, dir.path).status == 0);
  REQUIRE(fs::exists(dir.path / "r" / "fig4_11_16_platform_pose.png"));
  test::write_file(dir.path / "r" / "notes.txt", "mine");
  const Run r = motioncue_cli("replay --quiet --no-figures --scenario " + scenario("thesis_case2.toml") + out, dir.path);
  REQUIRE(r.status == 0);
  for (const auto& e : fs::directory_iterator(dir.path / "r")) CHECK(e.path().extension() != ".png");
  CHECK(!fs::exists(dir.path / "r" / "figures.gp"));
  CHECK(test::read_file(dir.path / "r" / "notes.txt") == "mine");  // not a replay file: left alone
  const std::string js = test::read_file(dir.path / "r" / "summary.json");
  CHECK_THAT(js, Catch::Contains("\"name\": \"thesis_case2\""));
  // Both real-time factors: the engine's alone, and the run's with the time series written.
  CHECK(json_number(js, "run_real_time_factor") > 0.0);
  CHECK(json_number(js, "run_real_time_factor") < json_number(js, "real_time_factor"));
  CHECK(json_number(js, "run_wall_time_s") > json_number(js, "engine_wall_time_s"));
  // A folder that holds no replay report: a picture of the user's named like ours stays.
  fs::create_directories(dir.path / "mine");
  test::write_file(dir.path / "mine" / "perception.png", "my picture");
  REQUIRE(motioncue_cli("replay --quiet --no-figures --scenario " + scenario("thesis_case1.toml") + " --out '" +
                            (dir.path / "mine").string() + "'",
                        dir.path)
              .status == 0);
  CHECK(test::read_file(dir.path / "mine" / "perception.png") == "my picture");
  REQUIRE(motioncue_cli("replay --quiet --no-figures --plant off --scenario " + scenario("thesis_case1.toml") +
                            " --out '" + (dir.path / "mine").string() + "'",
                        dir.path)
              .status == 0);  // a second report there: still only its own files replaced
  CHECK(test::read_file(dir.path / "mine" / "perception.png") == "my picture");
}

TEST_CASE("replay: two runs of the same input give byte-identical timeseries.csv", "[replay][slow]") {
  test::TempDir dir;
  for (const char* o : {"a", "b"})
    REQUIRE(motioncue_cli("replay --no-figures --quiet --scenario " + scenario("thesis_case2.toml") + " --out '" +
                              (dir.path / o).string() + "'",
                          dir.path)
                .status == 0);
  const std::string a = test::read_file(dir.path / "a" / "timeseries.csv");
  CHECK(a.size() > 1000000);
  CHECK(a == test::read_file(dir.path / "b" / "timeseries.csv"));
}

TEST_CASE("replay: several drives run in parallel and equal the single runs", "[replay][slow]") {
  test::TempDir dir;
  REQUIRE(motioncue_cli("replay --no-figures --quiet --jobs 2 --plant off --scenario " + scenario("hard_brake.toml") +
                            " --scenario " + scenario("double_lane_change.toml") + " --out '" + (dir.path / "par").string() + "'",
                        dir.path)
              .status == 0);
  REQUIRE(motioncue_cli("replay --no-figures --quiet --plant off --scenario " + scenario("hard_brake.toml") + " --out '" +
                            (dir.path / "one").string() + "'",
                        dir.path)
              .status == 0);
  CHECK(test::read_file(dir.path / "par" / "hard_brake" / "timeseries.csv") ==
        test::read_file(dir.path / "one" / "timeseries.csv"));
  CHECK(fs::exists(dir.path / "par" / "double_lane_change" / "summary.json"));
}

TEST_CASE("replay: a recorded CSV drive at 100 Hz is interpolated to 1 kHz", "[replay]") {
  test::TempDir dir;
  std::ostringstream s;
  s << "time_s,ax_mps2,ay_mps2,az_mps2,wx_radps,wy_radps,wz_radps,speed_mps,extra\n";
  for (int i = 0; i <= 500; ++i) {
    const double t = 0.01 * i;
    s << t << "," << (t > 1 ? 2.0 : 0.0) << ",0,0,0,0," << 0.1 * std::sin(t) << ",20,x\n";
  }
  test::write_file(dir.path / "drive.csv", s.str());
  const Run r = motioncue_cli("replay --no-figures --input '" + (dir.path / "drive.csv").string() + "' --out '" +
                                  (dir.path / "out").string() + "'",
                              dir.path);
  INFO(r.err);
  REQUIRE(r.status == 0);
  const CsvTable t = csv(dir.path / "out" / "timeseries.csv");
  CHECK(t.rows() == 5000);
  const auto ax = t.numbers("ax_mps2");
  CHECK(ax[1500] == Approx(2.0));
  CHECK(ax[1004] == Approx(2.0 * 0.5).margin(1e-9));  // halfway between the samples at 1.00 and 1.01 s
}

TEST_CASE("replay: bad input gets one clear message, a non-zero exit and no result", "[replay][badinput]") {
  test::TempDir dir;
  const auto expect_failure = [&](const std::string& content, const std::string& ext, const std::vector<std::string>& words) {
    const fs::path in = dir.path / ("bad" + ext);
    const fs::path out = dir.path / "out_bad";
    test::write_file(in, content);
    const Run r = motioncue_cli(std::string("replay ") + (ext == ".csv" ? "--input '" : "--scenario '") + in.string() +
                                    "' --out '" + out.string() + "'",
                                dir.path);
    INFO(content << "\n-> " << r.err);
    CHECK(r.status != 0);
    for (const auto& w : words) CHECK_THAT(r.err, Catch::Contains(w));
    CHECK_FALSE(fs::exists(out / "timeseries.csv"));
    CHECK_FALSE(fs::exists(out / "summary.json"));
  };
  const std::string hdr = "time_s,ax_mps2,ay_mps2,az_mps2,wx_radps,wy_radps,wz_radps\n";
  expect_failure("time_s,ax_mps2,ay_mps2,az_mps2,wx_radps,wy_radps\n0,0,0,0,0,0\n1,0,0,0,0,0\n", ".csv", {"wz_radps", "missing column"});
  expect_failure(hdr + "0,0,0,0,0,0,0\n0.1,0,0,0,0,0,0\n0.05,0,0,0,0,0,0\n", ".csv", {"time_s", ":4", "backwards", "increase"});
  expect_failure(hdr + "0,0,0,0,0,0,0\n1,nan,0,0,0,0,0\n", ".csv", {"ax_mps2", "row 2", "finite"});
  expect_failure("", ".csv", {"empty"});
  expect_failure(hdr + "0,0,0,0,0,0,0\n1,0,0,0,0,0\n", ".csv", {"cells"});
  expect_failure("[scenario]\nname = \"x/../..\"\nmanoeuvre = \"brake_to_stop\"\nduration_s = 5.0\ninitial_speed_mps = 10.0\n",
                 ".toml", {"name", "x/../..", ":2", "report folder"});
  expect_failure("[scenario]\nname = \"x\"\nmanoeuvre = \"drift\"\nduration_s = 5.0\ninitial_speed_mps = 10.0\n", ".toml",
                 {"manoeuvre", "drift", "double_lane_change", ":3"});
  expect_failure("[scenario]\nname = \"x\"\nmanoeuvre = \"profile\"\nduration_s = 5.0\ninitial_speed_mps = 10.0\n"
                 "[profile]\nblend_s = 0.2\naccel_mps2 = [[0.0, 0.0], [2.0, 1.0], [1.0, 0.0]]\nyaw_rate_radps = [[0.0, 0.0]]\n",
                 ".toml", {"accel_mps2", "earlier"});
}

TEST_CASE("replay: a failure halfway leaves the earlier result intact and no partial files", "[replay][badinput][slow]") {
  test::TempDir dir;
  const fs::path out = dir.path / "keep";
  REQUIRE(motioncue_cli("replay --no-figures --quiet --plant off --scenario " + scenario("hard_brake.toml") + " --out '" + out.string() + "'", dir.path).status == 0);
  const std::string before = test::read_file(out / "summary.json");
  // A second run that fails (unwritable figures are only a warning; an unknown config is an error).
  const Run r = motioncue_cli("replay --config '" + (dir.path / "nope.toml").string() + "' --scenario " +
                                  scenario("hard_brake.toml") + " --out '" + out.string() + "'",
                              dir.path);
  CHECK(r.status != 0);
  CHECK_THAT(r.err, Catch::Contains("nope.toml"));
  CHECK(test::read_file(out / "summary.json") == before);
  for (const auto& e : fs::directory_iterator(out)) CHECK(e.path().filename().string().rfind(".motioncue-partial", 0) != 0);

  // A run that really fails halfway: the shell limits the size of any file the tool writes
  // to 256 kB (SIGXFSZ ignored, so the write fails with EFBIG instead of killing it), and
  // the time series (about 30 MB) cannot be written to the end.
  const std::string cmd = "ulimit -f 512; trap '' XFSZ; '" + std::string(MOTIONCUE_CLI) +
                          "' replay --no-figures --quiet --plant off --scenario " + scenario("thesis_case1.toml") +
                          " --out '" + out.string() + "' 2> '" + (dir.path / "err2.txt").string() + "'";
  const int st = std::system(("sh -c \"" + cmd + "\"").c_str());
  CHECK(WIFEXITED(st));
  CHECK(WEXITSTATUS(st) != 0);
  CHECK_THAT(test::read_file(dir.path / "err2.txt"), Catch::Contains("timeseries.csv") && Catch::Contains("failed"));
  CHECK(test::read_file(out / "summary.json") == before);  // the earlier, complete result
  CHECK(fs::file_size(out / "timeseries.csv") > 0);
  for (const auto& e : fs::directory_iterator(out)) CHECK(e.path().filename().string().rfind(".motioncue-partial", 0) != 0);
}

TEST_CASE("replay: ticks beyond the pump's rating are flagged in the time series and warned about", "[replay][slow]") {
  // A 1 L/min pump cannot feed Case 1: every moving tick exceeds it.
  test::TempDir dir;
  std::string platform = test::read_file(test::config_dir() / "platforms" / "default.toml");
  const std::string from = "pump_flow_max_Lpm = 150.0";
  REQUIRE(platform.find(from) != std::string::npos);
  platform.replace(platform.find(from), from.size(), "pump_flow_max_Lpm = 1.0");
  test::write_file(dir.path / "platform.toml", platform);
  std::string engine = test::shipped_engine_text();
  const std::string shipped_platform = "\"" + (test::config_dir() / "platforms/default.toml").string() + "\"";
  engine.replace(engine.find(shipped_platform), shipped_platform.size(), "\"" + (dir.path / "platform.toml").string() + "\"");
  test::write_file(dir.path / "m.toml", engine);
  const Run r = motioncue_cli("replay --no-figures --config '" + (dir.path / "m.toml").string() + "' --scenario " +
                                  scenario("thesis_case1.toml") + " --out '" + (dir.path / "r").string() + "'",
                              dir.path);
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.err, Catch::Contains("exceeded the pump's flow or power rating") && Catch::Contains("thesis_case1"));
  const std::string js = test::read_file(dir.path / "r" / "summary.json");
  CHECK(json_number(js, "pump_flow_exceeded_ticks", "hydraulic_capacity") > 1000);
  CHECK(json_number(js, "pump_exceeded_first_s", "hydraulic_capacity") >= 0.0);
  const CsvTable t = csv(dir.path / "r" / "timeseries.csv");
  const auto flags = t.numbers("engine_flags");
  long flagged = 0;
  for (double f : flags) flagged += (long(f) & 1024) ? 1 : 0;
  CHECK(flagged == long(json_number(js, "pump_flow_exceeded_ticks", "hydraulic_capacity")));
  // The shipped 150 L/min pump: no tick flagged, no warning.
  const Run ok = motioncue_cli("replay --no-figures --scenario " + scenario("thesis_case1.toml") + " --out '" +
                                   (dir.path / "s").string() + "'",
                               dir.path);
  REQUIRE(ok.status == 0);
  CHECK(ok.err.find("pump") == std::string::npos);
  for (double f : csv(dir.path / "s" / "timeseries.csv").numbers("engine_flags")) CHECK((long(f) & 1024) == 0);
}

TEST_CASE("replay: several --config compare configurations on the same drives, in parallel, a folder each", "[replay][slow]") {
  test::TempDir dir;
  const std::string cfg = (test::config_dir() / "motioncue.toml").string(),
                    agg = (test::config_dir() / "motioncue_aggressive.toml").string();
  const Run r = motioncue_cli("replay --quiet --no-figures --jobs 2 --config '" + cfg + "' --config '" + agg +
                                  "' --scenario " + scenario("thesis_case1.toml") + " --scenario " +
                                  scenario("hard_brake.toml") + " --out '" + (dir.path / "cmp").string() + "'",
                              dir.path);
  INFO(r.err);
  REQUIRE(r.status == 0);
  for (const char* c : {"motioncue", "motioncue_aggressive"})
    for (const char* d : {"thesis_case1", "hard_brake"}) CHECK(fs::exists(dir.path / "cmp" / c / d / "summary.json"));
  // comparison.md: a row per run with that run's own summary.json figures, and the means.
  {
    const std::string md = test::read_file(dir.path / "cmp" / "comparison.md");
    CHECK_FALSE(fs::exists(dir.path / "cmp" / "comparison.png"));  // --no-figures
    CHECK_FALSE(fs::exists(dir.path / "cmp" / "comparison.md.tmp"));
    const auto cells_of = [&](const std::string& first, const std::string& second) {
      std::vector<std::string> cells;
      std::istringstream lines(md);
      for (std::string line; std::getline(lines, line);) {
        if (line.rfind("| " + first + " | " + second + " |", 0) != 0) continue;
        std::istringstream row(line.substr(1));
        for (std::string c; std::getline(row, c, '|');) cells.push_back(c.substr(1, c.size() - 2));
      }
      return cells;
    };
    const auto fmt = [](const char* f, double x) {
      char b[64];
      std::snprintf(b, sizeof b, f, x);
      return std::string(b);
    };
    for (const char* c : {"motioncue", "motioncue_aggressive"}) {
      double sum = 0.0;
      for (const char* d : {"thesis_case1", "hard_brake"}) {
        INFO(c << " on " << d);
        const nlohmann::json j = nlohmann::json::parse(test::read_file(dir.path / "cmp" / c / d / "summary.json"));
        const auto cells = cells_of(d, c);
        REQUIRE(cells.size() == 8);
        const double index = j.at("perception").at("error_index").get<double>();
        double fc = 0.0, peak_w = 0.0;
        for (const auto& [axis, v] : j.at("perception").at("axes").items()) {
          fc += v.at("false_cue_s").get<double>();
          if (axis[0] == 'w') peak_w = std::max(peak_w, v.at("peak_error_radps").get<double>());
        }
        double stroke = 0.0;
        for (const auto& x : j.at("peak_stroke_use_per_leg")) stroke = std::max(stroke, x.get<double>());
        CHECK(cells[2] == fmt("%.3f", index));
        CHECK(cells[3] == fmt("%.2f", fc));
        CHECK(cells[4] == fmt("%.2f", peak_w * 180.0 / M_PI));
        CHECK(cells[5] == fmt("%.4f", stroke));
        CHECK(cells[6] == fmt("%.3f", j.at("guard_active_s").get<double>()));
        CHECK(cells[7] == fmt("%.0f", j.at("max_leg_force_N").get<double>()));
        sum += index;
      }
      const std::string mean_row = "| " + std::string(c) + " | " + fmt("%.3f", sum / 2) + " |";
      CHECK_THAT(md, Catch::Contains(mean_row));
    }
  }
  // Each equals its single run.
  const Run one = motioncue_cli("replay --quiet --no-figures --config '" + agg + "' --scenario " +
                                    scenario("hard_brake.toml") + " --out '" + (dir.path / "one").string() + "'",
                                dir.path);
  REQUIRE(one.status == 0);
  CHECK(test::read_file(dir.path / "cmp" / "motioncue_aggressive" / "hard_brake" / "timeseries.csv") ==
        test::read_file(dir.path / "one" / "timeseries.csv"));
  CHECK(test::read_file(dir.path / "cmp" / "motioncue" / "hard_brake" / "timeseries.csv") !=
        test::read_file(dir.path / "one" / "timeseries.csv"));
  // Two configurations of the same file name (a/motioncue.toml, b/motioncue.toml): a folder each.
  const std::string engine = test::shipped_engine_text();
  for (const char* d : {"a", "b"}) {
    fs::create_directories(dir.path / d);
    test::write_file(dir.path / d / "motioncue.toml", engine);
  }
  const Run same = motioncue_cli("replay --quiet --no-figures --plant off --config '" + (dir.path / "a/motioncue.toml").string() +
                                     "' --config '" + (dir.path / "b/motioncue.toml").string() + "' --scenario " +
                                     scenario("hard_brake.toml") + " --out '" + (dir.path / "same").string() + "'",
                                 dir.path);
  INFO(same.err);
  REQUIRE(same.status == 0);
  CHECK(fs::exists(dir.path / "same" / "a_motioncue" / "summary.json"));
  CHECK(fs::exists(dir.path / "same" / "b_motioncue" / "summary.json"));
  // An existing file as the report folder is refused, naming --out, before anything runs.
  test::write_file(dir.path / "afile", "x");
  const Run bad = motioncue_cli("replay --scenario " + scenario("thesis_case1.toml") + " --out '" +
                                    (dir.path / "afile").string() + "'",
                                dir.path);
  CHECK(bad.status == 2);
  CHECK_THAT(bad.err, Catch::Contains("--out") && Catch::Contains("is a file"));
}

TEST_CASE("replay: a comparison draws comparison.png, a rerun without figures removes it, a single run writes none", "[replay][slow]") {
  test::TempDir dir;
  const std::string cfg = (test::config_dir() / "motioncue.toml").string(),
                    agg = (test::config_dir() / "motioncue_aggressive.toml").string();
  const fs::path out = dir.path / "cmp";
  const std::string runs = "--plant off --config '" + cfg + "' --config '" + agg + "' --scenario " + scenario("hard_brake.toml") +
                           " --out '" + out.string() + "'";
  const Run r = motioncue_cli("replay " + runs, dir.path);
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Catch::Contains("comparison of the 2 runs") && Catch::Contains("comparison.png"));
  CHECK_THAT(r.err, !Catch::Contains("warning"));  // gnuplot's own messages stay in its log
  // No progress bar for several runs; a line as each ends, with its index.
  CHECK_THAT(r.err, Catch::Contains("[1/2, ") && Catch::Contains("[2/2, ") && Catch::Contains(" on hard_brake done: error index "));
  CHECK(fs::file_size(out / "comparison.png") > 5000);
  CHECK(fs::exists(out / "comparison.gp"));
  CHECK_FALSE(fs::exists(out / "comparison.tmp.png"));
  CHECK_FALSE(fs::exists(out / "comparison.gp.log"));
  // One row per drive, the error index of each configuration, then its false-cue time.
  std::istringstream dat(test::read_file(out / "comparison.dat"));
  std::string header, drive;
  std::getline(dat, header);
  double v[4] = {0, 0, 0, 0};
  dat >> drive >> v[0] >> v[1] >> v[2] >> v[3];
  CHECK(drive == "\"hard_brake\"");
  for (int k = 0; k < 2; ++k) {
    const nlohmann::json j =
        nlohmann::json::parse(test::read_file(out / (k == 0 ? "motioncue" : "motioncue_aggressive") / "summary.json"));
    double fc = 0.0;
    for (const auto& [axis, a] : j.at("perception").at("axes").items()) fc += a.at("false_cue_s").get<double>();
    CHECK(v[k] == Approx(j.at("perception").at("error_index").get<double>()).epsilon(1e-5));
    CHECK(v[2 + k] == Approx(fc).epsilon(1e-5).margin(1e-9));
  }
  const Run again = motioncue_cli("replay --no-figures --quiet " + runs, dir.path);
  REQUIRE(again.status == 0);
  CHECK(again.err.empty());  // --quiet: not even the progress lines
  CHECK_FALSE(fs::exists(out / "comparison.png"));
  CHECK(fs::exists(out / "comparison.md"));
  const Run single = motioncue_cli("replay --no-figures --quiet --plant off --scenario " + scenario("hard_brake.toml") +
                                       " --out '" + (dir.path / "one").string() + "'",
                                   dir.path);
  REQUIRE(single.status == 0);
  CHECK_FALSE(fs::exists(dir.path / "one" / "comparison.md"));
}

// summary.json is written by nlohmann-json: a scenario file whose path has a tab, quotes, a
// backslash and non-ASCII letters (the path is the summary's "input") gives valid JSON that
// reads back to the same path (the hand-written writer escaped only quotes, backslashes and
// newlines: a raw tab is invalid JSON). And every summary.json says which motioncue wrote it.
TEST_CASE("replay: summary.json is valid JSON for any input path, and records the version", "[replay][json]") {
  test::TempDir dir;
  const fs::path odd = dir.path / "drive\tno \"1\" back\\slash \xC3\x9C" "berholen.toml";
  test::write_file(odd, test::read_file(test::config_dir() / "scenarios" / "thesis_case1.toml"));
  const Run r = motioncue_cli("replay --quiet --no-figures --plant off --scenario '" + odd.string() + "' --out '" +
                                  (dir.path / "o").string() + "'",
                              dir.path);
  INFO(r.err);
  REQUIRE(r.status == 0);
  const std::string text = test::read_file(dir.path / "o" / "summary.json");
  nlohmann::json j;
  REQUIRE_NOTHROW(j = nlohmann::json::parse(text));
  CHECK(j.at("input").get<std::string>() == odd.string());
  CHECK(text.find('\t') == std::string::npos);  // escaped, not raw
  CHECK(j.at("motioncue_version").get<std::string>() == motioncue::version());
  CHECK(j.at("motioncue_version").get<std::string>() == MOTIONCUE_VERSION_STRING);
  CHECK(j.at("git_revision").get<std::string>() == motioncue::git_revision());
  CHECK(!j.at("git_revision").get<std::string>().empty());
}

namespace {
double max_of_json_array(const std::string& json, const std::string& key) {
  const auto p = json.find("\"" + key + "\":");
  REQUIRE(p != std::string::npos);
  std::istringstream in(json.substr(json.find('[', p) + 1, json.find(']', p) - json.find('[', p) - 1));
  double m = -1e300;
  for (std::string cell; std::getline(in, cell, ',');) m = std::max(m, std::stod(cell));
  return m;
}
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto p = text.find(from);
  REQUIRE(p != std::string::npos);
  return text.replace(p, from.size(), to);
}
std::string drive(const char* name) { return "'" + (test::config_dir() / "drives" / name).string() + "'"; }
}  // namespace

TEST_CASE("replay: the shipped IMU-like city drive: no guard, no step on tick 1, its spikes held", "[replay][imu][slow]") {
  test::TempDir dir;
  // Everything checked here is the command (upstream of the plant: the same to the bit with
  // the plant on), so the plant is off; CVODE's replays are the Case 1/2 regression's.
  // Without the input conditioning (the state before it): the mid-drive start is a step of
  // about the legs' acceleration limit on tick 1, the spikes and the vibration reach the legs.
  std::string off = test::shipped_engine_text();
  off = replaced(off, "fade_in_s = 1.0", "fade_in_s = 0.0");
  off = replaced(off, "force_lowpass_order = [2, 2, 2]", "force_lowpass_order = [0, 0, 0]");
  off = replaced(off, "rate_lowpass_order = [2, 2, 2]", "rate_lowpass_order = [0, 0, 0]");
  off = replaced(off, "force_spike_rate_mps3 = 400.0", "force_spike_rate_mps3 = 0.0");
  off = replaced(off, "rate_spike_rate_radps2 = 40.0", "rate_spike_rate_radps2 = 0.0");
  test::write_file(dir.path / "off.toml", off);
  const Run before = motioncue_cli("replay --no-figures --quiet --plant off --config '" + (dir.path / "off.toml").string() +
                                       "' --input " + drive("imu_city.csv") + " --out '" + (dir.path / "before").string() + "'",
                                   dir.path);
  INFO(before.err);
  REQUIRE(before.status == 0);
  const std::string jb = test::read_file(dir.path / "before" / "summary.json");
  // The shipped configuration.
  const Run after = motioncue_cli("replay --no-figures --quiet --plant off --input " + drive("imu_city.csv") + " --out '" +
                                      (dir.path / "after").string() + "'",
                                  dir.path);
  INFO(after.err);
  REQUIRE(after.status == 0);
  const std::string ja = test::read_file(dir.path / "after" / "summary.json");
  // The commanded legs' acceleration (from their commanded velocities): on the first ticks,
  // and its peak after the first 0.1 s.
  const auto leg_acceleration = [](const CsvTable& t, double& first, double& peak) {
    std::vector<std::vector<double>> v;
    for (int i = 1; i <= 6; ++i) v.push_back(t.numbers("leg" + std::to_string(i) + "_velocity_cmd_mps"));
    first = peak = 0.0;
    for (std::size_t k = 0; k < v[0].size(); ++k)
      for (int i = 0; i < 6; ++i) {
        const double a = std::abs(v[i][k] - (k > 0 ? v[i][k - 1] : 0.0)) / 1e-3;
        if (k < 3) first = std::max(first, a);
        if (k > 100) peak = std::max(peak, a);
      }
  };
  double first_b, peak_b, first_a, peak_a;
  leg_acceleration(csv(dir.path / "before" / "timeseries.csv"), first_b, peak_b);
  leg_acceleration(csv(dir.path / "after" / "timeseries.csv"), first_a, peak_a);
  std::printf("imu_city.csv without the input conditioning: guard %.3f s, leg acceleration %.2f m/s² on tick 1, peak %.2f "
              "after; with it: guard %.3f s, %.3f m/s² on tick 1, peak %.2f, %ld spike ticks held\n",
              json_number(jb, "guard_active_s"), first_b, peak_b, json_number(ja, "guard_active_s"), first_a, peak_a,
              long(json_number(ja, "input_spike_ticks")));
  CHECK(first_b > 5.0);  // the problem is real: tick 1 was a step of about the legs' limit (10 m/s²)
  CHECK(json_number(ja, "guard_active_s") == 0.0);
  CHECK(json_number(ja, "guard_first_active_s") == -1.0);
  CHECK(first_a < 0.05);          // no step on tick 1
  CHECK(peak_a < 0.6 * peak_b);   // the spikes and the vibration no longer reach the legs
  CHECK(json_number(ja, "input_spike_ticks") >= 10);  // the ten spikes (each held over its sample's ticks)
  CHECK(json_number(jb, "input_spike_ticks") == 0.0);
  // No stderr warning: the file says it is specific force.
  CHECK(after.err.find("looks like specific force") == std::string::npos);
}

TEST_CASE("replay: the IMU-like drive's clean version stays within 0.8 of the stroke", "[replay][imu][slow]") {
  test::TempDir dir;
  // The commanded stroke (the plant off: upstream of it).
  const Run r = motioncue_cli("replay --no-figures --quiet --plant off --input " + drive("imu_city_clean.csv") + " --out '" +
                                  (dir.path / "c").string() + "'",
                              dir.path);
  INFO(r.err);
  REQUIRE(r.status == 0);
  const std::string js = test::read_file(dir.path / "c" / "summary.json");
  const double use = max_of_json_array(js, "peak_stroke_use_per_leg");
  std::printf("imu_city_clean.csv: peak stroke use %.3f\n", use);
  CHECK(use <= 0.8);
  CHECK(use > 0.1);  // it does move the platform
  CHECK(json_number(js, "guard_active_s") == 0.0);
}

TEST_CASE("replay: an IMU file given as acceleration is warned about, naming the columns to use", "[replay][imu]") {
  test::TempDir dir;
  std::string text = test::read_file(test::config_dir() / "drives" / "imu_city_clean.csv");
  text = replaced(text, "fx_mps2,fy_mps2,fz_mps2", "ax_mps2,ay_mps2,az_mps2");
  test::write_file(dir.path / "imu_as_acc.csv", text.substr(0, text.rfind('\n', 60000) + 1));  // the first seconds
  const Run r = motioncue_cli("replay --no-figures --quiet --config '" + (test::config_dir() / "motioncue.toml").string() +
                                  "' --input '" + (dir.path / "imu_as_acc.csv").string() + "' --out '" + (dir.path / "w").string() + "'",
                              dir.path);
  INFO(r.err);
  CHECK_THAT(r.err, Catch::Contains("imu_as_acc.csv") && Catch::Contains("looks like specific force") &&
                        Catch::Contains("fx_mps2, fy_mps2, fz_mps2"));
}
