// motioncue::daemon: the daemon's runtime in a program of one's own, over memq:// (in
// process) for a fraction of a second; it starts, ticks and parks.
#include <cstdio>

#include <motioncue/daemon/daemon.hpp>
#include <motioncue/daemon/daemon_config.hpp>

int main(int argc, char** argv) {
  if (argc < 2) return 2;  // the installed motioncue.toml
  motioncue::DaemonConfig dc = motioncue::load_daemon_config(argv[1]);
  dc.daemon.lcm_url = "memq://";
  dc.engine.plant_enabled = false;
  motioncue::Daemon daemon(dc.engine, dc.daemon);
  motioncue::DaemonRunOptions o;
  o.duration = 0.3;
  o.realtime = false;
  o.quiet = true;
  const int rc = daemon.run(o);
  std::printf("consumer_daemon: %s, %ld ticks, exit %d\n", motioncue::Daemon::version(), daemon.ticks(), rc);
  return rc == 0 && daemon.ticks() > 0 ? 0 : 1;
}
