// libFuzzer harness of the daemon's receive path, without its threads: LCM's UDP framing
// (parse_lcm_datagram) and the handler of every input channel -- decoding, HMAC-SHA256,
// sanity checks, the source/session/sequence gate, command repeats -- on a daemon built
// over memq:// with authentication on. The first input byte picks the channel and whether
// the harness signs the payload with the daemon's key (so that the fuzzer gets past the
// tag to the checks behind it); the rest is the payload.
#include "fuzz_support.hpp"

#include "daemon_impl.hpp"
#include "motioncue/daemon/daemon_config.hpp"
#include "motioncue/daemon/lcm_datagram.hpp"

using namespace motioncue;

namespace {
Daemon::Impl& daemon_impl() {
  static Daemon::Impl* d = [] {
    DaemonConfig c = load_daemon_config(std::filesystem::path(MOTIONCUE_SOURCE_CONFIG_DIR) / "motioncue.toml");
    c.engine.plant_enabled = false;
    c.daemon.lcm_url = "memq://";
    c.daemon.auth_key = std::string(32, '\x42');
    return new Daemon::Impl(c.engine, c.daemon);  // never destroyed: the process ends
  }();
  return *d;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1 || size > 4096) return -1;
  Daemon::Impl& d = daemon_impl();
  // The framing: a datagram as the socket would hand it over.
  const LcmDatagram g = parse_lcm_datagram(data + 1, size - 1);
  if (g.kind == DatagramKind::Short) {
    const std::size_t n = std::strlen(g.channel);
    if (n == 0 || n > kLcmMaxChannel || g.payload < data + 1 || g.payload + g.payload_size != data + size) std::abort();
  }
  const std::string* channels[] = {&d.dp.vehicle_channel, &d.dp.command_channel, &d.dp.feedback_channel,
                                   &d.dp.actuator_channel};
  const std::string& channel = *channels[data[0] & 3];
  std::vector<std::uint8_t> payload(data + 1, data + size);
  if (data[0] & 4) d.auth.sign(channel.c_str(), payload.data(), payload.size());
  d.dispatch(channel.c_str(), payload.data(), payload.size(), 0x7f000001u, (data[0] & 8) == 0);
  // Drain what the real-time and publisher threads would take, so the queues never fill.
  CommandMsg c;
  while (d.commands.pop(c)) {
  }
  LogEvent e;
  while (d.rx_logs.pop(e)) {
  }
  return 0;
}
