// The daemon's API: construction (transport, access control, audit log), the three threads
// started and joined (run()), and what they report.
#include "daemon_impl.hpp"

#include "motioncue/cueing/mpc_cueing.hpp"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <netinet/in.h>

#include <chrono>
#include <cstdio>
#include <thread>

#ifndef MOTIONCUE_VERSION
#define MOTIONCUE_VERSION "0.0.0"
#endif
#ifndef MOTIONCUE_GIT_DESCRIBE
#define MOTIONCUE_GIT_DESCRIBE "unknown"
#endif

namespace motioncue {

namespace daemon_detail {
std::string ipv4_text(std::uint32_t host_order) {
  if (host_order == 0) return "in-process";
  in_addr a{};
  a.s_addr = htonl(host_order);
  char b[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &a, b, sizeof b);
  return b;
}
}  // namespace daemon_detail

const char* Daemon::version() noexcept { return MOTIONCUE_VERSION " " MOTIONCUE_GIT_DESCRIBE; }

Daemon::Impl::Impl(const EngineParams& e, const DaemonParams& d)
    : ec(e),
      dp(d),
      auth(d.auth_key),
      core(e, d),
      sm(/*starting=*/true, /*engage_from_starting=*/d.startup == Startup::Park),
      cond(d.input_fade_after, d.input_fade_time, e.dt),
      gate(InputGateParams{d.seq_window, d.seq_relock_samples, 0.5 * d.input_fade_after, d.input_park_after,
                           d.allowed_source_ids}) {
  if (e.cueing == CueingAlgorithm::Mpc && e.cueing_execution == CueingExecution::Inline)
    throw ConfigError("", 0, "[cueing] execution",
                      "is \"inline\"; the daemon solves the MPC in a worker thread (an inline solve would run in "
                      "the 1 kHz loop): use \"thread\"");
  std::strncpy(version, Daemon::version(), sizeof version - 1);
  for (const std::string& a : d.allowed_senders) {
    if (a == "local") {
      // This host: the loopback network and every IPv4 address of its interfaces (LCM sends
      // multicast on lo from the host's primary address, not from 127.0.0.1).
      allowed_senders.push_back(*parse_ipv4_network("127.0.0.0/8"));
      ifaddrs* list = nullptr;
      if (getifaddrs(&list) == 0) {
        for (ifaddrs* i = list; i; i = i->ifa_next)
          if (i->ifa_addr && i->ifa_addr->sa_family == AF_INET)
            allowed_senders.push_back(
                Ipv4Network{ntohl(reinterpret_cast<const sockaddr_in*>(i->ifa_addr)->sin_addr.s_addr), ~std::uint32_t(0)});
        freeifaddrs(list);
      }
    } else if (auto n = parse_ipv4_network(a)) {
      allowed_senders.push_back(*n);
    }
  }
  const bool udpm = d.lcm_url.rfind("udpm://", 0) == 0;
  if (udpm) {
    const auto url = parse_udpm_url(d.lcm_url);
    if (!url) throw std::runtime_error("cannot read the LCM URL \"" + d.lcm_url + "\" (udpm://a.b.c.d:port?ttl=N, a multicast group)");
    udp = std::make_unique<UdpReceiver>(*url, d.interface, d.receive_buffer_bytes);
    group = url->group;
  }
  // LCM sends (the publisher thread). With udpm:// it never receives: nothing subscribes to
  // it and nothing handles it, so LCM opens no receive socket of its own (tested).
  lcm = lcm_create(d.lcm_url.c_str());
  if (!lcm) {
    std::string advice;
    if (udpm) advice = "; for multicast on this host only, the loopback needs a route: ip route add 224.0.0.0/4 dev lo";
    throw std::runtime_error("cannot open LCM at \"" + d.lcm_url + "\"" + advice);
  }
  if (!udpm) {
    for (const std::string* ch : {&d.vehicle_channel, &d.command_channel, &d.feedback_channel})
      lcm_subscribe(lcm, ch->c_str(), &Impl::on_lcm, this);
  }
  if (!d.audit_log.empty()) {
    audit_file = std::fopen(d.audit_log.c_str(), "a");
    if (!audit_file)
      throw std::runtime_error("cannot open the audit log \"" + d.audit_log + "\" for appending: " + std::strerror(errno));
  }
}

Daemon::Impl::~Impl() {
  if (lcm) lcm_destroy(lcm);
  if (audit_file) std::fclose(audit_file);
}

Daemon::Daemon(const EngineParams& engine, const DaemonParams& params) : impl_(std::make_unique<Impl>(engine, params)) {}
Daemon::~Daemon() = default;

void Daemon::request_stop() noexcept { impl_->stop.store(true, std::memory_order_release); }
BaseState Daemon::state() const noexcept { return BaseState(impl_->state_obs.load(std::memory_order_relaxed)); }
long Daemon::ticks() const noexcept { return impl_->ticks_obs.load(std::memory_order_relaxed); }
lcm_t* Daemon::lcm() const noexcept { return impl_->lcm; }
DaemonTiming Daemon::timing() const {
  DaemonTiming t;
  t.wake = impl_->wake;
  t.compute = impl_->compute;
  t.input_to_command = impl_->in2out;
  t.deadline_misses = impl_->deadline_misses;
  t.ticks = impl_->tick;
  return t;
}

int Daemon::run(const DaemonRunOptions& options) {
  Impl& d = *impl_;
  d.quiet = options.quiet;
  d.log_out = options.log ? options.log : stderr;
  d.publisher_stall = options.test_publisher_stall;
  d.log("motioncued %s; engine tick %.3f ms, plant %s; LCM %s; channels in %s, %s, %s; out %s, %s", d.version,
        d.ec.dt * 1e3, d.ec.plant_enabled ? "on (digital twin)" : "off", d.dp.lcm_url.c_str(),
        d.dp.vehicle_channel.c_str(), d.dp.command_channel.c_str(), d.dp.feedback_channel.c_str(),
        d.dp.actuator_channel.c_str(), d.dp.status_channel.c_str());
  if (d.udp)
    d.log("receiving on %s (group %s, own socket, receive buffer %d bytes), senders allowed: %zu network(s)%s",
          d.dp.interface.c_str(), d.dp.lcm_url.c_str(), d.udp->receive_buffer_bytes(), d.allowed_senders.size(),
          d.allowed_senders.empty() ? " (any)" : "");
  d.log("authentication %s; start-up \"%s\": %s", d.auth.enabled() ? "on (HMAC-SHA256)" : "off",
        d.dp.startup == Startup::Feedback ? "feedback" : "park",
        d.dp.startup == Startup::Feedback ? "no actuator command until the actual leg lengths arrive"
                                          : "no actuator command until the first ENGAGE (the base parks itself)");
  // Named threads: top -H and the allocation test can tell them apart.
  std::thread publisher([&] {
    pthread_setname_np(pthread_self(), "mc-publish");
    d.publish_loop();
  });
  std::thread receiver([&] {
    pthread_setname_np(pthread_self(), "mc-receive");
    d.receive_loop();
  });
  std::thread rt([&, realtime = options.realtime] {
    pthread_setname_np(pthread_self(), "mc-rt");
    d.realtime_loop(realtime);
  });
  // MPC cueing: its solves run here, never in the real-time thread; a plan requested at tick
  // k drives the ticks after k + delay (a plan later than that is late: the loop goes on
  // with the last one).
  std::thread mpc;
  if (d.core.engine().mpc()) {
    mpc = std::thread([&] {
      pthread_setname_np(pthread_self(), "mc-mpc");
      while (!d.rt_done.load(std::memory_order_acquire)) {
        if (!d.core.engine().solve_cueing()) std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
    });
  }
  if (options.duration > 0.0) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(options.duration);
    while (!d.rt_done.load() && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    request_stop();
  }
  rt.join();
  if (mpc.joinable()) mpc.join();
  publisher.join();
  d.stop_receiving.store(true, std::memory_order_release);
  receiver.join();
  if (const MpcCueing* m = d.core.engine().mpc()) {  // what a log replay needs to know (docs/daemon.md)
    const MpcStats s = m->stats();
    std::fprintf(stderr,
                 "motioncued: MPC: %ld solves, %ld late, %ld failed, %ld fallback ticks (solve p50 %.0f us, p99 %.0f us, "
                 "max %.0f us)\n",
                 s.solves, s.late, s.failed, s.fallback_ticks, s.solve_us_p50, s.solve_us_p99, s.solve_us_max);
  }
  return 0;
}

}  // namespace motioncue
