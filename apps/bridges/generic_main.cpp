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
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  BridgeRunOptions ro;
  if (!cli::resolve(name, o, ro)) return 2;
  std::shared_ptr<GenericDecoder> dec;
  try {
    GenericMapping m = load_generic_mapping(mapping);
    if (!m.gravity_set) m.gravity = ro.gravity;  // the daemon's: its conversion back is then exact
    dec = std::make_shared<GenericDecoder>(std::move(m));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", name.c_str(), e.what());
    return 2;
  }
  ro.stdin_lines = from_stdin;
  ro.udp_lines = true;
  LineDecoder ld;
  ld.decode = [dec](std::string_view line, BridgeSample& s) { return dec->decode(line, s); };
  ld.header_taken = [dec] { return dec->header_taken(); };
  ld.skipped = [dec] { return dec->skipped(); };
  BridgeRunner runner(ro, ld);
  return cli::run(runner, name);
}
