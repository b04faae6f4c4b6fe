// motioncuectl: the operator's command line for motioncued. One command per call: it reads
// the daemon's configuration (URL, channels, key), sends an engine_command_t with a fresh
// command_id and waits until the daemon's status acknowledges that id. docs/daemon.md.
//   exit 0: accepted (status: printed); 1: rejected (why); 2: bad command line or
//   configuration; 3: no acknowledgement in time (is the daemon running?).
#include <lcm/lcm.h>
#include <sys/random.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "motioncue/config/engine_config.hpp"
#include "motioncue/daemon/daemon_config.hpp"
#include "motioncue/daemon/message_auth.hpp"
#include "motioncue/engine_command_t.hpp"
#include "motioncue/param_error.hpp"
#include "motioncue/platform_status_t.hpp"
#include "motioncue/version.hpp"

namespace {

using motioncue::engine_command_t;
using motioncue::platform_status_t;

std::int64_t random_id() {
  std::int64_t v = 0;
  while (v == 0)
    if (getrandom(&v, sizeof v, 0) != sizeof v) v = std::chrono::steady_clock::now().time_since_epoch().count();
  return v;
}

const char* state_name(int s) {
  static const char* names[] = {"PARKED", "ENGAGING", "ENGAGED", "PARKING", "FAULT", "STARTING"};
  return s >= 0 && s <= 5 ? names[s] : "?";
}

std::string faults(int f) {
  std::string s;
  const std::pair<int, const char*> names[] = {{1, "input_timeout"}, {2, "deadline_misses"}, {4, "engine"}, {8, "plant"}, {16, "input_invalid"}};
  for (const auto& [bit, name] : names)
    if (f & bit) s += (s.empty() ? "" : ",") + std::string(name);
  return s.empty() ? "none" : s;
}

const char* result_text(int r) {
  switch (r) {
    case platform_status_t::ACCEPTED: return "accepted";
    case platform_status_t::REJECTED_STATE: return "rejected: not valid in the daemon's state";
    case platform_status_t::REJECTED_UNKNOWN: return "rejected: unknown command";
    case platform_status_t::REJECTED_AUTH: return "rejected: authentication failed (wrong key, or this host's clock too far from the daemon's)";
    case platform_status_t::REJECTED_SOURCE: return "rejected: this host's address is not in [daemon] allowed_senders";
  }
  return "unknown result";
}

std::string version(const platform_status_t& s) {
  std::string v;
  for (std::int8_t c : s.software_version) {
    if (c == 0) break;
    v += char(c);
  }
  return v;
}

void print_status(const platform_status_t& s) {
  std::printf("state %s, faults %s, cue gain %.2f, input age %.3f s, engaged source %lld\n", state_name(s.state),
              faults(s.faults).c_str(), s.cue_gain, s.input_age_s, (long long)s.engaged_source_id);
  std::printf("inputs: %lld accepted, %lld rejected, %lld out of order, %lld foreign, %lld unauthenticated, %lld session restarts\n",
              (long long)s.inputs_accepted, (long long)s.inputs_rejected, (long long)s.inputs_out_of_order,
              (long long)s.inputs_foreign, (long long)s.inputs_unauthenticated, (long long)s.session_restarts);
  std::printf("datagrams: %lld, fragments dropped %lld, non-LCM %lld, senders refused %lld; commands %lld received, %lld rejected\n",
              (long long)s.datagrams_received, (long long)s.lcm_fragments_dropped, (long long)s.non_lcm_datagrams,
              (long long)s.sender_not_allowed, (long long)s.commands_received, (long long)s.commands_rejected);
  std::printf("loop: %lld deadlines missed, wake-up p99 %.0f us; authentication %s; motioncued %s\n",
              (long long)s.deadline_misses, s.wake_latency_p99_us, s.auth_required ? "on" : "off", version(s).c_str());
}

struct Waiter {
  std::int64_t want_id = 0;
  bool any = false, acked = false;
  platform_status_t last{};
};

void on_status(const lcm_recv_buf_t* r, const char*, void* user) {
  auto* w = static_cast<Waiter*>(user);
  platform_status_t m{};
  if (m.decode(r->data, 0, int(r->data_size)) != int(r->data_size)) return;
  w->last = m;
  w->any = true;
  if (w->want_id != 0 && m.last_command_id == w->want_id) w->acked = true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"motioncuectl: engage, park or reset motioncued, or show its status; waits for the acknowledgement"};
  app.set_version_flag("--version", std::string("motioncuectl ") + motioncue::version() + " (git " + motioncue::git_revision() + ")",
                       "Print the version and the git revision, then exit");
  std::string config, url, what;
  double timeout = 3.0;
  app.add_option("command", what, "engage, park, reset or status")->required()->check(CLI::IsMember({"engage", "park", "reset", "status"}));
  app.add_option("--config", config, "The daemon's configuration (default: the shipped motioncue.toml)");
  app.add_option("--lcm-url", url, "LCM URL (default: [daemon] lcm_url)");
  app.add_option("--timeout", timeout, "Seconds to wait for the acknowledgement")->check(CLI::PositiveNumber);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  motioncue::DaemonParams dp;
  try {
    const std::string path = config.empty() ? motioncue::default_engine_config_path().string() : config;
    dp = motioncue::load_daemon_config(path).daemon;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "motioncuectl: error: %s\n", e.what());
    return 2;
  }
  if (!url.empty()) dp.lcm_url = url;
  lcm_t* lcm = lcm_create(dp.lcm_url.c_str());
  if (!lcm) {
    std::fprintf(stderr, "motioncuectl: error: cannot open LCM at \"%s\"\n", dp.lcm_url.c_str());
    return 2;
  }
  Waiter w;
  lcm_subscribe(lcm, dp.status_channel.c_str(), &on_status, &w);
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };

  if (what == "status") {
    while (!w.any && elapsed() < timeout) lcm_handle_timeout(lcm, 50);
    lcm_destroy(lcm);
    if (!w.any) {
      std::fprintf(stderr, "motioncuectl: no status from motioncued within %.1f s on %s, channel %s: is it running?\n", timeout,
                   dp.lcm_url.c_str(), dp.status_channel.c_str());
      return 3;
    }
    print_status(w.last);
    return 0;
  }

  engine_command_t c{};
  c.command = what == "engage" ? int(engine_command_t::ENGAGE) : what == "park" ? int(engine_command_t::PARK) : int(engine_command_t::RESET);
  c.command_id = random_id();
  c.session_id = random_id();
  c.seq = 0;
  w.want_id = c.command_id;
  motioncue::MessageAuth auth(dp.auth_key);
  std::vector<std::uint8_t> buf(std::size_t(c.getEncodedSize()));
  double last_send = -1.0;
  // Sent again (the same command_id: the daemon executes it once) until acknowledged.
  while (!w.acked && elapsed() < timeout) {
    if (last_send < 0.0 || elapsed() - last_send > 0.25) {
      c.utime = std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
      c.encode(buf.data(), 0, int(buf.size()));
      auth.sign(dp.command_channel.c_str(), buf.data(), buf.size());
      lcm_publish(lcm, dp.command_channel.c_str(), buf.data(), unsigned(buf.size()));
      last_send = elapsed();
      ++c.seq;
    }
    lcm_handle_timeout(lcm, 20);
  }
  lcm_destroy(lcm);
  const std::string upper = what == "engage" ? "ENGAGE" : what == "park" ? "PARK" : "RESET";
  if (!w.acked) {
    std::fprintf(stderr,
                 "motioncuectl: %s: no acknowledgement from motioncued within %.1f s on %s (command %s, status %s)%s\n",
                 upper.c_str(), timeout, dp.lcm_url.c_str(), dp.command_channel.c_str(), dp.status_channel.c_str(),
                 w.any ? "; the daemon is running but did not take the command (see its log)" : ": is it running?");
    return 3;
  }
  const platform_status_t& s = w.last;
  if (s.last_command_result == platform_status_t::ACCEPTED) {
    std::printf("%s accepted: state %s\n", upper.c_str(), state_name(s.state));
    return 0;
  }
  std::fprintf(stderr, "motioncuectl: %s %s (state %s, faults %s)\n", upper.c_str(), result_text(s.last_command_result),
               state_name(s.state), faults(s.faults).c_str());
  return 1;
}
