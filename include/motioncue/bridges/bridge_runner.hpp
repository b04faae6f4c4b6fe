#pragma once
/// \file
/// What the three bridges share: the input (a UDP socket or stdin lines), the conversion's
/// checks, the vehicle_state_t publisher (session, sequence, source time, optional HMAC),
/// the counters, rate-limited messages naming the bad field, --dry-run printing, and a
/// clean stop on SIGINT/SIGTERM. docs/integrations.md.

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "motioncue/bridges/bridge_sample.hpp"
#include "motioncue/daemon/latency_histogram.hpp"

typedef struct _lcm_t lcm_t;

namespace motioncue::bridges {

/// Counts of one run; `dropped[s]` per DecodeStatus (index 0 unused).
struct BridgeCounters {
  std::uint64_t received = 0;   ///< datagrams or lines
  std::uint64_t published = 0;  ///< vehicle states sent (or printed with --dry-run)
  std::uint64_t dropped[kDecodeStatusCount] = {};
  std::uint64_t headers = 0;    ///< CSV header lines taken
  std::uint64_t skipped = 0;    ///< blank and comment lines
  std::uint64_t source_time_backwards = 0;  ///< the source's clock stepped back: reset_count + 1
  std::uint64_t messages_suppressed = 0;    ///< rate-limited error lines not printed
  std::uint64_t dropped_total() const noexcept {
    std::uint64_t n = 0;
    for (int i = 1; i < kDecodeStatusCount; ++i) n += dropped[i];
    return n;
  }
};

/// At most one line per (status, field) per `interval_s`; the rest are counted and the
/// count is said with the next line of that kind.
class RateLimitedLog {
 public:
  explicit RateLimitedLog(std::FILE* out, double interval_s = 1.0) : out_(out), interval_s_(interval_s) {}
  /// Prints "<prefix>: dropped a <status> packet: field <field> …" unless one of this kind
  /// was printed less than interval_s ago. Returns whether it printed.
  bool report(const char* prefix, const DecodeResult& r, double now_s, std::uint64_t& suppressed);

 private:
  struct Slot {
    double last = -1e300;
    std::uint64_t suppressed = 0;
  };
  std::FILE* out_;
  double interval_s_;
  std::map<std::string, Slot> slots_;
};

/// Turns converted samples into encoded, optionally signed vehicle_state_t messages.
class VehicleStatePublisher {
 public:
  /// `lcm` null: encode only (dry runs, benchmarks of the conversion). `auth_key` raw bytes
  /// (empty: no tag). `session_id` 0: drawn at random.
  VehicleStatePublisher(lcm_t* lcm, std::string channel, std::int64_t source_id, const std::string& auth_key,
                        double gravity, std::int64_t session_id = 0);
  ~VehicleStatePublisher();
  /// Publishes `s` with the next sequence number. utime = the source's time stamp if it has
  /// one, else `receive_time_us`. A source clock that steps back (a restart, a replay)
  /// increments reset_count. Returns false when lcm_publish failed.
  bool publish(const BridgeSample& s, std::int64_t receive_time_us);
  std::int64_t seq() const noexcept { return seq_; }
  std::int64_t session_id() const noexcept { return session_id_; }
  std::int32_t reset_count() const noexcept { return reset_count_; }
  std::uint64_t source_time_backwards() const noexcept { return backwards_; }
  const std::vector<std::uint8_t>& last_encoded() const noexcept { return buf_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  lcm_t* lcm_;
  std::string channel_;
  std::int64_t source_id_, session_id_;
  std::int64_t seq_ = 0;
  std::int32_t reset_count_ = 0;
  std::int64_t last_source_time_ = 0;
  bool have_source_time_ = false;
  std::uint64_t backwards_ = 0;
  double gravity_;
  std::vector<std::uint8_t> buf_;
};

/// How a bridge runs (the command line's options).
struct BridgeRunOptions {
  std::string name = "motioncue-bridge";  ///< prefix of every message
  std::string bind_address = "127.0.0.1";
  int port = 0;                 ///< UDP port; 0 with `stdin_lines`: read stdin
  bool stdin_lines = false;     ///< read lines from stdin instead of UDP (generic bridge)
  bool udp_lines = false;       ///< a datagram may hold several newline-separated lines
  std::string lcm_url;          ///< where to publish (ignored with dry_run or an `lcm` given)
  std::string channel = "MOTIONCUE_VEHICLE_STATE";
  std::int64_t source_id = 1;
  std::string auth_key;         ///< raw key bytes (empty: none)
  bool dry_run = false;         ///< print converted samples, publish nothing
  std::uint64_t print_every = 1;   ///< with dry_run: every N-th sample
  std::uint64_t max_packets = 0;   ///< stop after this many received (0: until stopped)
  double gravity = 9.80665;
  BridgeLimits limits;
  std::FILE* out = stdout;      ///< dry-run samples
  std::FILE* log = stderr;      ///< messages
  bool quiet = false;           ///< no start/stop lines (tests)
};

/// Decodes one datagram or line into a sample.
using PacketDecoder = std::function<DecodeResult(const std::uint8_t* data, std::size_t size, BridgeSample& out)>;
/// Decodes one text line (the generic bridge): also says whether the line was a header or skipped.
struct LineDecoder {
  std::function<DecodeResult(std::string_view line, BridgeSample& out)> decode;
  std::function<bool()> header_taken, skipped;
};

/// One bridge run: opens the input, converts, checks, publishes, until a signal (SIGINT,
/// SIGTERM: install_stop_signals()), request_stop(), the end of stdin or max_packets.
class BridgeRunner {
 public:
  BridgeRunner(BridgeRunOptions options, PacketDecoder decoder);
  BridgeRunner(BridgeRunOptions options, LineDecoder decoder);
  ~BridgeRunner();
  /// Opens the socket (or stdin) and LCM: throws std::runtime_error saying what failed.
  /// `lcm` non-null: publish there (tests, an in-process daemon) instead of opening lcm_url.
  void open(lcm_t* lcm = nullptr);
  /// The bound UDP port (after open()).
  int port() const noexcept { return bound_port_; }
  /// Runs until stopped; returns the exit code (0).
  int run();
  /// One datagram or line, as run() handles it (tests and benchmarks call it directly).
  void handle(const std::uint8_t* data, std::size_t size, std::int64_t receive_time_us);
  void request_stop() noexcept { stop_.store(true); }
  const BridgeCounters& counters() const noexcept { return counters_; }
  /// µs from a datagram's arrival (recv returned) to its publish returning.
  const LatencyHistogram& latency() const noexcept { return latency_; }
  const VehicleStatePublisher* publisher() const noexcept { return publisher_.get(); }
  /// The summary line printed at the end.
  std::string summary() const;
  /// Datagrams or lines handled so far (readable from another thread).
  std::uint64_t handled() const noexcept { return handled_.load(std::memory_order_relaxed); }
  /// CPU time of the thread that ran run() (s), after it returned.
  double cpu_time_s() const noexcept { return cpu_time_s_; }

 private:
  void handle_one(const std::uint8_t* data, std::size_t size, std::int64_t receive_time_us);
  void print_sample(const BridgeSample& s, std::int64_t receive_time_us);
  BridgeRunOptions opt_;
  PacketDecoder packet_;
  LineDecoder line_;
  bool lines_ = false;
  int fd_ = -1;
  int bound_port_ = 0;
  lcm_t* lcm_ = nullptr;
  bool own_lcm_ = false;
  std::unique_ptr<VehicleStatePublisher> publisher_;
  BridgeCounters counters_;
  RateLimitedLog log_;
  LatencyHistogram latency_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> handled_{0};
  double cpu_time_s_ = 0.0;
};

/// SIGINT and SIGTERM set a flag that every BridgeRunner's run() checks (at least every
/// 100 ms): the run ends, the summary is printed, LCM closed, exit 0.
void install_stop_signals();
bool stop_signal_received() noexcept;

/// CLOCK_REALTIME in µs.
std::int64_t wall_time_us() noexcept;

}  // namespace motioncue::bridges
