#pragma once
/// \file
/// lcm-logger's file format read defensively (issue 20; docs/lcm.md), instead of LCM 1.3.1's
/// lcm_eventlog_read_next_event, which allocates whatever an event header claims
/// (calloc(datalen + 1), unchecked: a crafted header crashed the replay) and takes a
/// truncated last event for the end of the log. Per event: a 28-byte header -- magic
/// 0xEDA1DA01 (u32), event number (i64), timestamp (i64, us), channel length (i32), data
/// length (i32), all big-endian -- then the channel name (no NUL) and the data. Each header
/// is checked against the bytes left before anything is read; the data of an event is read
/// only when the caller wants its channel and it is at most `max_data` bytes (else skipped
/// unread). A truncated or corrupt log is a ConfigError naming the byte offset. Offline.

#include <cstdint>
#include <functional>
#include <istream>
#include <string>
#include <vector>

namespace motioncue {

class LcmEventlogReader {
 public:
  struct Event {
    std::uint64_t offset = 0;       ///< byte offset of its header in the file
    std::int64_t eventnum = 0, timestamp_us = 0;
    std::string channel;
    std::vector<unsigned char> data;  ///< empty when skipped
    bool skipped = false;           ///< its data was not read (channel not wanted, or larger than max_data)
  };

  /// `in` must be seekable; `source` names it in messages.
  LcmEventlogReader(std::istream& in, std::string source);

  /// The next event into `e` (its buffers reused), or false at the end of the log. Reads
  /// the data only if `want(channel)` and it is at most `max_data` bytes.
  bool next(Event& e, const std::function<bool(const std::string&)>& want, std::int64_t max_data = 64 * 1024);

  long events() const noexcept { return events_; }  ///< complete events read so far

 private:
  std::istream& in_;
  std::string source_;
  std::uint64_t size_ = 0, at_ = 0;
  long events_ = 0;
};

}  // namespace motioncue
