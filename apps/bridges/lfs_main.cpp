// motioncue-bridge-lfs: Live for Speed's OutSim UDP output -> vehicle_state_t (docs/integrations.md).
#include "bridge_cli.hpp"
#include "motioncue/bridges/lfs_outsim.hpp"

int main(int argc, char** argv) {
  using namespace motioncue::bridges;
  const std::string name = "motioncue-bridge-lfs";
  CLI::App app{"motioncue-bridge-lfs: Live for Speed's OutSim (OutSimPack 64/68 bytes, or OutSimPack2) to motioncued"};
  cli::CommonOptions o;
  cli::add_common(app, o, 4123, 4123);
  std::string opts = "0";
  app.add_option("--outsim-opts", opts, "LFS cfg.txt's \"OutSim Opts\" (hexadecimal, as there): 0 = OutSimPack; e.g. ff = OutSimPack2, 272 bytes")
      ->capture_default_str();
  if (const int rc = cli::parse(app, argc, argv); rc >= 0) return rc;
  unsigned long v = 0;
  try {
    std::size_t used = 0;
    v = std::stoul(opts, &used, 16);
    if (used != opts.size()) throw std::invalid_argument("x");
  } catch (const std::exception&) {
    std::fprintf(stderr, "%s: error: --outsim-opts \"%s\": not a hexadecimal number (cfg.txt's OutSim Opts, e.g. 0 or ff)\n",
                 name.c_str(), opts.c_str());
    return 2;
  }
  std::unique_ptr<OutSimLayout> layout;
  try {
    layout = std::make_unique<OutSimLayout>(unsigned(v));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: --outsim-opts: %s\n", name.c_str(), e.what());
    return 2;
  }
  BridgeRunOptions ro;
  if (!cli::resolve(name, o, ro)) return 2;
  const double g = ro.gravity;
  const OutSimLayout* l = layout.get();
  BridgeRunner runner(ro, [g, l](const std::uint8_t* d, std::size_t n, BridgeSample& s) { return l->decode(d, n, g, s); });
  return cli::run(runner, name);
}
