// motioncue::lcmtypes: the generated C++ messages. Double arrays round-trip only with the
// -fno-strict-aliasing the target carries (LCM 1.3.1's coretypes; docs/lcm.md): this is
// built at -O3 (Release).
#include <cstdio>
#include <vector>

#include <motioncue/vehicle_state_t.hpp>

int main() {
  motioncue::vehicle_state_t v{};
  v.accel_mps2[0] = 1.5;
  v.accel_mps2[1] = -0.25;
  v.accel_mps2[2] = 9.80665;
  v.angular_velocity_radps[2] = 0.125;
  std::vector<unsigned char> buf(std::size_t(v.getEncodedSize()));
  if (v.encode(buf.data(), 0, int(buf.size())) != int(buf.size())) return 1;
  motioncue::vehicle_state_t w{};
  if (w.decode(buf.data(), 0, int(buf.size())) != int(buf.size())) return 1;
  std::printf("consumer_lcmtypes: accel %g %g %g\n", w.accel_mps2[0], w.accel_mps2[1], w.accel_mps2[2]);
  return w.accel_mps2[0] == 1.5 && w.accel_mps2[1] == -0.25 && w.accel_mps2[2] == 9.80665 && w.angular_velocity_radps[2] == 0.125 ? 0 : 1;
}
