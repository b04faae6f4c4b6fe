#pragma once
// What the three bridge commands share on their command line: the input, where to publish
// (from the daemon's configuration, as motioncuectl reads it), dry runs, limits. Exit codes:
// 0 stopped cleanly, 2 bad command line or configuration, 1 a runtime failure (socket, LCM).
#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>

#include "motioncue/bridges/bridge_runner.hpp"
#include "motioncue/config/engine_config.hpp"
#include "motioncue/daemon/daemon_config.hpp"
#include "motioncue/daemon/message_auth.hpp"

namespace motioncue::bridges::cli {

struct CommonOptions {
  std::string config, lcm_url, channel, auth_key_file, bind = "127.0.0.1";
  int port = 0;
  long long source_id = 0;
  bool dry_run = false, no_auth = false;
  unsigned long long print_every = 1, max_packets = 0;
};

inline void add_common(CLI::App& app, CommonOptions& o, int default_port, long long default_source) {
  o.port = default_port;
  o.source_id = default_source;
  app.add_option("--port", o.port, "UDP port to listen on")->check(CLI::Range(0, 65535))->capture_default_str();
  app.add_option("--bind", o.bind, "Address to listen on (0.0.0.0: every interface)")->capture_default_str();
  app.add_option("--config", o.config, "motioncued's configuration: LCM URL, vehicle channel, auth key (default: the shipped motioncue.toml)");
  app.add_option("--lcm-url", o.lcm_url, "LCM URL (default: [daemon] lcm_url)");
  app.add_option("--channel", o.channel, "Channel of vehicle_state_t (default: [daemon] vehicle_channel)");
  app.add_option("--source-id", o.source_id, "source_id of the published states")->capture_default_str();
  app.add_option("--auth-key-file", o.auth_key_file, "Sign with this key file (default: [daemon] auth_key_file)");
  app.add_flag("--dry-run", o.dry_run, "Print the converted samples (SI, vehicle axes) and publish nothing");
  app.add_option("--print-every", o.print_every, "With --dry-run: print every N-th sample")->check(CLI::PositiveNumber);
  app.add_option("--max-packets", o.max_packets, "Stop after this many packets or lines (0: run until SIGINT/SIGTERM)");
}

/// Parses the command line: -1 to go on, else the exit code (0 for --help, 2 for an error).
inline int parse(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  return -1;
}

/// Fills `ro` from the options and the daemon's configuration; returns false (message printed) on bad input.
inline bool resolve(const std::string& name, const CommonOptions& o, BridgeRunOptions& ro) {
  ro.name = name;
  ro.port = o.port;
  ro.bind_address = o.bind;
  ro.source_id = o.source_id;
  ro.dry_run = o.dry_run;
  ro.print_every = o.print_every;
  ro.max_packets = o.max_packets;
  try {
    const std::string path = o.config.empty() ? default_engine_config_path().string() : o.config;
    const DaemonConfig dc = load_daemon_config(path);
    ro.lcm_url = o.lcm_url.empty() ? dc.daemon.lcm_url : o.lcm_url;
    ro.channel = o.channel.empty() ? dc.daemon.vehicle_channel : o.channel;
    ro.gravity = dc.engine.platform.gravity;
    ro.limits.accel_mps2 = dc.daemon.max_accel;
    ro.limits.angular_rate_radps = dc.daemon.max_angular_rate;
    ro.limits.angular_accel_radps2 = dc.daemon.max_angular_accel;
    ro.limits.speed_mps = dc.daemon.max_speed;
    if (!o.auth_key_file.empty()) ro.auth_key = read_auth_key_file(o.auth_key_file);
    else ro.auth_key = dc.daemon.auth_key;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", name.c_str(), e.what());
    return false;
  }
  return true;
}

/// Opens and runs; maps failures to exit codes.
inline int run(BridgeRunner& runner, const std::string& name) {
  install_stop_signals();
  try {
    runner.open();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", name.c_str(), e.what());
    return 1;
  }
  return runner.run();
}

}  // namespace motioncue::bridges::cli
