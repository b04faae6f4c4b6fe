// Recorded drives (load_vehicle_csv): specific force or acceleration, the same engine commands
// either way, time stamps checked by line, the warning on an IMU file given as acceleration.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <sstream>

#include "motioncue/config/engine_config.hpp"
#include "motioncue/config/scenario_config.hpp"
#include "motioncue/engine/engine.hpp"
#include "support/test_support.hpp"

using namespace motioncue;
namespace fs = std::filesystem;

namespace {
constexpr double kGravity = 9.81;

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

// A drive with attitude: acceleration, rate and attitude as smooth functions of time.
struct Sample {
  double t, ax, ay, az, wx, wy, wz, roll, pitch;
};
Sample at(double t) {
  return {t, 2.0 * std::sin(0.9 * t), 1.5 * std::sin(0.6 * t + 1.0), 0.4 * std::sin(2.1 * t), 0.05 * std::sin(1.3 * t),
          0.04 * std::cos(0.8 * t), 0.3 * std::sin(0.5 * t), 0.04 * std::sin(0.7 * t), -0.05 * std::cos(0.4 * t)};
}

// The same drive written both ways. The specific force written out by hand, independently of
// the library: f = a − g_V with g_V = R_IVᵀ (0, 0, −g) for z-y-x Euler angles (yaw 0):
// g_V = −g (−sin θ, sin φ cos θ, cos φ cos θ).
void write_both(const fs::path& acc, const fs::path& sf, double t_end, double step) {
  std::string a = "time_s,ax_mps2,ay_mps2,az_mps2,wx_radps,wy_radps,wz_radps,roll_rad,pitch_rad\n";
  std::string f = "time_s,fx_mps2,fy_mps2,fz_mps2,wx_radps,wy_radps,wz_radps,roll_rad,pitch_rad\n";
  for (double t = 0.0; t <= t_end + 1e-9; t += step) {
    const Sample s = at(t);
    const double fx = s.ax - kGravity * std::sin(s.pitch);
    const double fy = s.ay + kGravity * std::sin(s.roll) * std::cos(s.pitch);
    const double fz = s.az + kGravity * std::cos(s.roll) * std::cos(s.pitch);
    const std::string tail = "," + num(s.wx) + "," + num(s.wy) + "," + num(s.wz) + "," + num(s.roll) + "," + num(s.pitch) + "\n";
    a += num(t) + "," + num(s.ax) + "," + num(s.ay) + "," + num(s.az) + tail;
    f += num(t) + "," + num(fx) + "," + num(fy) + "," + num(fz) + tail;
  }
  test::write_file(acc, a);
  test::write_file(sf, f);
}

std::string error_of(const fs::path& file, double max_gap = 0.25) {
  try {
    load_vehicle_csv(file, 1e-3, VehicleCsvOptions{kGravity, max_gap, {}});
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("vehicle CSV: a drive given as specific force and as acceleration gives the same commands",
          "[config][vehicle_csv][slow]") {
  test::TempDir dir;
  write_both(dir.path / "acc.csv", dir.path / "sf.csv", 20.0, 0.01);
  const auto A = load_vehicle_csv(dir.path / "acc.csv", 1e-3, VehicleCsvOptions{kGravity, 0.25, {}});
  const auto F = load_vehicle_csv(dir.path / "sf.csv", 1e-3, VehicleCsvOptions{kGravity, 0.25, {}});
  REQUIRE(A.size() == F.size());
  REQUIRE(A.size() == 20000);
  double worst_a = 0.0;
  for (std::size_t i = 0; i < A.size(); ++i) worst_a = std::max(worst_a, (A[i].a_IVo_V - F[i].a_IVo_V).cwiseAbs().maxCoeff());
  CHECK(worst_a < 1e-12);
  // The engine with the shipped configuration, plant off (the commands are what a base gets).
  EngineConfig c = load_engine_config(test::config_dir() / "motioncue.toml");
  c.plant_enabled = false;
  Engine ea(c), ef(c);
  double worst = 0.0, moved = 0.0;
  const LegVector L0 = ea.output().legs_command.length;
  for (std::size_t i = 0; i < A.size(); ++i) {
    ea.step(A[i]);
    ef.step(F[i]);
    worst = std::max(worst, (ea.output().legs_command.length - ef.output().legs_command.length).cwiseAbs().maxCoeff());
    moved = std::max(moved, (ea.output().legs_command.length - L0).cwiseAbs().maxCoeff());
  }
  INFO("largest leg difference " << worst << " m; the legs moved up to " << moved << " m");
  CHECK(worst < 1e-9);
  CHECK(moved > 0.01);  // the comparison is of a real motion
}

TEST_CASE("vehicle CSV: exactly one of the two column sets", "[config][vehicle_csv]") {
  test::TempDir dir;
  const fs::path p = dir.path / "d.csv";
  test::write_file(p, "time_s,ax_mps2,ay_mps2,az_mps2,fx_mps2,fy_mps2,fz_mps2,wx_radps,wy_radps,wz_radps\n0,0,0,0,0,0,9.81,0,0,0\n0.01,0,0,0,0,0,9.81,0,0,0\n");
  std::string e = error_of(p);
  CHECK_THAT(e, Catch::Contains("ax_mps2") && Catch::Contains("fx_mps2") && Catch::Contains("exactly one") &&
                    Catch::Contains(p.string()) && Catch::Contains(":1"));
  test::write_file(p, "time_s,wx_radps,wy_radps,wz_radps\n0,0,0,0\n0.01,0,0,0\n");
  CHECK_THAT(error_of(p), Catch::Contains("fx_mps2, fy_mps2, fz_mps2") && Catch::Contains("ax_mps2"));
  test::write_file(p, "time_s,fx_mps2,fy_mps2,wx_radps,wy_radps,wz_radps\n0,0,0,0,0,0\n0.01,0,0,0,0,0\n");
  CHECK_THAT(error_of(p), Catch::Contains("fz_mps2"));
}

TEST_CASE("vehicle CSV: irregular time stamps interpolate, duplicates, steps back and long gaps name the line",
          "[config][vehicle_csv]") {
  test::TempDir dir;
  const fs::path p = dir.path / "d.csv";
  const std::string head = "time_s,fx_mps2,fy_mps2,fz_mps2,wx_radps,wy_radps,wz_radps\n";
  // Irregular intervals (8-100 ms) of a linear ramp f_x = t: interpolation is exact.
  std::string ok = head;
  double t = 0.0;
  for (int i = 0; i < 60; ++i) {
    ok += num(t) + "," + num(t) + ",0,9.81,0,0,0\n";
    t += (i % 7 == 3) ? 0.1 : 0.008 + 0.001 * (i % 5);
  }
  test::write_file(p, ok);
  const auto s = load_vehicle_csv(p, 1e-3, VehicleCsvOptions{kGravity, 0.25, {}});
  REQUIRE(!s.empty());
  for (const VehicleState& v : s) REQUIRE(v.a_IVo_V.x() == Approx(v.time).margin(1e-12));
  // Line 4 (the third data row) repeats line 3's time.
  test::write_file(p, head + "0,0,0,9.81,0,0,0\n0.01,0,0,9.81,0,0,0\n0.01,0,0,9.81,0,0,0\n0.02,0,0,9.81,0,0,0\n");
  CHECK_THAT(error_of(p), Catch::Contains(p.string() + ":4") && Catch::Contains("duplicate time stamp 0.01") &&
                              Catch::Contains("line 3"));
  test::write_file(p, head + "0,0,0,9.81,0,0,0\n0.02,0,0,9.81,0,0,0\n0.01,0,0,9.81,0,0,0\n");
  CHECK_THAT(error_of(p), Catch::Contains(p.string() + ":4") && Catch::Contains("backwards"));
  test::write_file(p, head + "0,0,0,9.81,0,0,0\n0.01,0,0,9.81,0,0,0\n0.51,0,0,9.81,0,0,0\n");
  CHECK_THAT(error_of(p), Catch::Contains(p.string() + ":4") && Catch::Contains("gap of 0.5 s") &&
                              Catch::Contains("max_sample_gap_s"));
  CHECK(error_of(p, 1.0).empty());  // a longer limit accepts it
}

TEST_CASE("vehicle CSV: an IMU's specific force given as acceleration gets a warning", "[config][vehicle_csv]") {
  test::TempDir dir;
  const fs::path imu = dir.path / "imu.csv", car = dir.path / "car.csv";
  std::string a = "time_s,ax_mps2,ay_mps2,az_mps2,wx_radps,wy_radps,wz_radps\n", b = a;
  for (int i = 0; i <= 500; ++i) {
    const double t = i * 0.01, vib = 0.5 * std::sin(2 * M_PI * 13.0 * t);
    a += num(t) + ",0.3," + num(0.1 * std::sin(t)) + "," + num(kGravity + vib) + ",0,0,0.01\n";
    b += num(t) + ",0.3," + num(0.1 * std::sin(t)) + "," + num(vib) + ",0,0,0.01\n";
  }
  test::write_file(imu, a);
  test::write_file(car, b);
  std::vector<std::string> w;
  load_vehicle_csv(imu, 1e-3, VehicleCsvOptions{kGravity, 0.25, {}}, &w);
  REQUIRE(w.size() == 1);
  CHECK_THAT(w[0], Catch::Contains(imu.string()) && Catch::Contains("specific force") && Catch::Contains("fx_mps2, fy_mps2, fz_mps2"));
  w.clear();
  load_vehicle_csv(car, 1e-3, VehicleCsvOptions{kGravity, 0.25, {}}, &w);
  CHECK(w.empty());
}
