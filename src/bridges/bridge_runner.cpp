#include "motioncue/bridges/bridge_runner.hpp"

#include <arpa/inet.h>
#include <lcm/lcm.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/random.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <ctime>
#include <stdexcept>

#include "motioncue/daemon/message_auth.hpp"
#include "motioncue/vehicle/specific_force.hpp"
#include "motioncue/vehicle_state_t.hpp"

namespace motioncue::bridges {

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

double steady_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
double steady_us() { return steady_s() * 1e6; }

std::int64_t random_id() {
  std::int64_t v = 0;
  while (v == 0)
    if (getrandom(&v, sizeof v, 0) != sizeof v) v = std::chrono::steady_clock::now().time_since_epoch().count();
  return v < 0 ? -v : v;
}
}  // namespace

void install_stop_signals() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: a blocking read returns EINTR
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}
bool stop_signal_received() noexcept { return g_stop != 0; }

std::int64_t wall_time_us() noexcept {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// ---- RateLimitedLog ----------------------------------------------------------------------

bool RateLimitedLog::report(const char* prefix, const DecodeResult& r, double now_s, std::uint64_t& suppressed) {
  std::string key = decode_status_name(r.status);
  key += '/';
  key += r.field;
  Slot& s = slots_[key];
  if (now_s - s.last < interval_s_) {
    ++s.suppressed;
    ++suppressed;
    return false;
  }
  char extra[96] = "";
  if (s.suppressed) std::snprintf(extra, sizeof extra, " (%llu more like it not shown)", (unsigned long long)s.suppressed);
  switch (r.status) {
    case DecodeStatus::Truncated:
    case DecodeStatus::Oversized:
      std::fprintf(out_, "%s: dropped a %s packet: %zu bytes; field %s%s\n", prefix, decode_status_name(r.status), r.size,
                   r.field, extra);
      break;
    case DecodeStatus::BadMagic:
      std::fprintf(out_, "%s: dropped a packet: field %s is not the protocol's identifier%s\n", prefix, r.field, extra);
      break;
    case DecodeStatus::Parse:
      std::fprintf(out_, "%s: dropped a line: field %s is missing or not a number%s\n", prefix, r.field, extra);
      break;
    case DecodeStatus::NonFinite:
      std::fprintf(out_, "%s: dropped a packet: field %s is %g (not finite)%s\n", prefix, r.field, r.value, extra);
      break;
    case DecodeStatus::OutOfRange:
      std::fprintf(out_, "%s: dropped a packet: field %s is %g after conversion (SI), beyond the limits%s\n", prefix,
                   r.field, r.value, extra);
      break;
    case DecodeStatus::Ok: break;
  }
  std::fflush(out_);
  s.last = now_s;
  s.suppressed = 0;
  return true;
}

// ---- VehicleStatePublisher ---------------------------------------------------------------

struct VehicleStatePublisher::Impl {
  explicit Impl(const std::string& key) : auth(key) {}
  MessageAuth auth;
  vehicle_state_t m{};
};

VehicleStatePublisher::VehicleStatePublisher(lcm_t* lcm, std::string channel, std::int64_t source_id,
                                             const std::string& auth_key, double gravity, std::int64_t session_id)
    : impl_(std::make_unique<Impl>(auth_key)),
      lcm_(lcm),
      channel_(std::move(channel)),
      source_id_(source_id),
      session_id_(session_id != 0 ? session_id : random_id()),
      gravity_(gravity) {
  buf_.resize(std::size_t(impl_->m.getEncodedSize()));
}
VehicleStatePublisher::~VehicleStatePublisher() = default;

bool VehicleStatePublisher::publish(const BridgeSample& s, std::int64_t receive_time_us) {
  if (s.has_source_time) {
    if (have_source_time_ && s.source_time_us < last_source_time_) {
      ++reset_count_;
      ++backwards_;
    }
    last_source_time_ = s.source_time_us;
    have_source_time_ = true;
  }
  vehicle_state_t& m = impl_->m;
  m.utime = s.has_source_time ? s.source_time_us : receive_time_us;
  m.session_id = session_id_;
  m.seq = seq_++;
  m.source_id = source_id_;
  m.reset_count = reset_count_;
  m.accel_kind = vehicle_state_t::SPECIFIC_FORCE;
  const Vector3 a = acceleration_from_specific_force(s.f_V, s.roll, s.pitch, gravity_);
  for (int k = 0; k < 3; ++k) {
    m.specific_force_mps2[k] = s.f_V[k];
    m.accel_mps2[k] = a[k];  // the same motion, for readers that ignore accel_kind
    m.angular_velocity_radps[k] = s.w_V[k];
    m.angular_accel_radps2[k] = s.has_angular_accel ? s.dw_V[k] : 0.0;
  }
  m.has_angular_accel = s.has_angular_accel ? 1 : 0;
  m.roll_rad = s.roll;
  m.pitch_rad = s.pitch;
  m.speed_mps = s.speed;
  std::memset(m.auth_tag, 0, sizeof m.auth_tag);
  m.encode(buf_.data(), 0, int(buf_.size()));
  impl_->auth.sign(channel_.c_str(), buf_.data(), buf_.size());
  if (!lcm_) return true;
  return lcm_publish(lcm_, channel_.c_str(), buf_.data(), unsigned(buf_.size())) == 0;
}

// ---- BridgeRunner ------------------------------------------------------------------------

BridgeRunner::BridgeRunner(BridgeRunOptions options, PacketDecoder decoder)
    : opt_(std::move(options)), packet_(std::move(decoder)), log_(opt_.log) {}
BridgeRunner::BridgeRunner(BridgeRunOptions options, LineDecoder decoder)
    : opt_(std::move(options)), line_(std::move(decoder)), lines_(true), log_(opt_.log) {}

BridgeRunner::~BridgeRunner() {
  if (fd_ >= 0 && !opt_.stdin_lines) ::close(fd_);
  if (own_lcm_ && lcm_) lcm_destroy(lcm_);
}

void BridgeRunner::open(lcm_t* lcm) {
  if (opt_.stdin_lines) {
    fd_ = STDIN_FILENO;
  } else {
    fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0) throw std::runtime_error(std::string("cannot create a UDP socket: ") + std::strerror(errno));
    // No SO_REUSEADDR: on Linux it would let a second bridge bind the same UDP port and
    // take half the datagrams; a port in use is an error.
    const int rcvbuf = 1 << 20;
    setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(std::uint16_t(opt_.port));
    if (inet_pton(AF_INET, opt_.bind_address.c_str(), &a.sin_addr) != 1)
      throw std::runtime_error("--bind \"" + opt_.bind_address + "\": not an IPv4 address (e.g. 127.0.0.1 or 0.0.0.0)");
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0)
      throw std::runtime_error("cannot bind UDP " + opt_.bind_address + ":" + std::to_string(opt_.port) + ": " +
                               std::strerror(errno) + " (is another program listening on that port?)");
    socklen_t len = sizeof a;
    getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
    bound_port_ = ntohs(a.sin_port);
  }
  if (!opt_.dry_run) {
    if (lcm) {
      lcm_ = lcm;
    } else {
      lcm_ = lcm_create(opt_.lcm_url.empty() ? nullptr : opt_.lcm_url.c_str());
      if (!lcm_)
        throw std::runtime_error("cannot open LCM at \"" + opt_.lcm_url +
                                 "\" (multicast on this host needs a route: ip route add 224.0.0.0/4 dev lo)");
      own_lcm_ = true;
    }
  }
  publisher_ = std::make_unique<VehicleStatePublisher>(lcm_, opt_.channel, opt_.source_id, opt_.auth_key, opt_.gravity);
}

void BridgeRunner::print_sample(const BridgeSample& s, std::int64_t receive_time_us) {
  const std::int64_t t = s.has_source_time ? s.source_time_us : receive_time_us;
  std::fprintf(opt_.out,
               "seq %lld  utime %lld us (%s)  f_V [m/s^2] %+.4f %+.4f %+.4f  w_V [rad/s] %+.4f %+.4f %+.4f  "
               "roll %+.4f rad  pitch %+.4f rad  speed %+.3f m/s",
               (long long)(publisher_->seq() - 1), (long long)t, s.has_source_time ? "source" : "received", s.f_V.x(),
               s.f_V.y(), s.f_V.z(), s.w_V.x(), s.w_V.y(), s.w_V.z(), s.roll, s.pitch, s.speed);
  if (s.has_angular_accel)
    std::fprintf(opt_.out, "  dw_V [rad/s^2] %+.4f %+.4f %+.4f", s.dw_V.x(), s.dw_V.y(), s.dw_V.z());
  std::fputc('\n', opt_.out);
}

void BridgeRunner::handle_one(const std::uint8_t* data, std::size_t size, std::int64_t receive_time_us) {
  BridgeSample s;
  DecodeResult r;
  if (lines_) {
    r = line_.decode(std::string_view(reinterpret_cast<const char*>(data), size), s);
    if (!r.ok() && line_.header_taken && line_.header_taken()) {
      ++counters_.headers;
      return;
    }
    if (!r.ok() && line_.skipped && line_.skipped()) {
      ++counters_.skipped;
      return;
    }
  } else {
    r = packet_(data, size, s);
  }
  ++counters_.received;
  if (r.ok()) r = check_sample(s, opt_.limits, opt_.gravity);
  if (!r.ok()) {
    ++counters_.dropped[int(r.status)];
    log_.report(opt_.name.c_str(), r, steady_s(), counters_.messages_suppressed);
    return;
  }
  const bool ok = publisher_->publish(s, receive_time_us);
  if (!ok) {
    DecodeResult pr;
    pr.status = DecodeStatus::Parse;
    pr.field = "(lcm_publish failed)";
    log_.report(opt_.name.c_str(), pr, steady_s(), counters_.messages_suppressed);
    return;
  }
  ++counters_.published;
  counters_.source_time_backwards = publisher_->source_time_backwards();
  if (opt_.dry_run && (counters_.published - 1) % (opt_.print_every ? opt_.print_every : 1) == 0)
    print_sample(s, receive_time_us);
}

void BridgeRunner::handle(const std::uint8_t* data, std::size_t size, std::int64_t receive_time_us) {
  handled_.fetch_add(1, std::memory_order_relaxed);
  if (!lines_ || !opt_.udp_lines) {
    handle_one(data, size, receive_time_us);
    return;
  }
  std::size_t start = 0;
  for (std::size_t i = 0; i <= size; ++i)
    if (i == size || data[i] == '\n') {
      if (i > start || i < size) handle_one(data + start, i - start, receive_time_us);
      start = i + 1;
    }
}

namespace {
double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}
}  // namespace

int BridgeRunner::run() {
  if (!publisher_) open();
  const double cpu0 = thread_cpu_s();
  if (!opt_.quiet) {
    if (opt_.stdin_lines)
      std::fprintf(opt_.log, "%s: reading lines from stdin, %s\n", opt_.name.c_str(),
                   opt_.dry_run ? "dry run (printing, not publishing)" : ("publishing on " + opt_.channel).c_str());
    else
      std::fprintf(opt_.log, "%s: listening on UDP %s:%d, %s, session %lld\n", opt_.name.c_str(), opt_.bind_address.c_str(),
                   bound_port_, opt_.dry_run ? "dry run (printing, not publishing)" : ("publishing on " + opt_.channel).c_str(),
                   (long long)publisher_->session_id());
    std::fflush(opt_.log);
  }
  std::vector<std::uint8_t> buf(65536);
  std::string pending;  // stdin: a line not yet complete
  while (!stop_.load(std::memory_order_relaxed) && !stop_signal_received()) {
    if (opt_.max_packets && counters_.received + counters_.headers + counters_.skipped >= opt_.max_packets) break;
    pollfd p{fd_, POLLIN, 0};
    const int pr = ::poll(&p, 1, 100);
    if (pr < 0 && errno == EINTR) continue;
    if (pr <= 0) continue;
    if (opt_.stdin_lines) {
      const ssize_t n = ::read(fd_, buf.data(), buf.size());
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;  // end of input
      const double t0 = steady_us();
      const std::int64_t now = wall_time_us();
      pending.append(reinterpret_cast<const char*>(buf.data()), std::size_t(n));
      std::size_t start = 0;
      for (std::size_t i = 0; i < pending.size(); ++i)
        if (pending[i] == '\n') {
          handle_one(reinterpret_cast<const std::uint8_t*>(pending.data()) + start, i - start, now);
          start = i + 1;
        }
      pending.erase(0, start);
      latency_.record(steady_us() - t0);
      continue;
    }
    // Everything queued is handled before polling again.
    for (;;) {
      const ssize_t n = ::recv(fd_, buf.data(), buf.size(), MSG_DONTWAIT | MSG_TRUNC);
      if (n < 0) break;
      const double t0 = steady_us();
      // MSG_TRUNC returns the datagram's real length: one longer than the buffer is oversized.
      handle(buf.data(), std::min<std::size_t>(std::size_t(n), buf.size()), wall_time_us());
      latency_.record(steady_us() - t0);
      if (opt_.max_packets && counters_.received + counters_.headers + counters_.skipped >= opt_.max_packets) break;
    }
  }
  if (opt_.stdin_lines && !pending.empty()) handle_one(reinterpret_cast<const std::uint8_t*>(pending.data()), pending.size(), wall_time_us());
  cpu_time_s_ = thread_cpu_s() - cpu0;
  if (!opt_.quiet) {
    std::fprintf(opt_.log, "%s: stopped: %s\n", opt_.name.c_str(), summary().c_str());
    std::fflush(opt_.log);
  }
  return 0;
}

std::string BridgeRunner::summary() const {
  const BridgeCounters& c = counters_;
  char b[512];
  std::snprintf(b, sizeof b,
                "%llu received, %llu published, %llu dropped (truncated %llu, oversized %llu, bad_magic %llu, parse %llu, "
                "non_finite %llu, out_of_range %llu), %llu header lines, %llu source clock steps back, %llu messages "
                "suppressed; latency p50 %.0f us, p99 %.0f us",
                (unsigned long long)c.received, (unsigned long long)c.published, (unsigned long long)c.dropped_total(),
                (unsigned long long)c.dropped[1], (unsigned long long)c.dropped[2], (unsigned long long)c.dropped[3],
                (unsigned long long)c.dropped[4], (unsigned long long)c.dropped[5], (unsigned long long)c.dropped[6],
                (unsigned long long)c.headers, (unsigned long long)c.source_time_backwards,
                (unsigned long long)c.messages_suppressed, latency_.percentile(0.5), latency_.percentile(0.99));
  return b;
}

}  // namespace motioncue::bridges
