// Writes the binary seeds of the LCM-log and daemon-decode harnesses (committed under
// tests/fuzz/corpus/; regenerate with `build/sanitize/bin/fuzz_make_seeds tests/fuzz/corpus`
// after a change of the message types): a short log of the daemon's traffic as lcm-logger
// writes it, and one datagram payload per input channel.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "motioncue/actuator_command_t.hpp"
#include "motioncue/actuator_feedback_t.hpp"
#include "motioncue/daemon/daemon_params.hpp"
#include "motioncue/engine_command_t.hpp"
#include "motioncue/vehicle_state_t.hpp"
#include "support/lcm_log_bytes.hpp"

using namespace motioncue;
namespace fs = std::filesystem;

namespace {
template <class Msg>
std::string encoded(const Msg& m) {
  std::string b(std::size_t(m.getEncodedSize()), '\0');
  m.encode(b.data(), 0, int(b.size()));
  return b;
}
void write(const fs::path& f, const std::string& bytes) {
  fs::create_directories(f.parent_path());
  std::ofstream(f, std::ios::binary) << bytes;
  std::printf("%s (%zu bytes)\n", f.c_str(), bytes.size());
}
vehicle_state_t vehicle(std::int64_t seq) {
  vehicle_state_t v{};
  v.seq = seq;
  v.utime = 1000 * seq;
  v.source_id = 1;
  v.session_id = 7;
  v.accel_kind = vehicle_state_t::ACCELERATION;
  v.accel_mps2[0] = 0.5;
  v.angular_velocity_radps[2] = 0.1;
  v.speed_mps = 10.0;
  return v;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_make_seeds CORPUS_DIR (tests/fuzz/corpus)\n");
    return 2;
  }
  const fs::path dir = argv[1];
  const DaemonParams dp;
  std::string log;
  long n = 0;
  actuator_feedback_t fb{};
  fb.valid = actuator_feedback_t::LENGTH_VALID;
  for (int i = 0; i < 6; ++i) fb.length_m[i] = 1.2;
  log += test::lcm_log_event(n++, dp.feedback_channel, encoded(fb));
  for (int k = 0; k < 4; ++k) {
    log += test::lcm_log_event(n++, dp.vehicle_channel, encoded(vehicle(k)));
    actuator_command_t c{};
    c.tick = k;
    c.input_seq = k;
    c.state = 3;  // PARKING
    for (int i = 0; i < 6; ++i) c.length_m[i] = 1.2;
    log += test::lcm_log_event(n++, dp.actuator_channel, encoded(c));
  }
  log += test::lcm_log_event(n++, "SOMEONE_ELSE", "other traffic");
  write(dir / "lcm_log" / "daemon_traffic.lcm", log);
  // daemon decode: selector byte (channel | 4 = signed by the harness), then the payload.
  engine_command_t cmd{};
  cmd.command = engine_command_t::ENGAGE;
  cmd.command_id = 5;
  cmd.utime = 1700000000000000;
  write(dir / "daemon_decode" / "vehicle_signed", std::string(1, char(0 | 4)) + encoded(vehicle(1)));
  write(dir / "daemon_decode" / "command_signed", std::string(1, char(1 | 4)) + encoded(cmd));
  write(dir / "daemon_decode" / "feedback", std::string(1, char(2)) + encoded(fb));
  write(dir / "daemon_decode" / "datagram", std::string(1, char(3)) + std::string("LC02\0\0\0\1MOTIONCUE_VEHICLE_STATE\0", 32) +
                                                encoded(vehicle(2)));
  return 0;
}
