#pragma once
// lcm-logger's file format written by hand (tests of the log reader on malformed logs): one
// event is a big-endian magic 0xEDA1DA01, event number, timestamp (us), channel and data
// lengths, then the channel name and the data. `claimed` >= 0 overrides the data length
// written in the header (a header that lies).

#include <cstdint>
#include <string>

namespace motioncue::test {

inline void put_be(std::string& s, std::uint64_t v, int bytes) {
  for (int i = bytes - 1; i >= 0; --i) s += char((v >> (8 * i)) & 0xff);
}
inline std::string lcm_log_event(std::int64_t n, const std::string& channel, const std::string& data,
                                 std::int64_t claimed = -1) {
  std::string s;
  put_be(s, 0xEDA1DA01u, 4);
  put_be(s, std::uint64_t(n), 8);
  put_be(s, std::uint64_t(1000 * n), 8);
  put_be(s, channel.size(), 4);
  put_be(s, std::uint64_t(claimed >= 0 ? claimed : std::int64_t(data.size())), 4);
  return s + channel + data;
}

}  // namespace motioncue::test
