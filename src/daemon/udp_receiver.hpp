#pragma once
// Private: the daemon's own receive path for udpm:// URLs (docs/daemon.md, Receive path).
// One UDP socket bound to the multicast group and port (not 0.0.0.0), the group joined on
// the configured interface only (IP_MULTICAST_ALL off), IP_PKTINFO for the arriving
// interface and destination of every datagram, SO_RXQ_OVFL for the kernel's drops, a large
// SO_RCVBUF, and recvmmsg in batches into preallocated buffers: a datagram costs a parse of
// its header and nothing is allocated for it, whatever it declares.

#include <netinet/in.h>
#include <sys/socket.h>

#include <array>
#include <cstdint>
#include <optional>
#include <string>

namespace motioncue::daemon_detail {

struct UdpmUrl {
  std::uint32_t group = 0;  // host byte order
  std::uint16_t port = 0;
  int ttl = 0;
};
/// "udpm://a.b.c.d:port[?ttl=N&...]"; nullopt when not udpm or malformed.
std::optional<UdpmUrl> parse_udpm_url(const std::string& url);

/// One received datagram, as the filters see it.
struct Datagram {
  const std::uint8_t* data;
  std::size_t size;
  bool truncated;            // larger than the buffer (never one of ours)
  std::uint32_t sender;      // IPv4, host byte order
  std::uint16_t sender_port;
  int ifindex;               // arriving interface (IP_PKTINFO)
  std::uint32_t destination; // IPv4 header destination, host byte order (IP_PKTINFO)
};

class UdpReceiver {
 public:
  static constexpr int kBatch = 64;
  static constexpr std::size_t kBufferBytes = 2048;  // our largest message is far below this

  /// Throws std::runtime_error naming what failed and how to fix it.
  UdpReceiver(const UdpmUrl& url, const std::string& interface, int receive_buffer_bytes);
  ~UdpReceiver();
  UdpReceiver(const UdpReceiver&) = delete;
  UdpReceiver& operator=(const UdpReceiver&) = delete;

  /// Waits up to `timeout_ms` for datagrams, then takes up to kBatch at a time until none is
  /// left (at most `max_batches`); calls `sink(const Datagram&)` for each. Returns how many.
  template <class Sink>
  int receive(int timeout_ms, int max_batches, Sink&& sink);

  int ifindex() const noexcept { return ifindex_; }
  /// Datagrams the kernel dropped on this socket (full buffer), cumulative.
  std::uint32_t kernel_drops() const noexcept { return drops_; }
  int receive_buffer_bytes() const noexcept { return rcvbuf_; }

 private:
  bool wait(int timeout_ms) noexcept;
  int take_batch() noexcept;
  const Datagram& datagram(int i) noexcept;

  int fd_ = -1, ifindex_ = 0, rcvbuf_ = 0;
  std::uint32_t group_ = 0, drops_ = 0;
  std::array<std::array<std::uint8_t, kBufferBytes>, kBatch> buf_{};
  std::array<std::array<std::uint8_t, 128>, kBatch> control_{};
  std::array<sockaddr_in, kBatch> from_{};
  std::array<iovec, kBatch> iov_{};
  std::array<mmsghdr, kBatch> msgs_{};
  Datagram current_{};
};

template <class Sink>
int UdpReceiver::receive(int timeout_ms, int max_batches, Sink&& sink) {
  if (!wait(timeout_ms)) return 0;
  int total = 0;
  for (int b = 0; b < max_batches; ++b) {
    const int n = take_batch();
    for (int i = 0; i < n; ++i) sink(datagram(i));
    total += n;
    if (n < kBatch) break;
  }
  return total;
}

}  // namespace motioncue::daemon_detail
