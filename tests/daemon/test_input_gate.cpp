// Which vehicle samples the daemon takes (input_gate.hpp): sessions, sequences, the pinned
// source, never a permanent lock-out; and LCM's framing as the own receive path reads it.
#include <catch2/catch.hpp>

#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "motioncue/daemon/input_gate.hpp"
#include "motioncue/daemon/lcm_datagram.hpp"

using namespace motioncue;
using R = GateResult;

namespace {
constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max(), kMin = std::numeric_limits<std::int64_t>::min();
InputGateParams params() {
  InputGateParams p;
  p.window = 1000;
  p.relock = 5;
  p.idle = 0.05;
  p.switch_after = 1.0;
  return p;
}
// An honest sender at 100 Hz from `t`, `n` samples, seq from `seq`; how many accepted.
int honest(InputGate& g, std::int64_t source, std::int64_t session, std::int64_t seq, int n, double& t,
           bool pinned = false) {
  int ok = 0;
  for (int i = 0; i < n; ++i, t += 0.01) ok += gate_accepts(g.admit(source, session, seq + i, t, pinned, source));
  return ok;
}
}  // namespace

TEST_CASE("input gate: an increasing seq is accepted, backwards and repeats are not", "[daemon][gate]") {
  InputGate g(params());
  double t = 0.0;
  CHECK(g.admit(7, 1, 0, t, false, 0) == R::NewSource);
  CHECK(g.admit(7, 1, 1, t += 0.01, false, 0) == R::Accepted);
  CHECK(g.admit(7, 1, 1, t += 0.001, false, 0) == R::OutOfOrder);  // repeat
  CHECK(g.admit(7, 1, 0, t += 0.001, false, 0) == R::OutOfOrder);  // backwards
  CHECK(g.admit(7, 1, 3, t += 0.01, false, 0) == R::Accepted);     // a gap is fine
  CHECK(g.admit(7, 1, 3 + 1001, t += 0.01, false, 0) == R::OutOfOrder);  // too far ahead
  CHECK(g.admit(7, 1, 4, t += 0.01, false, 0) == R::Accepted);
}

TEST_CASE("input gate: a sender restart is a new session, accepted at seq 0", "[daemon][gate]") {
  InputGate g(params());
  double t = 0.0;
  CHECK(honest(g, 7, 1, 0, 100, t) == 100);
  CHECK(g.admit(7, 2, 0, t += 0.01, false, 0) == R::Restart);
  CHECK(honest(g, 7, 2, 1, 100, t) == 100);
  CHECK(g.session() == 2);
}

TEST_CASE("input gate: extreme seqs never lock the input out, and the arithmetic does not overflow", "[daemon][gate]") {
  for (const std::int64_t spoof : {kMax, kMax - 1, kMin, kMin + 1, std::int64_t(0), std::int64_t(950)}) {
    INFO("spoofed seq " << spoof);
    InputGate g(params());
    double t = 0.0;
    REQUIRE(honest(g, 7, 1, 100, 50, t) == 50);
    g.admit(7, 1, spoof, t, false, 0);  // one packet with an extreme seq, same source and session
    // The honest sender goes on: within relock samples after the idle time it is taken again.
    const int ok = honest(g, 7, 1, 150, 200, t);
    CHECK(ok >= 200 - 5 - 5);
    CHECK(g.last_seq() == 349);
  }
  // Seqs at the very ends of the range, in order.
  InputGate g(params());
  double t = 0.0;
  CHECK(gate_accepts(g.admit(7, 1, kMin, t, false, 0)));
  CHECK(g.admit(7, 1, kMin + 1, t += 0.01, false, 0) == R::Accepted);
  CHECK(g.admit(7, 1, kMax, t += 0.01, false, 0) == R::OutOfOrder);  // far ahead: rejected, no overflow
  CHECK(g.admit(7, 2, kMax - 1, t += 0.01, false, 0) == R::Restart);
  CHECK(g.admit(7, 2, kMax, t += 0.01, false, 0) == R::Accepted);
  for (int i = 0; i < 20; ++i) CHECK_FALSE(gate_accepts(g.admit(7, 2, kMax, t += 0.01, false, 0)));  // repeats at the top
}

TEST_CASE("input gate: a burst of duplicates right after the samples does not re-lock", "[daemon][gate]") {
  InputGate g(params());
  double t = 0.0;
  for (int i = 0; i < 50; ++i) REQUIRE(gate_accepts(g.admit(7, 1, 1000 + i, t += 1e-5, false, 0)));
  int accepted = 0;
  for (int i = 0; i < 50; ++i) accepted += gate_accepts(g.admit(7, 1, 1000 + i, t += 1e-5, false, 0));
  CHECK(accepted == 0);
}

TEST_CASE("input gate: seeded random seqs from a spoofer never keep the honest sender out", "[daemon][gate]") {
  std::mt19937_64 rng(13);
  for (int trial = 0; trial < 200; ++trial) {
    InputGate g(params());
    double t = 0.0;
    std::int64_t seq = std::int64_t(rng() >> 1) - (std::int64_t(1) << 61);
    honest(g, 7, 1, seq, 10, t);
    seq += 10;
    for (int k = 0; k < 5; ++k) g.admit(7, 1, std::int64_t(rng()), t, false, 0);
    const int ok = honest(g, 7, 1, seq, 100, t);
    REQUIRE(ok >= 100 - 12);
  }
}

TEST_CASE("input gate: another source is foreign, and pinned it never takes over", "[daemon][gate]") {
  InputGate g(params());
  double t = 0.0;
  honest(g, 7, 1, 0, 10, t);
  CHECK(g.admit(99, 5, 0, t, false, 0) == R::Foreign);
  // Pinned at ENGAGE: the engaged source falls silent; the other never takes over.
  double t2 = t + 5.0;
  for (int i = 0; i < 300; ++i, t2 += 0.01) REQUIRE(g.admit(99, 5, i, t2, true, 7) == R::Foreign);
  // Not pinned (parked): after the first source's silence the other may be taken.
  CHECK(g.admit(99, 5, 1000, t2, false, 0) == R::NewSource);
  CHECK(g.source() == 99);
}

TEST_CASE("input gate: the allow-list of source_ids", "[daemon][gate]") {
  InputGateParams p = params();
  p.allowed_sources = {7, 8};
  InputGate g(p);
  CHECK(g.admit(9, 1, 0, 0.0, false, 0) == R::SourceNotAllowed);
  CHECK(g.admit(8, 1, 0, 0.0, false, 0) == R::NewSource);
}

TEST_CASE("input gate: two live sessions of one source are a conflict, an old session alone is taken back", "[daemon][gate]") {
  InputGate g(params());
  double t = 0.0;
  honest(g, 7, 1, 0, 10, t);
  CHECK(g.admit(7, 666, 0, t += 0.001, false, 0) == R::Restart);  // a spoofer with a new session
  int stale = 0;
  for (int i = 0; i < 5; ++i) {
    stale += g.admit(7, 1, 10 + i, t += 0.001, false, 0) == R::StaleSession;  // the honest one goes on
    g.admit(7, 666, 1 + i, t += 0.001, false, 0);
  }
  CHECK(stale >= 3);
  CHECK(g.conflict());
  // The spoofer stops: after the idle time the honest session is taken back (no lock-out).
  t += 0.1;
  CHECK(g.admit(7, 1, 100, t, false, 0) == R::Restart);
  CHECK(honest(g, 7, 1, 101, 10, t) == 10);
}

TEST_CASE("lcm datagram: short messages parsed, fragments and garbage classified without reading on", "[daemon][receive]") {
  std::vector<std::uint8_t> b = {'L', 'C', '0', '2', 0, 0, 0, 9, 'C', 'H', 0, 1, 2, 3};
  LcmDatagram d = parse_lcm_datagram(b.data(), b.size());
  REQUIRE(d.kind == DatagramKind::Short);
  CHECK(std::strcmp(d.channel, "CH") == 0);
  CHECK(d.sequence == 9);
  CHECK(d.payload_size == 3);
  CHECK(d.payload[0] == 1);
  // A first fragment declaring 256 MB: a fragment, nothing more is read.
  std::vector<std::uint8_t> f = {'L', 'C', '0', '3', 0, 0, 0, 1, 0x10, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1};
  CHECK(parse_lcm_datagram(f.data(), f.size()).kind == DatagramKind::Fragment);
  // Not LCM: short, wrong magic, no NUL within 64 bytes, an empty channel.
  CHECK(parse_lcm_datagram(b.data(), 7).kind == DatagramKind::NotLcm);
  std::vector<std::uint8_t> g(100, 'x');
  CHECK(parse_lcm_datagram(g.data(), g.size()).kind == DatagramKind::NotLcm);
  std::vector<std::uint8_t> nonul = {'L', 'C', '0', '2', 0, 0, 0, 0};
  nonul.resize(8 + 80, 'a');
  CHECK(parse_lcm_datagram(nonul.data(), nonul.size()).kind == DatagramKind::NotLcm);
  std::vector<std::uint8_t> empty = {'L', 'C', '0', '2', 0, 0, 0, 0, 0, 1};
  CHECK(parse_lcm_datagram(empty.data(), empty.size()).kind == DatagramKind::NotLcm);
  // Fuzz: never reads past the buffer (run under the sanitizers it would say so).
  std::mt19937 rng(3);
  for (int i = 0; i < 20000; ++i) {
    std::vector<std::uint8_t> r(rng() % 80);
    for (auto& c : r) c = std::uint8_t(rng());
    if (r.size() >= 4 && i % 2) std::memcpy(r.data(), "LC02", 4);
    const LcmDatagram x = parse_lcm_datagram(r.data(), r.size());
    if (x.kind == DatagramKind::Short) REQUIRE(x.payload + x.payload_size == r.data() + r.size());
  }
}

TEST_CASE("input gate: two sessions taking turns slowly (each a restart) are a conflict too", "[daemon][gate]") {
  InputGate g(params());
  double t = 0.0;
  honest(g, 7, 1, 0, 10, t);
  // Far enough apart that each is a restart rather than a stale sample (a loaded host).
  int restarts = 0;
  for (int i = 0; i < 4; ++i) {
    t += 0.1;
    restarts += g.admit(7, i % 2 ? 1 : 666, 100 + i, t, false, 0) == R::Restart;
  }
  CHECK(restarts == 4);
  CHECK(g.conflict());
  // One honest restart is not.
  InputGate h(params());
  double u = 0.0;
  honest(h, 7, 1, 0, 10, u);
  CHECK(h.admit(7, 2, 0, u + 0.01, false, 0) == R::Restart);
  CHECK_FALSE(h.conflict());
}
