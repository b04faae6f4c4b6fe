#include "udp_receiver.hpp"

#include <arpa/inet.h>
#include <net/if.h>
#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace motioncue::daemon_detail {

std::optional<UdpmUrl> parse_udpm_url(const std::string& url) {
  const std::string scheme = "udpm://";
  if (url.rfind(scheme, 0) != 0) return std::nullopt;
  std::string rest = url.substr(scheme.size());
  std::string query;
  if (const auto q = rest.find('?'); q != std::string::npos) {
    query = rest.substr(q + 1);
    rest = rest.substr(0, q);
  }
  UdpmUrl u;
  u.group = 0xEFFF4C43;  // LCM's defaults: 239.255.76.67:7667
  u.port = 7667;
  if (!rest.empty()) {
    const auto colon = rest.find(':');
    const std::string host = rest.substr(0, colon);
    in_addr a{};
    if (inet_pton(AF_INET, host.c_str(), &a) != 1) return std::nullopt;
    u.group = ntohl(a.s_addr);
    if (colon != std::string::npos) {
      const std::string p = rest.substr(colon + 1);
      if (p.empty() || p.size() > 5 || p.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
      const long port = std::stol(p);
      if (port < 1 || port > 65535) return std::nullopt;
      u.port = std::uint16_t(port);
    }
  }
  if ((u.group >> 28) != 0xE) return std::nullopt;  // 224.0.0.0/4
  for (std::size_t at = 0; at < query.size();) {
    const auto amp = query.find('&', at);
    const std::string kv = query.substr(at, amp == std::string::npos ? std::string::npos : amp - at);
    if (kv.rfind("ttl=", 0) == 0) u.ttl = std::atoi(kv.c_str() + 4);
    if (amp == std::string::npos) break;
    at = amp + 1;
  }
  return u;
}

namespace {
[[noreturn]] void fail(const std::string& what) {
  throw std::runtime_error("receive socket: " + what + ": " + std::strerror(errno));
}
}  // namespace

UdpReceiver::UdpReceiver(const UdpmUrl& url, const std::string& interface, int receive_buffer_bytes) : group_(url.group) {
  ifindex_ = int(if_nametoindex(interface.c_str()));
  if (ifindex_ == 0) throw std::runtime_error("[daemon] interface \"" + interface + "\": no such network interface");
  fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) fail("socket");
  const int one = 1, zero = 0;
  // Other LCM programs on this host (lcm-logger, the vehicle program) share the port.
  if (setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one) != 0) fail("SO_REUSEADDR");
  // A large buffer rides out a burst while the thread is descheduled; root may exceed
  // net.core.rmem_max (SO_RCVBUFFORCE), others get what the limit allows.
  if (setsockopt(fd_, SOL_SOCKET, SO_RCVBUFFORCE, &receive_buffer_bytes, sizeof receive_buffer_bytes) != 0)
    setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &receive_buffer_bytes, sizeof receive_buffer_bytes);
  socklen_t len = sizeof rcvbuf_;
  getsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &rcvbuf_, &len);
  if (setsockopt(fd_, IPPROTO_IP, IP_PKTINFO, &one, sizeof one) != 0) fail("IP_PKTINFO");
  if (setsockopt(fd_, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one) != 0) fail("SO_RXQ_OVFL");
  // Only the group joined here, on this interface: not every group any process joined.
  if (setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_ALL, &zero, sizeof zero) != 0) fail("IP_MULTICAST_ALL");
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(url.port);
  addr.sin_addr.s_addr = htonl(url.group);  // the group, not INADDR_ANY: no unicast reaches this socket
  if (bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) fail("bind to the multicast group");
  ip_mreqn mreq{};
  mreq.imr_multiaddr.s_addr = htonl(url.group);
  mreq.imr_ifindex = ifindex_;
  if (setsockopt(fd_, IPPROTO_IP, IP_ADD_MEMBERSHIP, &mreq, sizeof mreq) != 0)
    fail("joining the multicast group on " + interface +
         (interface == "lo" ? " (the loopback needs a multicast route: ip route add 224.0.0.0/4 dev lo)" : ""));
  for (int i = 0; i < kBatch; ++i) {
    iov_[std::size_t(i)] = iovec{buf_[std::size_t(i)].data(), kBufferBytes};
    msghdr& h = msgs_[std::size_t(i)].msg_hdr;
    h.msg_name = &from_[std::size_t(i)];
    h.msg_namelen = sizeof(sockaddr_in);
    h.msg_iov = &iov_[std::size_t(i)];
    h.msg_iovlen = 1;
    h.msg_control = control_[std::size_t(i)].data();
    h.msg_controllen = control_[std::size_t(i)].size();
  }
}

UdpReceiver::~UdpReceiver() {
  if (fd_ >= 0) close(fd_);
}

bool UdpReceiver::wait(int timeout_ms) noexcept {
  pollfd p{fd_, POLLIN, 0};
  return poll(&p, 1, timeout_ms) > 0 && (p.revents & POLLIN);
}

int UdpReceiver::take_batch() noexcept {
  for (int i = 0; i < kBatch; ++i) {
    msghdr& h = msgs_[std::size_t(i)].msg_hdr;
    h.msg_namelen = sizeof(sockaddr_in);
    h.msg_controllen = control_[std::size_t(i)].size();
    h.msg_flags = 0;
  }
  const int n = recvmmsg(fd_, msgs_.data(), kBatch, MSG_DONTWAIT, nullptr);
  return n < 0 ? 0 : n;
}

const Datagram& UdpReceiver::datagram(int i) noexcept {
  const mmsghdr& m = msgs_[std::size_t(i)];
  Datagram& d = current_;
  d.data = buf_[std::size_t(i)].data();
  d.size = m.msg_len;
  d.truncated = (m.msg_hdr.msg_flags & MSG_TRUNC) != 0;
  d.sender = ntohl(from_[std::size_t(i)].sin_addr.s_addr);
  d.sender_port = ntohs(from_[std::size_t(i)].sin_port);
  d.ifindex = -1;
  d.destination = 0;
  for (cmsghdr* c = CMSG_FIRSTHDR(&m.msg_hdr); c; c = CMSG_NXTHDR(const_cast<msghdr*>(&m.msg_hdr), c)) {
    if (c->cmsg_level == IPPROTO_IP && c->cmsg_type == IP_PKTINFO) {
      in_pktinfo pi;
      std::memcpy(&pi, CMSG_DATA(c), sizeof pi);
      d.ifindex = pi.ipi_ifindex;
      d.destination = ntohl(pi.ipi_addr.s_addr);
    } else if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL) {
      std::uint32_t v;
      std::memcpy(&v, CMSG_DATA(c), sizeof v);
      drops_ = v;
    }
  }
  return d;
}

}  // namespace motioncue::daemon_detail
