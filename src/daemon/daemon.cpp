// The daemon's API: construction, the three threads started and joined (run()), and what
// they report.
#include "daemon_impl.hpp"

#include <chrono>
#include <thread>

namespace motioncue {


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
  d.log("engine tick %.3f ms, plant %s; LCM %s; channels in %s, %s; out %s, %s", d.ec.dt * 1e3,
        d.ec.plant_enabled ? "on (digital twin)" : "off", d.dp.lcm_url.c_str(), d.dp.vehicle_channel.c_str(),
        d.dp.command_channel.c_str(), d.dp.actuator_channel.c_str(), d.dp.status_channel.c_str());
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
  if (options.duration > 0.0) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(options.duration);
    while (!d.rt_done.load() && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    request_stop();
  }
  rt.join();
  publisher.join();
  d.stop_receiving.store(true, std::memory_order_release);
  receiver.join();
  return 0;
}

}  // namespace motioncue
