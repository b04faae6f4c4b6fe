#include "latency_test.hpp"

#include <lcm/lcm.h>
#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <thread>
#include <vector>

#include "motioncue/daemon/daemon.hpp"
#include "motioncue/engine_command_t.hpp"
#include "motioncue/vehicle_state_t.hpp"

namespace motioncue::app {

namespace {

void print_row(const char* name, const LatencyHistogram& h, long late) {
  std::printf("  %-22s %8.0f %8.0f %8.0f %8.0f %9.0f %10ld   %.4f %%\n", name, h.percentile(0.5), h.percentile(0.9),
              h.percentile(0.99), h.percentile(0.999), h.max(), late, h.count() ? 100.0 * double(late) / double(h.count()) : 0.0);
}

template <class Msg>
void publish(lcm_t* lcm, const char* channel, const Msg& msg) {
  std::vector<std::uint8_t> buf(std::size_t(msg.getEncodedSize()));
  msg.encode(buf.data(), 0, int(buf.size()));
  lcm_publish(lcm, channel, buf.data(), unsigned(buf.size()));
}

}  // namespace

int run_latency_test(const EngineParams& engine, DaemonParams params, double seconds, bool realtime) {
  params.lcm_url = "memq://";  // no network: the loop, not the transport, is measured here
  params.startup = Startup::Park;  // no base here: the first ENGAGE starts from the park position
  Daemon daemon(engine, params);
  std::atomic<bool> stop{false};

  // The bare loop: only clock_nanosleep on absolute deadlines, at the same priority.
  LatencyHistogram bare;
  long bare_late = 0;
  std::thread bare_thread([&] {
    if (realtime && params.realtime_priority > 0) {
      sched_param sp{};
      sp.sched_priority = params.realtime_priority;
      pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
    }
    const long period = std::lround(engine.dt * 1e9);
    timespec next;
    clock_gettime(CLOCK_MONOTONIC, &next);
    while (!stop.load(std::memory_order_relaxed)) {
      next.tv_nsec += period;
      while (next.tv_nsec >= 1000000000L) {
        next.tv_nsec -= 1000000000L;
        ++next.tv_sec;
      }
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
      timespec now;
      clock_gettime(CLOCK_MONOTONIC, &now);
      const double late_us = double(now.tv_sec - next.tv_sec) * 1e6 + double(now.tv_nsec - next.tv_nsec) * 1e-3;
      bare.record(late_us);
      if (late_us > engine.dt * 1e6) {  // woke after the next deadline: a missed tick
        bare_late += long(late_us / (engine.dt * 1e6));
        const long skip = long(late_us / (engine.dt * 1e6));
        for (long k = 0; k < skip; ++k) {
          next.tv_nsec += period;
          while (next.tv_nsec >= 1000000000L) {
            next.tv_nsec -= 1000000000L;
            ++next.tv_sec;
          }
        }
      }
    }
  });

  // A vehicle program: 100 Hz samples of a weaving, accelerating car, and ENGAGE.
  std::thread client([&] {
    lcm_t* lcm = daemon.lcm();
    vehicle_state_t v{};
    v.source_id = 42;
    v.session_id = 1;
    for (long i = 0; !stop.load(std::memory_order_relaxed); ++i) {
      const double t = 0.01 * double(i);
      v.utime = std::int64_t(t * 1e6);
      v.seq = i;
      v.accel_mps2[0] = 2.0 * std::sin(0.5 * t);
      v.accel_mps2[1] = 1.5 * std::sin(1.3 * t);
      v.angular_velocity_radps[2] = 0.1 * std::sin(1.3 * t);
      v.speed_mps = 20.0;
      publish(lcm, params.vehicle_channel.c_str(), v);
      if (i == 20) {
        engine_command_t c{};
        c.command = engine_command_t::ENGAGE;
        c.command_id = 1;
        publish(lcm, params.command_channel.c_str(), c);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  });

  std::printf("latency test: %.0f s, bare loop and daemon loop side by side, %.0f Hz, %s\n", seconds, 1.0 / engine.dt,
              realtime ? "SCHED_FIFO asked for" : "no real-time scheduling");
  DaemonRunOptions opt;
  opt.duration = seconds;
  opt.quiet = true;
  opt.realtime = realtime;
  daemon.run(opt);
  stop.store(true);
  bare_thread.join();
  client.join();
  const DaemonTiming t = daemon.timing();
  std::printf("  wake-up latency [us]     p50      p90      p99    p99.9       max  late ticks  (share)\n");
  print_row("bare loop", bare, bare_late);
  print_row("daemon loop", t.wake, long(t.deadline_misses));
  std::printf("  daemon compute [us]: p50 %.0f, p99 %.0f, max %.0f; sample receipt -> command handed over [us]: p50 %.0f, p99 %.0f\n",
              t.compute.percentile(0.5), t.compute.percentile(0.99), t.compute.max(), t.input_to_command.percentile(0.5),
              t.input_to_command.percentile(0.99));
  const double ratio_p99 = bare.percentile(0.99) > 0 ? t.wake.percentile(0.99) / bare.percentile(0.99) : 0.0;
  const double ratio_late = bare_late > 0 ? double(t.deadline_misses) / double(bare_late) : (t.deadline_misses ? 1e9 : 1.0);
  std::printf("  daemon / bare: p99 wake-up latency x%.2f, late ticks x%.2f (goal: both <= 1.25)\n", ratio_p99, ratio_late);
  return 0;
}

}  // namespace motioncue::app
