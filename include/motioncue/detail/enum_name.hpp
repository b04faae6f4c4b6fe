#pragma once
/// \file
/// The name of an enumerator whose values run 0, 1, … in the order of `names`.

#include <cstddef>

namespace motioncue::detail {

template <class E, std::size_t N>
constexpr const char* enum_name(E e, const char* const (&names)[N]) noexcept {
  const auto i = static_cast<std::size_t>(e);
  return i < N ? names[i] : "unknown";
}

}  // namespace motioncue::detail
