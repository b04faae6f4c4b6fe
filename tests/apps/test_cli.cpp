// The commissioning command line, run as a separate process.
#include <catch2/catch.hpp>

#include <cstdio>
#include <random>
#include <sstream>

#include "motioncue/config/csv_table.hpp"
#include "motioncue/version.hpp"
#include "support/test_support.hpp"

using namespace motioncue;

namespace {
using Run = test::CommandRun;
// Runs the CLI with `args`, feeding `input` on stdin.
Run run(const std::string& args, const std::string& input, const std::filesystem::path& dir) {
  return test::run_command(std::string("'") + MOTIONCUE_CLI + "' " + args, dir, input);
}
constexpr const char* kPose[6] = {"x_m", "y_m", "z_m", "roll_rad", "pitch_rad", "yaw_rad"};
CsvTable table(const std::string& s) {
  std::istringstream in(s);
  return CsvTable::read(in, "output");
}
}  // namespace

TEST_CASE("cli: platform ik | fk round trip", "[cli]") {
  test::TempDir dir;
  const std::string poses =
      "yaw_rad,x_m,y_m,z_m,roll_rad,pitch_rad,comment\n"
      "0,0,0,0,0,0,neutral\n"
      "0.1,0.1,-0.05,0.03,0.02,-0.1,moved\n"
      "-0.2,-0.2,0.1,-0.1,0.05,0.08,moved\n";
  const Run ik = run("platform ik", poses, dir.path);
  REQUIRE(ik.status == 0);
  const auto t = table(ik.out);
  REQUIRE(t.rows() == 3);
  CHECK(t.number(0, t.require("leg1_length_m")) == Approx(1.55).margin(1e-3));
  CHECK(t.number(0, t.require("in_workspace")) == 1.0);
  CHECK(t.number(0, t.require("jacobian_condition")) > 1.0);
  const Run fk = run("platform fk", ik.out, dir.path);
  REQUIRE(fk.status == 0);
  const auto f = table(fk.out);
  const auto in = table(poses);
  for (std::size_t r = 0; r < 3; ++r) {
    CHECK(f.cell(r, f.require("status")) == "converged");
    for (const char* c : {"x_m", "y_m", "z_m", "roll_rad", "pitch_rad", "yaw_rad"})
      CHECK(f.number(r, f.require(c)) == Approx(in.number(r, in.require(c))).margin(1e-9));
  }
}

TEST_CASE("cli: platform id gives the static weight share at neutral", "[cli]") {
  test::TempDir dir;
  const Run id = run("platform id",
                     "x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad,xdot_mps,ydot_mps,zdot_mps,wx_radps,wy_radps,wz_radps,"
                     "xddot_mps2,yddot_mps2,zddot_mps2,wxdot_radps2,wydot_radps2,wzdot_radps2\n"
                     "0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0\n",
                     dir.path);
  REQUIRE(id.status == 0);
  const auto t = table(id.out);
  for (int i = 1; i <= 6; ++i) {
    const double F = t.number(0, t.require("leg" + std::to_string(i) + "_force_N"));
    CHECK(F > 1500.0);
    CHECK(F < 2500.0);
  }
}

TEST_CASE("cli: a malformed row names row and column and exits non-zero", "[cli]") {
  test::TempDir dir;
  const Run r = run("platform ik", "x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad\n0,0,0,0,0,0\n0,0,oops,0,0,0\n", dir.path);
  CHECK(r.status != 0);
  CHECK(r.out.empty());  // nothing half-written on stdout
  CHECK_THAT(r.err, Catch::Contains("row 2") && Catch::Contains("z_m") && Catch::Contains("oops") &&
                      Catch::Contains(":3"));
  const Run m = run("platform fk", "leg1_length_m\n1.5\n", dir.path);
  CHECK(m.status != 0);
  CHECK_THAT(m.err, Catch::Contains("leg2_length_m"));
}

TEST_CASE("cli: a bad platform file is refused with its line", "[cli]") {
  test::TempDir dir;
  std::string text = test::read_file(test::config_dir() / "platforms" / "default.toml");
  text.replace(text.find("mass_kg = 900.0"), 15, "mass_kg = 0.0");
  test::write_file(dir.path / "p.toml", text);
  const Run r = run("platform ik --platform '" + (dir.path / "p.toml").string() + "'", "x_m\n", dir.path);
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("p.toml:") && Catch::Contains("mass_kg"));
}

TEST_CASE("cli: platform workspace writes slices and figures", "[cli]") {
  test::TempDir dir;
  const Run r = run("platform workspace --out '" + (dir.path / "ws").string() + "'", "", dir.path);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Catch::Contains("excursions") && Catch::Contains("leg_length_max"));
  const auto slice = table(test::read_file(dir.path / "ws" / "slice_xz_y0.csv"));
  CHECK(slice.rows() > 100);
  for (const char* png : {"workspace_xy.png", "workspace_vertical.png", "workspace_rotation.png"}) {
    const std::string data = test::read_file(dir.path / "ws" / png);
    REQUIRE(data.size() > 1000);
    CHECK(data.substr(1, 3) == "PNG");
  }
}

TEST_CASE("cli: platform ik | fk on 300 random poses across the whole workspace, every row alone", "[cli]") {
  // Rows of a CSV are unrelated poses: each must come back right on its own, never a
  // converged pose on another assembly branch.
  test::TempDir dir;
  std::mt19937_64 rng(20261213);
  std::ostringstream poses;
  poses << "x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad\n";
  poses.precision(17);
  std::vector<Vector6> q;
  for (int k = 0; k < 300; ++k) {
    q.push_back(test::random_workspace_pose(test::default_platform(), rng).xyzrpy());
    for (int i = 0; i < 6; ++i) poses << q.back()(i) << (i < 5 ? "," : "\n");
  }
  const Run ik = run("platform ik", poses.str(), dir.path);
  REQUIRE(ik.status == 0);
  const Run fk = run("platform fk", ik.out, dir.path);
  REQUIRE(fk.status == 0);
  const auto f = table(fk.out);
  REQUIRE(f.rows() == 300);
  int wrong = 0;
  for (std::size_t r = 0; r < 300; ++r) {
    double e = 0.0;
    for (int i = 0; i < 6; ++i) e = std::max(e, std::abs(f.number(r, f.require(kPose[i])) - q[r](i)));
    INFO("row " << r + 1 << ": " << f.cell(r, f.require("status")) << ", max error " << e);
    CHECK(f.cell(r, f.require("status")) == "converged");
    CHECK(f.number(r, f.require("in_workspace")) == 1.0);
    if (!(e < 1e-9)) ++wrong;
  }
  CHECK(wrong == 0);
}

TEST_CASE("cli: fk and id flag poses outside the workspace, ik refuses an absurd pose", "[cli]") {
  test::TempDir dir;
  // All legs at 1.0 m, below the 1.30 m minimum: a pose exists, but not on this platform.
  const Run fk = run("platform fk", "leg1_length_m,leg2_length_m,leg3_length_m,leg4_length_m,leg5_length_m,leg6_length_m\n"
                     "1,1,1,1,1,1\n", dir.path);
  REQUIRE(fk.status == 0);
  const auto f = table(fk.out);
  CHECK(f.number(0, f.require("in_workspace")) == 0.0);
  CHECK_THAT(std::string(f.cell(0, f.require("limiting"))), Catch::StartsWith("leg_length_min"));
  CHECK_THAT(fk.err, Catch::Contains("outside the workspace"));
  const std::string id_in =
      "x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad,xdot_mps,ydot_mps,zdot_mps,wx_radps,wy_radps,wz_radps,"
      "xddot_mps2,yddot_mps2,zddot_mps2,wxdot_radps2,wydot_radps2,wzdot_radps2\n"
      "0,0,0.5,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0\n";
  const Run id = run("platform id", id_in, dir.path);
  REQUIRE(id.status == 0);
  CHECK(table(id.out).number(0, table(id.out).require("in_workspace")) == 0.0);
  const Run ik = run("platform ik", "x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad\n0,0,0,0,0,0\n0,0,1e308,0,0,0\n", dir.path);
  CHECK(ik.status == 2);
  CHECK(ik.out.empty());
  CHECK_THAT(ik.err,
             Catch::Contains("row 2") && Catch::Contains("z_m") && Catch::Contains("1e+308") && Catch::Contains("10 m"));
}

TEST_CASE("cli: --version prints the version and the git revision and exits 0", "[cli][version]") {
  test::TempDir dir;
  const Run r = run("--version", "", dir.path);
  REQUIRE(r.status == 0);
  CHECK(r.out == std::string("motioncue ") + motioncue::version() + " (git " + motioncue::git_revision() + ")\n");
  CHECK(std::string(motioncue::version()) == MOTIONCUE_VERSION_STRING);
}

// Excel's "CSV UTF-8" export of a pose table: byte-order mark, CRLF, quoted header names.
TEST_CASE("cli: platform ik reads a spreadsheet's CSV (BOM, CRLF, quoted names)", "[cli][csv]") {
  test::TempDir dir;
  const std::string plain = "x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad\n0.1,-0.05,0.03,0.02,-0.1,0.1\n";
  const std::string excel =
      "\xEF\xBB\xBF\"x_m\",\"y_m\",\"z_m\",\"roll_rad\",\"pitch_rad\",\"yaw_rad\"\r\n0.1,-0.05,0.03,0.02,-0.1,\"0.1\"\r\n";
  const Run a = run("platform ik", plain, dir.path);
  const Run b = run("platform ik", excel, dir.path);
  INFO(b.err);
  REQUIRE(a.status == 0);
  REQUIRE(b.status == 0);
  CHECK(b.out == a.out);
}
