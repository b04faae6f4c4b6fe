// Loads the installed default platform and checks an IK/FK round trip.
#include <cstdio>

#include <motioncue/config/platform_config.hpp>
#include <motioncue/kinematics/forward_kinematics.hpp>

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  const motioncue::PlatformModel m = motioncue::load_platform(argv[1]);
  motioncue::PlatformPose p;
  p.p_NoPo_B.x() = 0.05;
  motioncue::PlatformPose q;
  const auto r = motioncue::forward_kinematics(m, motioncue::leg_lengths(m, p), {}, q);
  std::printf("consumer: fk %s, x = %.6f m\n", motioncue::to_string(r.status), q.p_NoPo_B.x());
  return r.ok() && std::abs(q.p_NoPo_B.x() - 0.05) < 1e-9 ? 0 : 1;
}
