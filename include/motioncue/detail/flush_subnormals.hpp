#pragma once
/// \file
/// A scope in which the CPU flushes subnormal doubles to zero (docs/engine.md, "Subnormal
/// numbers"). The washout's, the conditioning's and the vestibular models' filters decay
/// towards zero after every manoeuvre and pass through the subnormal range (below 2.2e-308),
/// where each multiply or add costs some hundred cycles instead of four: on a seeded 600 s
/// drive that was half of a plant-off tick. Flushing them changes no number above 2.2e-308,
/// and because the engine sets the mode itself, a tick's result does not depend on the mode
/// its caller's thread happens to run in (the daemon's servo thread, the MPC's solver
/// thread, a replay, Python): the same bits everywhere.
///
/// The caller's mode is restored when the scope ends (the exception flags raised inside stay
/// raised, as without the scope). Two register accesses each way
/// (x86-64: MXCSR's FTZ and DAZ bits; AArch64: FPCR.FZ); one read alone when the caller's
/// mode flushes already (a replay's loop holds one scope over all its ticks, so the engine's
/// and the scorer's scopes inside write nothing: the scorer's alone cost about 1 % of a
/// plant-off Python call); elsewhere a no-op.

#include <cstdint>

#if defined(__SSE2__) || defined(_M_X64)
#include <xmmintrin.h>
#endif

namespace motioncue::detail {

class FlushSubnormals {
 public:
  FlushSubnormals() noexcept {
#if defined(__SSE2__) || defined(_M_X64)
    saved_ = _mm_getcsr();
    changed_ = (saved_ & kFtzDaz) != kFtzDaz;
    if (changed_) _mm_setcsr(saved_ | kFtzDaz);
#elif defined(__aarch64__)
    __asm__ __volatile__("mrs %0, fpcr" : "=r"(saved_));
    changed_ = (saved_ & kFz) == 0;
    if (changed_) {
      const std::uint64_t on = saved_ | kFz;
      __asm__ __volatile__("msr fpcr, %0" : : "r"(on));
    }
#endif
  }
  ~FlushSubnormals() {
#if defined(__SSE2__) || defined(_M_X64)
    // The caller's FTZ and DAZ bits back; the exception flags raised meanwhile stay raised.
    if (changed_) _mm_setcsr((_mm_getcsr() & ~kFtzDaz) | (saved_ & kFtzDaz));
#elif defined(__aarch64__)
    if (changed_) __asm__ __volatile__("msr fpcr, %0" : : "r"(saved_));
#endif
  }
  FlushSubnormals(const FlushSubnormals&) = delete;
  FlushSubnormals& operator=(const FlushSubnormals&) = delete;

  /// Whether this platform has the mode (x86-64 with SSE, AArch64); elsewhere the scope does
  /// nothing and subnormals are computed as IEEE 754 says.
  static constexpr bool kSupported =
#if defined(__SSE2__) || defined(_M_X64) || defined(__aarch64__)
      true;
#else
      false;
#endif

 private:
#if defined(__SSE2__) || defined(_M_X64)
  static constexpr unsigned kFtzDaz = 0x8040u;  // MXCSR bit 15 (flush to zero), bit 6 (denormals are zero)
  unsigned saved_ = 0;
  bool changed_ = false;  // false: the caller's mode flushes already, nothing to set or restore
#elif defined(__aarch64__)
  static constexpr std::uint64_t kFz = std::uint64_t(1) << 24;  // FPCR.FZ
  std::uint64_t saved_ = 0;
  bool changed_ = false;
#endif
};

}  // namespace motioncue::detail
