#pragma once
/// \file
/// LCM's UDP multicast framing, read without LCM (the daemon's own receive path, docs/lcm.md):
///  - a short message, "LC02": magic 0x4c433032 and a sequence number (both u32, big-endian),
///    the channel name NUL-terminated (at most 63 bytes), then the payload;
///  - a fragment of a long message, "LC03": never needed by our fixed-size messages, so it
///    is classified and dropped unread: nothing is allocated for the size it declares;
///  - anything else is not LCM.
/// Pure parsing of a received buffer, no allocation, no copy. Real-time safe.

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace motioncue {

enum class DatagramKind : std::uint8_t { Short, Fragment, NotLcm };

struct LcmDatagram {
  DatagramKind kind = DatagramKind::NotLcm;
  const char* channel = nullptr;   ///< NUL-terminated, inside the buffer (Short only)
  const std::uint8_t* payload = nullptr;
  std::size_t payload_size = 0;
  std::uint32_t sequence = 0;
};

constexpr std::uint32_t kLcmShortMagic = 0x4c433032, kLcmFragmentMagic = 0x4c433033;
constexpr std::size_t kLcmMaxChannel = 63;

inline LcmDatagram parse_lcm_datagram(const std::uint8_t* buf, std::size_t n) noexcept {
  LcmDatagram d;
  if (n < 8) return d;
  const auto u32 = [&](std::size_t at) {
    return std::uint32_t(buf[at]) << 24 | std::uint32_t(buf[at + 1]) << 16 | std::uint32_t(buf[at + 2]) << 8 | buf[at + 3];
  };
  const std::uint32_t magic = u32(0);
  if (magic == kLcmFragmentMagic) {
    d.kind = DatagramKind::Fragment;
    return d;
  }
  if (magic != kLcmShortMagic) return d;
  const std::size_t max = n - 8 < kLcmMaxChannel + 1 ? n - 8 : kLcmMaxChannel + 1;
  const void* nul = std::memchr(buf + 8, 0, max);
  if (!nul || nul == buf + 8) return d;  // no terminator within 64 bytes, or an empty channel
  d.kind = DatagramKind::Short;
  d.sequence = u32(4);
  d.channel = reinterpret_cast<const char*>(buf + 8);
  d.payload = static_cast<const std::uint8_t*>(nul) + 1;
  d.payload_size = n - std::size_t(d.payload - buf);
  return d;
}

}  // namespace motioncue
