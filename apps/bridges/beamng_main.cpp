// motioncue-bridge-beamng: BeamNG's MotionSim UDP output -> vehicle_state_t (docs/integrations.md).
#include "bridge_cli.hpp"
#include "motioncue/bridges/beamng_motionsim.hpp"

int main(int argc, char** argv) {
  using namespace motioncue::bridges;
  const std::string name = "motioncue-bridge-beamng";
  CLI::App app{"motioncue-bridge-beamng: BeamNG.drive's MotionSim UDP output (\"BNG1\", 88 bytes) to motioncued"};
  cli::CommonOptions o;
  cli::add_common(app, o, 4444, 4444);
  BeamngOptions bo;
  app.add_option("--roll-sign", bo.roll_sign, "1 or -1: multiplies rollPos, rollRate, rollAcc")->check(CLI::IsMember({-1.0, 1.0}));
  app.add_option("--pitch-sign", bo.pitch_sign, "1 or -1: multiplies pitchPos, pitchRate, pitchAcc")->check(CLI::IsMember({-1.0, 1.0}));
  app.add_option("--yaw-sign", bo.yaw_sign, "1 or -1: multiplies yawRate, yawAcc")->check(CLI::IsMember({-1.0, 1.0}));
  if (const int rc = cli::parse(app, argc, argv); rc >= 0) return rc;
  BridgeRunOptions ro;
  if (!cli::resolve(name, o, ro)) return 2;
  const double g = ro.gravity;
  BridgeRunner runner(ro, [g, bo](const std::uint8_t* d, std::size_t n, BridgeSample& s) {
    return decode_beamng_motionsim(d, n, g, bo, s);
  });
  return cli::run(runner, name);
}
