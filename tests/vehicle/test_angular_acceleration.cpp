// The angular acceleration of samples without one (vehicle/angular_acceleration.hpp).
#include <catch2/catch.hpp>

#include "motioncue/vehicle/angular_acceleration.hpp"

using namespace motioncue;

namespace {
VehicleState sample(double t, double wz) {
  VehicleState v;
  v.time = t;
  v.w_IV_V.z() = wz;
  v.has_angular_acceleration = false;
  return v;
}
}  // namespace

TEST_CASE("angular acceleration: the slope of the rate between distinct samples, held on repeats", "[vehicle]") {
  AngularAccelerationEstimate e;
  e.update(sample(0.00, 0.0));
  CHECK(e.update(sample(0.01, 0.02)).z() == Approx(2.0));
  CHECK(e.update(sample(0.01, 0.02)).z() == Approx(2.0));  // a repeat holds
  CHECK(e.update(sample(0.02, 0.02)).z() == Approx(0.0).margin(1e-12));
}

TEST_CASE("angular acceleration: a sender clock stepping back does not freeze the estimate", "[vehicle]") {
  AngularAccelerationEstimate e;
  e.update(sample(100.00, 0.0));
  CHECK(e.update(sample(100.01, 0.05)).z() == Approx(5.0));  // a steep slope before the step
  // The sender's clock steps back by 100 s; the rate is now constant: the true angular
  // acceleration is 0 and the estimate must get there (it froze at 5 rad/s² before the fix).
  double t = 0.0;
  for (int i = 0; i < 5; ++i, t += 0.01) e.update(sample(t, 0.05));
  CHECK(e.value().z() == Approx(0.0).margin(1e-12));
  // And it keeps following the rate afterwards.
  CHECK(e.update(sample(t, 0.06)).z() == Approx(1.0));
}
