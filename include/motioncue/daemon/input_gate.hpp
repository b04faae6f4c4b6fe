#pragma once
/// \file
/// Which vehicle samples the daemon takes, by source, session and sequence number (the
/// receive thread asks it for every decoded, sane sample; docs/daemon.md, Input checks):
///  - one source at a time: the first one seen; another source_id is `Foreign` (counted,
///    ignored). While the platform is ENGAGING or ENGAGED the source is *pinned* (fixed at
///    ENGAGE by the real-time thread): nothing switches it. Otherwise the gate may move to
///    another source once the current one has been silent for `switch_after` (s);
///  - an optional allow-list of source_ids (`SourceNotAllowed`);
///  - sessions: a new session_id of the current source is a sender restart (`Restart`:
///    accepted, the loop fades out and in). After a restart, samples of the replaced session
///    are `StaleSession` while the new one is alive; three of them within a second, or three
///    restarts within a second (two senders taking turns), are a session conflict (two
///    senders claim one source_id: `conflict()`);
///  - within a session, seq must increase by at most `window`; anything else is `OutOfOrder`.
///    A run of `relock` consecutive samples (each seq the previous + 1) re-locks the
///    sequence (`Relocked`, accepted) once the locked one has gone quiet for `idle` (s): a
///    spoofed seq far ahead, a sender that skips, never lock the input out for good. The
///    arithmetic is overflow-free over the whole int64 range.
/// Pure logic on the daemon's monotonic clock (s). Real-time safe (no allocation after
/// construction).

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

namespace motioncue {

enum class GateResult : std::uint8_t { Accepted, Restart, Relocked, NewSource, OutOfOrder, Foreign, SourceNotAllowed, StaleSession };

inline bool gate_accepts(GateResult r) noexcept {
  return r == GateResult::Accepted || r == GateResult::Restart || r == GateResult::Relocked || r == GateResult::NewSource;
}

struct InputGateParams {
  std::int64_t window = 1000;   ///< samples
  int relock = 5;               ///< consecutive consistent samples
  double idle = 0.05;           ///< s without an accepted sample before a re-lock or a session switch-back
  double switch_after = 1.0;    ///< s of silence of the current source before another is taken (not pinned)
  std::vector<std::int64_t> allowed_sources;  ///< empty: any
};

class InputGate {
 public:
  explicit InputGate(InputGateParams p = {}) : p_(std::move(p)) {}

  /// Decides on a sample; `pinned` with `pinned_source`: the source fixed at ENGAGE.
  GateResult admit(std::int64_t source, std::int64_t session, std::int64_t seq, double now, bool pinned,
                   std::int64_t pinned_source) noexcept {
    if (!p_.allowed_sources.empty() &&
        std::find(p_.allowed_sources.begin(), p_.allowed_sources.end(), source) == p_.allowed_sources.end())
      return GateResult::SourceNotAllowed;
    if (pinned && source != pinned_source) return GateResult::Foreign;
    const bool take_new = !have_ || (source != source_ && (pinned || now - last_accept_ > p_.switch_after));
    if (take_new) {
      have_ = true;
      source_ = source;
      have_prev_session_ = false;
      stale_count_ = restart_count_ = 0;
      return start_session(session, seq, now, GateResult::NewSource);
    }
    if (source != source_) return GateResult::Foreign;
    if (session != session_) {
      if (have_prev_session_ && session == prev_session_ && now - last_accept_ < p_.idle) {
        // The replaced session is still sending: two senders with one source_id?
        if (now - stale_window_start_ > 1.0) {
          stale_window_start_ = now;
          stale_count_ = 0;
        }
        ++stale_count_;
        return GateResult::StaleSession;
      }
      prev_session_ = session_;
      have_prev_session_ = true;
      stale_count_ = 0;
      if (now - restart_window_start_ > 1.0) {
        restart_window_start_ = now;
        restart_count_ = 0;
      }
      ++restart_count_;
      return start_session(session, seq, now, GateResult::Restart);
    }
    // Within the session: seq after the last accepted one, at most `window` ahead. seq > last
    // makes the unsigned difference the true (positive) distance: no overflow.
    if (seq > last_seq_ && std::uint64_t(seq) - std::uint64_t(last_seq_) <= std::uint64_t(p_.window)) {
      last_seq_ = seq;
      run_ = 0;
      last_accept_ = now;
      return GateResult::Accepted;
    }
    // Rejected: does it continue a consistent run (the previous rejected seq + 1)?
    run_ = (run_ > 0 && run_last_ != std::numeric_limits<std::int64_t>::max() && seq == run_last_ + 1) ? run_ + 1 : 1;
    run_last_ = seq;
    if (run_ >= p_.relock && now - last_accept_ >= p_.idle) {
      last_seq_ = seq;
      run_ = 0;
      last_accept_ = now;
      return GateResult::Relocked;
    }
    return GateResult::OutOfOrder;
  }

  /// Three samples of a replaced session within a second after a restart, or three
  /// restarts within a second.
  bool conflict() const noexcept { return stale_count_ >= 3 || restart_count_ >= 3; }
  bool have_source() const noexcept { return have_; }
  std::int64_t source() const noexcept { return source_; }
  std::int64_t session() const noexcept { return session_; }
  std::int64_t last_seq() const noexcept { return last_seq_; }

 private:
  GateResult start_session(std::int64_t session, std::int64_t seq, double now, GateResult r) noexcept {
    session_ = session;
    last_seq_ = seq;
    run_ = 0;
    last_accept_ = now;
    return r;
  }
  InputGateParams p_;
  bool have_ = false, have_prev_session_ = false;
  std::int64_t source_ = 0, session_ = 0, prev_session_ = 0, last_seq_ = 0, run_last_ = 0;
  int run_ = 0, stale_count_ = 0, restart_count_ = 0;
  double last_accept_ = 0.0, stale_window_start_ = -1e9, restart_window_start_ = -1e9;
};

}  // namespace motioncue
