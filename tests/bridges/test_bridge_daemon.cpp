// End to end: LFS OutSim and BeamNG MotionSim datagrams over real UDP on 127.0.0.1 -> the
// bridge (its runner, as the command runs it) -> motioncued in-process (memq://, the
// daemon harness: load-robust waits, no timed assertions) -> actuator commands. Sustained
// braking must pitch the platform nose-down (tilt coordination: the driver is pressed
// forward) and a sustained left turn roll it right side down (pressed to the right), and
// the legs must move as the platform's inverse kinematics says that attitude moves them.
#include <catch2/catch.hpp>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <thread>

#include "daemon/daemon_harness.hpp"
#include "motioncue/bridges/beamng_motionsim.hpp"
#include "motioncue/bridges/bridge_runner.hpp"
#include "motioncue/bridges/lfs_outsim.hpp"
#include "motioncue/kinematics/inverse_kinematics.hpp"
#include "motioncue/platform_model.hpp"
#include "packet_writer.hpp"

using namespace motioncue;
using namespace motioncue::bridges;
using test::DaemonHarness;
using St = platform_status_t;

namespace {

class UdpSender {
 public:
  explicit UdpSender(int port) : fd_(::socket(AF_INET, SOCK_DGRAM, 0)) {
    to_.sin_family = AF_INET;
    to_.sin_port = htons(std::uint16_t(port));
    inet_pton(AF_INET, "127.0.0.1", &to_.sin_addr);
  }
  ~UdpSender() { ::close(fd_); }
  void send(const std::vector<std::uint8_t>& b) {
    ::sendto(fd_, b.data(), b.size(), 0, reinterpret_cast<const sockaddr*>(&to_), sizeof to_);
  }

 private:
  int fd_;
  sockaddr_in to_{};
};

// The leg-length change a small attitude (roll, pitch) of the platform makes, by IK.
LegVector attitude_direction(const PlatformModel& model, double roll, double pitch) {
  Vector6 q = Vector6::Zero();
  q(3) = roll;
  q(4) = pitch;
  return leg_lengths(model, PlatformPose::from_xyzrpy(q)) - model.neutral_lengths();
}

struct Feed {
  std::atomic<bool> run{true};
  std::atomic<int> phase{0};  // 0 rest, 1 braking, 2 left turn
  std::thread t;
  template <class Make>
  void start(int port, Make make) {
    t = std::thread([this, port, make] {
      UdpSender s(port);
      const auto t0 = std::chrono::steady_clock::now();
      for (std::uint32_t i = 0; run; ++i) {
        s.send(make(phase.load(), i));
        std::this_thread::sleep_until(t0 + std::chrono::milliseconds(5 * (i + 1)));  // 200 Hz
      }
    });
  }
  ~Feed() {
    run = false;
    if (t.joinable()) t.join();
  }
};

void drive_and_check(DaemonHarness& h, BridgeRunner& runner, Feed& feed) {
  REQUIRE(h.wait_status([](const St& s) { return s.inputs_accepted > 20; }));
  h.command(int(engine_command_t::ENGAGE));
  REQUIRE(h.wait_status([](const St& s) { return s.state == int(St::ENGAGED) && s.cue_gain > 0.99; }, 8.0));
  const PlatformModel model(h.ec.platform);
  const LegVector L0 = model.neutral_lengths();
  // A command whose legs moved from neutral along `d` (cosine > 0.5, and by more than 1 mm).
  const auto along = [&L0](const LegVector& d) {
    return [&L0, d](const actuator_command_t& c) {
      LegVector L;
      for (int k = 0; k < 6; ++k) L[k] = c.length_m[k];
      return (L - L0).dot(d) > 0.5 * (L - L0).norm() * d.norm() && (L - L0).norm() > 1e-3;
    };
  };

  // Braking: the platform pitches nose down (+pitch), the legs as IK says.
  feed.phase = 1;
  REQUIRE(h.wait_status([](const St& s) { return s.attitude_cmd_rad[1] > 0.01; }, 5.0));
  REQUIRE(h.wait_command(along(attitude_direction(model, 0.0, 0.02)), 5.0));
  CHECK(h.last_status().attitude_cmd_rad[1] > 0.0);

  // A left turn: the platform rolls right side down (+roll), the legs as IK says.
  feed.phase = 2;
  REQUIRE(h.wait_status([](const St& s) { return s.attitude_cmd_rad[0] > 0.01; }, 5.0));
  REQUIRE(h.wait_command(along(attitude_direction(model, 0.02, 0.0)), 5.0));
  const St s = h.last_status();
  CHECK(s.attitude_cmd_rad[0] > 0.0);
  CHECK(s.inputs_rejected == 0);
  CHECK(runner.counters().dropped_total() == 0);
  h.command(int(engine_command_t::PARK));
  REQUIRE(h.wait_state(BaseState::Parked, 8.0));
  h.check_commands();
}

// The bridge's runner in its own thread, as the command runs it; stopped and joined on
// scope exit (also when a REQUIRE fails).
struct RunnerThread {
  BridgeRunner& runner;
  std::thread t;
  explicit RunnerThread(BridgeRunner& r) : runner(r), t([this] { runner.run(); }) {}
  ~RunnerThread() {
    runner.request_stop();
    t.join();
  }
};

// Harness (plant off), bridge publishing into the daemon's LCM, 200 Hz datagrams from `make`.
template <class Decoder, class Make>
void run_end_to_end(std::int64_t source_id, Decoder make_decoder, Make make) {
  test::HarnessOptions ho;
  ho.plant = false;
  DaemonHarness h(ho);
  BridgeRunOptions o;
  o.quiet = true;
  o.channel = h.dp.vehicle_channel;
  o.gravity = h.ec.platform.gravity;
  o.source_id = source_id;
  BridgeRunner runner(o, make_decoder(o.gravity));
  runner.open(h.daemon->lcm());
  RunnerThread rt(runner);
  Feed feed;
  feed.start(runner.port(), make);
  drive_and_check(h, runner, feed);
}

}  // namespace

TEST_CASE("end to end: LFS OutSim over UDP -> bridge -> daemon: braking pitches, a left turn rolls, legs by IK",
          "[bridge][e2e]") {
  static const OutSimLayout layout(0);
  run_end_to_end(
      4123,
      [](double g) {
        return PacketDecoder([g](const std::uint8_t* d, std::size_t n, BridgeSample& s) { return layout.decode(d, n, g, s); });
      },
      [](int phase, std::uint32_t i) {
        test::OutSimMainFields f;
        const double H = 0.6;  // not facing world +Y: the world-to-car rotation matters
        const double fx = -std::sin(H), fy = std::cos(H), lx = -std::cos(H), ly = -std::sin(H);
        f.heading = H;
        f.vel[0] = 20 * fx;
        f.vel[1] = 20 * fy;
        if (phase == 1) {
          f.accel[0] = -4.0 * fx;
          f.accel[1] = -4.0 * fy;
        } else if (phase == 2) {
          f.accel[0] = 4.0 * lx;
          f.accel[1] = 4.0 * ly;
          f.angvel[2] = 0.2;
        }
        return test::outsim_pack(10 * i, f);
      });
}

TEST_CASE("end to end: BeamNG MotionSim over UDP -> bridge -> daemon: braking pitches, a left turn rolls",
          "[bridge][e2e]") {
  run_end_to_end(
      4444,
      [](double g) {
        return PacketDecoder([g](const std::uint8_t* d, std::size_t n, BridgeSample& s) {
          return decode_beamng_motionsim(d, n, g, BeamngOptions{}, s);
        });
      },
      [](int phase, std::uint32_t) {
        test::BeamngFields f;
        f.vel[1] = -20.0;
        if (phase == 1) f.acc[1] = 4.0;  // toward the rear: braking
        if (phase == 2) {
          f.acc[0] = 4.0;  // toward the left
          f.yawRate = 0.2;
        }
        return test::beamng_packet(f);
      });
}
