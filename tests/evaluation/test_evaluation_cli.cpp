// motioncue omct (the shortened run CI does) and the replay's perception scores, run as a
// separate process.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "motioncue/config/csv_table.hpp"
#include "support/test_support.hpp"

using namespace motioncue;
namespace fs = std::filesystem;

namespace {
using Run = test::CommandRun;
Run motioncue_cli(const std::string& args, const fs::path& dir) {
  return test::run_command(std::string("'") + MOTIONCUE_CLI + "' " + args, dir);
}
CsvTable csv(const fs::path& file) {
  std::ifstream in(file);
  return CsvTable::read(in, file.string());
}
std::string q(const fs::path& p) { return "'" + p.string() + "'"; }
}  // namespace

// Four of the ten tests (a rotation, the tilt-coordinated surge, heave, a cross-axis test):
// the command, its files and both chains. All ten on the cueing chain against the linear
// model are test_omct.cpp's ("OMCT: default tuning"); the whole chain of all ten is the full
// OMCT's (docs/evaluation.md). All ten here cost 81 s of CI's suite, these four a third.
const std::vector<std::string> kCliTests = {"pitch", "surge", "heave", "roll_to_sway"};

TEST_CASE("omct --short --tests: both chains, twelve frequencies, Bode plots, the cueing chain on its linear model",
          "[omct][cli][slow]") {
  test::TempDir dir;
  const Run r = motioncue_cli("omct --short --tests pitch,surge,heave,roll_to_sway --config " +
                                  q(test::config_dir() / "motioncue.toml") + " --out " + q(dir.path / "omct"),
                              dir.path);
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Catch::Contains("report:") && Catch::Contains("roll_to_sway"));
  const CsvTable t = csv(dir.path / "omct" / "omct.csv");
  CHECK(t.header() == std::vector<std::string>{"test", "input", "output", "chain", "frequency_radps", "amplitude", "gain",
                                               "phase_deg", "limit_touched"});
  REQUIRE(t.rows() == kCliTests.size() * 2 * 12);
  const CsvTable m = csv(dir.path / "omct" / "omct_model.csv");
  // The model at the OMCT frequencies, by test.
  std::map<std::pair<std::string, long>, std::pair<double, double>> model;
  const auto key = [](std::string_view test, double w) { return std::make_pair(std::string(test), std::lround(w * 1e6)); };
  for (std::size_t i = 0; i < m.rows(); ++i)
    model[key(m.cell(i, 0), m.number(i, 1))] = {m.number(i, 2), m.number(i, 3)};
  std::map<std::pair<std::string, long>, std::pair<double, double>> cueing;
  std::map<std::string, int> rows_per_test;
  for (std::size_t i = 0; i < t.rows(); ++i) {
    const std::string test(t.cell(i, 0)), chain(t.cell(i, 3));
    const double w = t.number(i, 4), gain = t.number(i, 6), phase = t.number(i, 7);
    INFO(test << " " << chain << " at " << w << " rad/s: gain " << gain << ", phase " << phase << "°, "
              << t.cell(i, 8));
    ++rows_per_test[test];
    CHECK(t.cell(i, 8) == "none");
    CHECK(t.number(i, 5) > 0.0);
    REQUIRE(model.count(key(test, w)) == 1);
    const auto [mg, mp] = model[key(test, w)];
    if (chain == "cueing") {
      CHECK(std::abs(gain / mg - 1.0) < 0.01);
      CHECK(std::abs(phase - mp) < 1.0);  // phases are unwrapped next to the model's
      cueing[key(test, w)] = {gain, phase};
    } else {
      REQUIRE(chain == "whole");
      // Attitude: FK of the plant's legs follows the command closely at every frequency.
      const std::string out(t.cell(i, 2));
      const auto [cg, cp] = cueing.at(key(test, w));
      if (out.find("_rad") != std::string::npos) {
        CHECK(std::abs(gain / cg - 1.0) < 0.005);
        CHECK(std::abs(phase - cp) < 1.5);
      }
      // Specific force at low frequency likewise (docs/evaluation.md for the high end).
      if (w < 0.3) {
        CHECK(std::abs(gain / cg - 1.0) < 0.01);
        CHECK(std::abs(phase - cp) < 1.0);
      }
    }
  }
  CHECK(rows_per_test.size() == kCliTests.size());
  for (const std::string& name : kCliTests) CHECK(rows_per_test.count(name) == 1);  // the ones asked for, no other
  for (const auto& [name, n] : rows_per_test) {
    INFO(name);
    CHECK(n == 24);
    const std::string png = test::read_file(dir.path / "omct" / ("omct_" + name + ".png"));
    REQUIRE(png.size() > 1000);
    CHECK(png.substr(1, 3) == "PNG");
  }
  for (const auto& e : fs::directory_iterator(dir.path / "omct"))
    CHECK(e.path().filename().string().rfind(".motioncue-partial", 0) != 0);
}

TEST_CASE("omct: a bad option or test name is refused, naming it, and writes nothing", "[omct][cli]") {
  test::TempDir dir;
  Run r = motioncue_cli("omct --short --cycles 0 --out " + q(dir.path / "a"), dir.path);
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("--cycles") && Catch::Contains("is 0"));
  r = motioncue_cli("omct --short --tests pitch,nope --out " + q(dir.path / "b"), dir.path);
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("'nope' is not an OMCT test") && Catch::Contains("pitch_to_surge"));
  r = motioncue_cli("omct --short --whole-tolerance 2 --out " + q(dir.path / "c"), dir.path);
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("--whole-tolerance") && Catch::Contains("is 2") && Catch::Contains("(0, 1)"));
  CHECK(!fs::exists(dir.path / "a" / "omct.csv"));
  CHECK(!fs::exists(dir.path / "b" / "omct.csv"));
  r = motioncue_cli("omct --short --config a.toml --config b.toml --out " + q(dir.path / "d"), dir.path);
  CHECK(r.status == 2);  // omct measures one configuration
  CHECK_THAT(r.err, Catch::Contains("--config"));
  CHECK(!fs::exists(dir.path / "c" / "omct.csv"));
}

TEST_CASE("omct: a 50 ms input delay lags every point by ω·τ (one test, cueing chain)", "[omct][cli][delay][slow]") {
  test::TempDir dir;
  for (const char* d : {"0", "50"})
    REQUIRE(motioncue_cli(std::string("omct --short --plant off --no-figures --quiet --tests surge --input-delay-ms ") + d +
                              " --out " + q(dir.path / d),
                          dir.path)
                .status == 0);
  const CsvTable a = csv(dir.path / "0" / "omct.csv"), b = csv(dir.path / "50" / "omct.csv");
  REQUIRE(a.rows() == 12);
  REQUIRE(b.rows() == 12);
  for (std::size_t i = 0; i < a.rows(); ++i) {
    const double w = a.number(i, 4);
    INFO(w << " rad/s");
    CHECK(a.number(i, 7) - b.number(i, 7) == Approx(w * 0.050 * 180 / M_PI).margin(0.05));
    CHECK(b.number(i, 6) == Approx(a.number(i, 6)).epsilon(2e-3));
  }
}

TEST_CASE("replay: summary.json scores the perception error per axis and the peak stroke use per leg", "[perception][cli][slow]") {
  test::TempDir dir;
  const Run r = motioncue_cli("replay --quiet --scenario " + q(test::config_dir() / "scenarios" / "thesis_case1.toml") +
                                  " --out " + q(dir.path / "c1"),
                              dir.path);
  INFO(r.err);
  REQUIRE(r.status == 0);
  const nlohmann::json js = nlohmann::json::parse(test::read_file(dir.path / "c1" / "summary.json"));
  const nlohmann::json& perception = js.at("perception");
  CHECK(perception.contains("error_index"));
  for (const char* axis : {"f_x", "w_z"})
    for (const char* k : {"correlation", "above_threshold_s", "false_cues"}) CHECK(perception.at("axes").at(axis).contains(k));
  CHECK(perception.at("axes").at("f_x").contains("peak_error_mps2"));
  CHECK(perception.at("axes").at("w_z").contains("rms_error_radps"));
  CHECK(js.at("peak_stroke_use_per_leg").size() == 6);
  // Case 1's surge cannot be sustained: a clearly positive f_x error.
  CHECK(perception.at("axes").at("f_x").at("rms_error_mps2").get<double>() > 0.3);
  const std::string png = test::read_file(dir.path / "c1" / "perception.png");
  REQUIRE(png.size() > 1000);
  CHECK(png.substr(1, 3) == "PNG");
}
