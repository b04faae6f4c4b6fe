#pragma once
/// \file
/// A single-writer, single-reader latest-value hand-off between two threads, wait-free and
/// allocation-free on both sides (a triple buffer): the writer fills its own slot and
/// publishes it; the reader takes the newest published slot. No value is ever read while
/// it is written. For one thread alone it is a plain mailbox.

#include <array>
#include <atomic>
#include <cstdint>

namespace motioncue::detail {

template <class T>
class TripleBuffer {
 public:
  /// The writer's slot: fill it, then publish().
  T& write_slot() noexcept { return slots_[write_]; }
  /// Makes the writer's slot the newest value.
  void publish() noexcept {
    const std::uint32_t old = middle_.exchange(write_ | kFresh, std::memory_order_acq_rel);
    write_ = old & kIndex;
  }
  /// Takes the newest published value, if one arrived since the last take().
  bool take() noexcept {
    if (!(middle_.load(std::memory_order_acquire) & kFresh)) return false;
    const std::uint32_t old = middle_.exchange(read_, std::memory_order_acq_rel);
    read_ = old & kIndex;
    return true;
  }
  /// The reader's current value (the one the last take() returned).
  const T& read_slot() const noexcept { return slots_[read_]; }
  T& read_slot() noexcept { return slots_[read_]; }
  /// Calls f on each of the three slots (configuration time: to size them).
  template <class F>
  void for_each_slot(F f) {
    for (T& s : slots_) f(s);
  }
  /// Forgets any published value (both sides must be idle).
  void clear() noexcept { middle_.store(middle_.load() & kIndex); }

 private:
  static constexpr std::uint32_t kFresh = 4u, kIndex = 3u;
  std::array<T, 3> slots_{};
  std::uint32_t write_ = 0, read_ = 1;
  std::atomic<std::uint32_t> middle_{2};
};

}  // namespace motioncue::detail
