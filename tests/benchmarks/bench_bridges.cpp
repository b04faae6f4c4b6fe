// The bridges' throughput and added latency (issue 18's goals: >= 10 000 packets/s per
// bridge on one core, added latency p99 < 0.2 ms). For each bridge: a sender thread paces
// datagrams at `rate` over UDP on 127.0.0.1 to the bridge's runner (its own thread, as the
// command runs it), which converts and publishes vehicle_state_t with LCM (udpm:// on lo,
// ttl=0; without a multicast route, encoded and signed but not sent). Printed, as MEDIAN lines for
// scripts/bench.sh: the rate reached, the runner thread's CPU time per packet (the one-core
// capacity is its inverse) and the latency from recv() returning to lcm_publish() returning
// (p50, p99). The kernel's wake-up of the runner is not part of that latency.
#include <arpa/inet.h>
#include <lcm/lcm.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "bridges/packet_writer.hpp"
#include "motioncue/bridges/beamng_motionsim.hpp"
#include "motioncue/bridges/bridge_runner.hpp"
#include "motioncue/bridges/generic_mapping.hpp"
#include "motioncue/bridges/lfs_outsim.hpp"

using namespace motioncue;
using namespace motioncue::bridges;

namespace {

struct Result {
  double seconds = 0, rate = 0, cpu_us_per_packet = 0, p50 = 0, p99 = 0;
  std::uint64_t sent = 0, published = 0, dropped = 0;
};

template <class Make>
Result run_one(BridgeRunner& runner, lcm_t* lcm, Make make, double rate, double seconds) {
  runner.open(lcm);
  std::thread rt([&] { runner.run(); });
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(std::uint16_t(runner.port()));
  inet_pton(AF_INET, "127.0.0.1", &to.sin_addr);
  const std::uint64_t n = std::uint64_t(rate * seconds);
  const auto t0 = std::chrono::steady_clock::now();
  Result r;
  for (std::uint64_t i = 0; i < n; ++i) {
    const auto when = t0 + std::chrono::nanoseconds(std::int64_t(1e9 * double(i) / rate));
    while (std::chrono::steady_clock::now() < when) {
    }
    const auto b = make(std::uint32_t(i));
    ::sendto(fd, b.data(), b.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
    ++r.sent;
  }
  // Let the runner drain what is queued.
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (runner.handled() < r.sent && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  runner.request_stop();
  rt.join();
  ::close(fd);
  r.published = runner.counters().published;
  r.dropped = runner.counters().dropped_total() + (r.sent - runner.handled());
  r.rate = double(r.published) / seconds;
  r.cpu_us_per_packet = 1e6 * runner.cpu_time_s() / double(std::max<std::uint64_t>(1, runner.handled()));
  r.p50 = runner.latency().percentile(0.5);
  r.p99 = runner.latency().percentile(0.99);
  return r;
}

void print(const char* name, const Result& r) {
  std::printf("bridge %-14s sent %llu, published %llu, lost or dropped %llu in %.2f s\n", name,
              (unsigned long long)r.sent, (unsigned long long)r.published, (unsigned long long)r.dropped, r.seconds);
  std::printf("MEDIAN bridge %-14s rate %.0f packets/s; CPU %.2f us/packet (one core: %.0f packets/s); latency p50 %.0f us, p99 %.0f us\n",
              name, r.rate, r.cpu_us_per_packet, 1e6 / r.cpu_us_per_packet, r.p50, r.p99);
}

}  // namespace

int main(int argc, char** argv) {
  const double rate = argc > 1 ? std::atof(argv[1]) : 20000.0;
  const double seconds = argc > 2 ? std::atof(argv[2]) : 3.0;
  const std::string url = "udpm://239.255.76.67:7699?ttl=0";
  lcm_t* lcm = lcm_create(url.c_str());
  const char* used = "udpm (lo, ttl=0)";
  if (!lcm) used = "none: no multicast route on this host (ip route add 224.0.0.0/4 dev lo), so encoded and signed but not sent";
  std::printf("bridges benchmark: %.0f packets/s for %.1f s per bridge, LCM %s\n", rate, seconds, used);
  const double g = 9.81;
  BridgeRunOptions o;
  o.quiet = true;
  o.gravity = g;
  o.channel = "MOTIONCUE_BENCH_VEHICLE_STATE";
  if (!lcm) {  // the runner's dry run: converted, encoded, signed; one line printed, to a scratch file
    o.dry_run = true;
    o.print_every = ~std::uint64_t(0);
    o.out = std::tmpfile();
  }
  {
    BridgeRunner r(o, [g](const std::uint8_t* d, std::size_t n, BridgeSample& s) {
      return decode_beamng_motionsim(d, n, g, BeamngOptions{}, s);
    });
    print("beamng", run_one(r, lcm, [](std::uint32_t i) {
      test::BeamngFields f;
      f.acc[0] = 0.001 * double(i % 1000);
      return test::beamng_packet(f);
    }, rate, seconds));
  }
  {
    const OutSimLayout l(0);
    BridgeRunner r(o, [&l, g](const std::uint8_t* d, std::size_t n, BridgeSample& s) { return l.decode(d, n, g, s); });
    print("lfs", run_one(r, lcm, [](std::uint32_t i) {
      test::OutSimMainFields f;
      f.heading = 0.001 * double(i % 1000);
      return test::outsim_pack(i, f);
    }, rate, seconds));
  }
  {
    const OutSimLayout l(0xff);
    BridgeRunner r(o, [&l, g](const std::uint8_t* d, std::size_t n, BridgeSample& s) { return l.decode(d, n, g, s); });
    print("lfs-pack2-ff", run_one(r, lcm, [](std::uint32_t i) { return test::outsim_pack2_ff(i, test::OutSimMainFields{}); },
                                  rate, seconds));
  }
  for (const char* which : {"imu_logger_csv", "vehicle_model_json"}) {
    BridgeRunOptions go = o;
    go.udp_lines = true;
    BridgeRunner r(go, generic_line_decoder(load_generic_mapping(std::string(MOTIONCUE_SOURCE_CONFIG_DIR) + "/bridges/" +
                                                                 which + ".toml")));
    const bool csv = std::string(which) == "imu_logger_csv";
    print(csv ? "generic-csv" : "generic-json", run_one(r, lcm, [csv](std::uint32_t i) {
      char b[256];
      const int n = csv ? std::snprintf(b, sizeof b, "%u,%.4f,0.0100,-1.0000,0.1,0.2,-3.5", i, 0.0001 * (i % 1000))
                        : std::snprintf(b, sizeof b,
                                        "{\"t_s\": %.3f, \"ax\": %.4f, \"ay\": 0.5, \"az\": 0.0, \"wx\": 0.0, \"wy\": 0.0, "
                                        "\"wz\": 0.1, \"roll\": 0.01, \"pitch\": -0.02, \"v\": 20.0}",
                                        0.001 * i, 0.001 * (i % 1000));
      if (i == 0 && csv) {
        const std::string h = "time_ms,acc_x_g,acc_y_g,acc_z_g,gyro_x_dps,gyro_y_dps,gyro_z_dps\n" + std::string(b, std::size_t(n));
        return std::vector<std::uint8_t>(h.begin(), h.end());
      }
      return std::vector<std::uint8_t>(b, b + n);
    }, rate, seconds));
  }
  if (lcm) lcm_destroy(lcm);
  return 0;
}
