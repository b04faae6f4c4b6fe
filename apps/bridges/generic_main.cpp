// motioncue-bridge-generic: CSV or JSON lines (UDP or stdin) + a TOML mapping -> vehicle_state_t.
#include "bridge_cli.hpp"
#include "motioncue/bridges/generic_mapping.hpp"

int main(int argc, char** argv) {
  using namespace motioncue::bridges;
  const std::string name = "motioncue-bridge-generic";
  CLI::App app{"motioncue-bridge-generic: CSV or JSON lines, converted by a TOML mapping, to motioncued"};
  cli::CommonOptions o;
  cli::add_common(app, o, 4567, 4567);
  std::string mapping;
  bool from_stdin = false;
  app.add_option("--mapping", mapping, "The mapping file (config/bridges/*.toml)")->required();
  app.add_flag("--stdin", from_stdin, "Read lines from stdin instead of UDP");
  if (const int rc = cli::parse(app, argc, argv); rc >= 0) return rc;
  BridgeRunOptions ro;
  if (!cli::resolve(name, o, ro)) return 2;
  LineDecoder ld;
  try {
    GenericMapping m = load_generic_mapping(mapping);
    if (!m.gravity_set) m.gravity = ro.gravity;  // the daemon's: its conversion back is then exact
    ld = generic_line_decoder(std::move(m));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", name.c_str(), e.what());
    return 2;
  }
  ro.stdin_lines = from_stdin;
  ro.udp_lines = true;
  BridgeRunner runner(ro, ld);
  return cli::run(runner, name);
}
