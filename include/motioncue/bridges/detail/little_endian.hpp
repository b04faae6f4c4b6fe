#pragma once
/// \file
/// Reading little-endian fields of a datagram on any host byte order (both simulators
/// send x86 little-endian structs). Private to the bridges.

#include <cstdint>
#include <cstring>

namespace motioncue::bridges::detail {

inline std::uint32_t le_u32(const std::uint8_t* p) noexcept {
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24;
}
inline std::int32_t le_i32(const std::uint8_t* p) noexcept {
  const std::uint32_t u = le_u32(p);
  std::int32_t i;
  std::memcpy(&i, &u, 4);
  return i;
}
/// IEEE-754 binary32, little-endian, widened to double.
inline double le_f32(const std::uint8_t* p) noexcept {
  const std::uint32_t u = le_u32(p);
  float f;
  std::memcpy(&f, &u, 4);
  return double(f);
}

}  // namespace motioncue::bridges::detail
