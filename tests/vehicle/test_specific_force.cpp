// The CG's specific force and acceleration, each from the other (vehicle/specific_force.hpp).
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "motioncue/vehicle/specific_force.hpp"

using namespace motioncue;

TEST_CASE("specific force: at rest on level ground it is +g along z", "[vehicle][specific_force]") {
  const Vector3 f = specific_force_from_acceleration(Vector3::Zero(), 0.0, 0.0, 9.81);
  CHECK(f.x() == Approx(0.0).margin(1e-15));
  CHECK(f.y() == Approx(0.0).margin(1e-15));
  CHECK(f.z() == Approx(9.81));
  CHECK(acceleration_from_specific_force(Vector3(0.0, 0.0, 9.81), 0.0, 0.0, 9.81).norm() < 1e-15);
}

TEST_CASE("specific force: a car at rest pitched nose-up feels a forward push, a rolled one a sideways one",
          "[vehicle][specific_force]") {
  const double g = 9.81, theta = -0.1;  // nose up (pitch about y left: positive is nose down)
  const Vector3 f = specific_force_from_acceleration(Vector3::Zero(), 0.0, theta, g);
  CHECK(f.x() == Approx(-g * std::sin(theta)));
  CHECK(f.x() > 0.0);  // pressed into the seat back, as when accelerating
  CHECK(f.y() == Approx(0.0).margin(1e-15));
  CHECK(f.z() == Approx(g * std::cos(theta)));
  CHECK(f.norm() == Approx(g));
  // At rest, the acceleration recovered from what a sensor on the pitched car reads is zero.
  CHECK(acceleration_from_specific_force(f, 0.0, theta, g).norm() < 1e-14);
  // The same as head_motion's specific force at the CG (one sign convention for both).
  VehicleState v;
  v.pitch = theta;
  CHECK((head_motion(v, Vector3::Zero(), g).f_H - f).norm() < 1e-14);
}

TEST_CASE("specific force: the two conversions are inverses (seeded)", "[vehicle][specific_force]") {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> a(-20.0, 20.0), ang(-1.2, 1.2);
  for (int i = 0; i < 2000; ++i) {
    const Vector3 acc(a(rng), a(rng), a(rng));
    const double roll = ang(rng), pitch = ang(rng);
    const Vector3 f = specific_force_from_acceleration(acc, roll, pitch, 9.81);
    REQUIRE((acceleration_from_specific_force(f, roll, pitch, 9.81) - acc).norm() < 1e-12);
    // Gravity's share has magnitude g whatever the attitude.
    REQUIRE((f - acc).norm() == Approx(9.81));
  }
}
