// The generated LCM types round-trip every field, at the optimisation level of the build.
// (LCM 1.3.1 encodes double arrays through type punning; without -fno-strict-aliasing GCC
// 12 at -O2 turns them into zeros — docs/lcm.md.)
#include <catch2/catch.hpp>

#include <limits>
#include <vector>

#include "motioncue/actuator_command_t.hpp"
#include "motioncue/vehicle_state_t.hpp"

using namespace motioncue;

TEST_CASE("lcm types: double arrays survive encode and decode", "[daemon][lcm]") {
  vehicle_state_t v{};
  v.seq = 12;
  v.accel_mps2[0] = 1.5;
  v.accel_mps2[1] = std::numeric_limits<double>::quiet_NaN();
  v.accel_mps2[2] = -7.25;
  v.angular_velocity_radps[2] = 0.125;
  std::vector<std::uint8_t> buf(std::size_t(v.getEncodedSize()));
  REQUIRE(v.encode(buf.data(), 0, int(buf.size())) == int(buf.size()));
  vehicle_state_t w{};
  REQUIRE(w.decode(buf.data(), 0, int(buf.size())) == int(buf.size()));
  CHECK(w.accel_mps2[0] == 1.5);
  CHECK(std::isnan(w.accel_mps2[1]));
  CHECK(w.accel_mps2[2] == -7.25);
  CHECK(w.angular_velocity_radps[2] == 0.125);
  actuator_command_t a{};
  for (int i = 0; i < 6; ++i) a.length_m[i] = 1.3 + 0.01 * i;
  std::vector<std::uint8_t> b2(std::size_t(a.getEncodedSize()));
  a.encode(b2.data(), 0, int(b2.size()));
  actuator_command_t c{};
  c.decode(b2.data(), 0, int(b2.size()));
  for (int i = 0; i < 6; ++i) CHECK(c.length_m[i] == 1.3 + 0.01 * i);
}

// ---- round 2's schema change: round 1's logs stay readable -----------------------------------
#include <lcm/eventlog.h>
#include <unistd.h>

#include <filesystem>

#include "motioncue/daemon/lcm_log.hpp"
#include "motioncue/engine_command_t.hpp"
#include "motioncue/platform_status_t.hpp"
#include "motioncue_v1/engine_command_t.hpp"
#include "motioncue_v1/platform_status_t.hpp"
#include "motioncue_v1/vehicle_state_t.hpp"

namespace {
// The fingerprints of round 1's types (lcm-gen's base hashes of the .lcm files as they were
// before the change, package motioncue): logs recorded then carry these.
constexpr std::uint64_t rotl1(std::uint64_t h) { return (h << 1) + ((h >> 63) & 1); }
constexpr std::uint64_t kV1VehicleState = rotl1(0xc9402ed796f507d9ULL), kV1EngineCommand = rotl1(0xea36cac516d8f564ULL),
                        kV1PlatformStatus = rotl1(0x031b4eef2256288cULL);
}  // namespace

TEST_CASE("lcm types: the kept round-1 types (package motioncue_v1) have round 1's fingerprints, today's differ", "[daemon][lcm]") {
  // LCM's fingerprint does not depend on the package name: motioncue_v1 decodes round-1 logs.
  CHECK(std::uint64_t(motioncue_v1::vehicle_state_t::getHash()) == kV1VehicleState);
  CHECK(std::uint64_t(motioncue_v1::engine_command_t::getHash()) == kV1EngineCommand);
  CHECK(std::uint64_t(motioncue_v1::platform_status_t::getHash()) == kV1PlatformStatus);
  CHECK(std::uint64_t(vehicle_state_t::getHash()) != kV1VehicleState);
  CHECK(std::uint64_t(engine_command_t::getHash()) != kV1EngineCommand);
  CHECK(std::uint64_t(platform_status_t::getHash()) != kV1PlatformStatus);
}

TEST_CASE("lcm log: a log written with round 1's types and one with today's are both read", "[daemon][lcm]") {
  const auto dir = std::filesystem::temp_directory_path();
  const DaemonParams dp;
  for (const bool v1 : {true, false}) {
    const std::string file = (dir / ("motioncue_v1_log_" + std::to_string(getpid()) + (v1 ? "a" : "b") + ".lcm")).string();
    lcm_eventlog_t* log = lcm_eventlog_create(file.c_str(), "w");
    REQUIRE(log);
    long n = 0;
    auto write = [&](const std::string& channel, std::vector<std::uint8_t> bytes) {
      lcm_eventlog_event_t e{};
      e.eventnum = n++;
      e.timestamp = 1000 * n;
      e.channellen = std::int32_t(channel.size());
      e.datalen = std::int32_t(bytes.size());
      e.channel = const_cast<char*>(channel.c_str());
      e.data = bytes.data();
      REQUIRE(lcm_eventlog_write_event(log, &e) == 0);
    };
    for (int i = 0; i < 10; ++i) {
      std::vector<std::uint8_t> b;
      if (v1) {
        motioncue_v1::vehicle_state_t m{};
        m.seq = 100 + i;
        m.utime = 10000 * i;
        m.accel_mps2[0] = 0.5 * i;
        m.angular_velocity_radps[2] = 0.01 * i;
        b.resize(std::size_t(m.getEncodedSize()));
        m.encode(b.data(), 0, int(b.size()));
      } else {
        vehicle_state_t m{};
        m.seq = 100 + i;
        m.utime = 10000 * i;
        m.accel_kind = vehicle_state_t::SPECIFIC_FORCE;  // a forward push of 0.5·i m/s², level
        m.specific_force_mps2[0] = 0.5 * i;
        m.specific_force_mps2[2] = 9.81;
        m.angular_velocity_radps[2] = 0.01 * i;
        b.resize(std::size_t(m.getEncodedSize()));
        m.encode(b.data(), 0, int(b.size()));
      }
      write(dp.vehicle_channel, b);
    }
    lcm_eventlog_destroy(log);
    const LcmLog read = read_lcm_log(file, dp, 9.81);
    std::filesystem::remove(file);
    INFO((v1 ? "round-1 log" : "round-2 log"));
    CHECK(read.decode_errors == 0);
    REQUIRE(read.samples.size() == 10);
    for (int i = 0; i < 10; ++i) {
      const VehicleState& v = read.samples.at(100 + i);
      CHECK(v.time == Approx(0.01 * i));
      CHECK(v.a_IVo_V.x() == Approx(0.5 * i).margin(1e-12));
      CHECK(v.a_IVo_V.z() == Approx(0.0).margin(1e-12));
      CHECK(v.w_IV_V.z() == Approx(0.01 * i));
    }
  }
}
