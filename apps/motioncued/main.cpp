// motioncued: the engine at 1 kHz beside a driving simulator, over LCM, with the states of
// a motion base. docs/daemon.md.
#include <csignal>
#include <cstdio>
#include <thread>

#include <CLI/CLI.hpp>

#include "latency_test.hpp"
#include "motioncue/daemon/daemon.hpp"
#include "motioncue/daemon/daemon_config.hpp"
#include "motioncue/param_error.hpp"
#include "motioncue/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"motioncued: vehicle states in, actuator lengths and forces out over LCM, at 1 kHz"};
  std::string config, url, vehicle_ch, actuator_ch, status_ch, command_ch, feedback_ch, plant, startup, audit_log;
  double duration = 0.0, latency_test = 0.0;
  bool quiet = false, no_realtime = false;
  app.add_option("--config", config, "Engine configuration (default: the shipped motioncue.toml)");
  app.add_option("--lcm-url", url, "LCM provider URL (default: [daemon] lcm_url)");
  app.add_option("--vehicle-channel", vehicle_ch, "Channel of vehicle_state_t (default: [daemon] vehicle_channel)");
  app.add_option("--actuator-channel", actuator_ch, "Channel of actuator_command_t");
  app.add_option("--status-channel", status_ch, "Channel of platform_status_t");
  app.add_option("--command-channel", command_ch, "Channel of engine_command_t");
  app.add_option("--feedback-channel", feedback_ch, "Channel of actuator_feedback_t");
  app.add_option("--startup", startup, "Override [daemon] startup: feedback or park")->check(CLI::IsMember({"feedback", "park"}));
  app.add_option("--audit-log", audit_log, "Override [daemon] audit_log: append every command received to this file");
  app.add_option("--plant", plant, "Override [engine] plant: on or off")->check(CLI::IsMember({"on", "off"}));
  app.add_option("--duration", duration, "Stop (park and exit) after this many seconds; 0: run until a signal")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--latency-test", latency_test,
                 "Measure for this many seconds a bare 1 kHz loop and the daemon's loop side by side, print both")
      ->check(CLI::PositiveNumber);
  app.add_flag("--quiet", quiet, "No log lines");
  app.set_version_flag("--version", std::string("motioncued ") + motioncue::version() + " (git " + motioncue::git_revision() + ")",
                       "Print the version and the git revision, then exit");
  app.add_flag("--no-realtime", no_realtime, "Do not ask for SCHED_FIFO and mlockall");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every command-line error exits 2, like a bad configuration file.
    return app.exit(e) == 0 ? 0 : 2;
  }

  // Signals are taken by one thread with sigtimedwait; every other thread has them blocked.
  // SIGTERM, SIGINT, SIGHUP and SIGQUIT all park before the exit; more of them while it
  // parks change nothing (the park is never skipped). SIGKILL cannot be caught: a restart
  // then starts without a step ([daemon] startup).
  sigset_t sigs;
  sigemptyset(&sigs);
  for (int s : {SIGTERM, SIGINT, SIGHUP, SIGQUIT}) sigaddset(&sigs, s);
  pthread_sigmask(SIG_BLOCK, &sigs, nullptr);
  try {
    const std::string path = config.empty() ? motioncue::default_engine_config_path().string() : config;
    motioncue::DaemonConfig dc = motioncue::load_daemon_config(path);
    motioncue::EngineConfig& ec = dc.engine;
    motioncue::DaemonParams& dp = dc.daemon;
    if (plant == "on") ec.plant_enabled = true;
    if (plant == "off") ec.plant_enabled = false;
    if (!url.empty()) dp.lcm_url = url;
    if (!vehicle_ch.empty()) dp.vehicle_channel = vehicle_ch;
    if (!actuator_ch.empty()) dp.actuator_channel = actuator_ch;
    if (!status_ch.empty()) dp.status_channel = status_ch;
    if (!command_ch.empty()) dp.command_channel = command_ch;
    if (!feedback_ch.empty()) dp.feedback_channel = feedback_ch;
    if (startup == "feedback") dp.startup = motioncue::Startup::Feedback;
    if (startup == "park") dp.startup = motioncue::Startup::Park;
    if (!audit_log.empty()) dp.audit_log = audit_log;
    if (auto e = motioncue::DaemonParams::validate(dp, ec))
      throw motioncue::ConfigError("command line", 0, e->field, e->message);
    if (latency_test > 0.0) return motioncue::app::run_latency_test(ec, dp, latency_test, !no_realtime);

    motioncue::Daemon daemon(ec, dp);
    std::atomic<bool> finished{false};
    std::thread signals([&] {
      const timespec poll{0, 50 * 1000 * 1000};
      int taken = 0;
      while (!finished.load()) {
        const int s = sigtimedwait(&sigs, nullptr, &poll);
        if (s > 0) {
          if (!quiet)
            std::fprintf(stderr, taken++ == 0 ? "motioncued: SIG%s: parking, then exiting\n"
                                              : "motioncued: SIG%s: already parking; the park completes before the exit\n",
                         sigabbrev_np(s));
          daemon.request_stop();
        }
      }
    });
    motioncue::DaemonRunOptions opt;
    opt.duration = duration;
    opt.quiet = quiet;
    opt.realtime = !no_realtime;
    const int rc = daemon.run(opt);
    finished.store(true);
    signals.join();
    return rc;
  } catch (const motioncue::ConfigError& e) {
    std::fprintf(stderr, "motioncued: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "motioncued: error: %s\n", e.what());
    return 1;
  }
}
