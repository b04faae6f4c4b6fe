#include "motioncue/daemon/lcm_eventlog_reader.hpp"

#include "motioncue/param_error.hpp"

namespace motioncue {

namespace {
constexpr std::uint32_t kMagic = 0xEDA1DA01u;
constexpr std::uint64_t kHeader = 28;
constexpr std::int64_t kMaxChannel = 255;  // LCM's own limit is 63; generous for other tools

std::uint64_t be(const unsigned char* p, int n) {
  std::uint64_t v = 0;
  for (int i = 0; i < n; ++i) v = v << 8 | p[i];
  return v;
}
}  // namespace

LcmEventlogReader::LcmEventlogReader(std::istream& in, std::string source) : in_(in), source_(std::move(source)) {
  in_.seekg(0, std::ios::end);
  const std::streamoff size = in_.tellg();
  if (size < 0) throw ConfigError(source_, 0, "", "cannot read as an LCM log (not seekable)");
  size_ = std::uint64_t(size);
  in_.seekg(0, std::ios::beg);
}

bool LcmEventlogReader::next(Event& e, const std::function<bool(const std::string&)>& want, std::int64_t max_data) {
  if (at_ >= size_) return false;
  const auto fail = [&](const std::string& what) {
    return ConfigError(source_, 0, "", "byte offset " + std::to_string(at_) + ": " + what);
  };
  const auto keep = [&] {
    return " (a truncated log; `truncate -s " + std::to_string(at_) + "` keeps the " + std::to_string(events_) +
           " complete events)";
  };
  const std::uint64_t left = size_ - at_;
  if (left < kHeader)
    throw fail("the last event is cut short: " + std::to_string(left) + " bytes where an event header has " +
               std::to_string(kHeader) + keep());
  unsigned char h[kHeader];
  if (!in_.read(reinterpret_cast<char*>(h), std::streamsize(kHeader))) throw fail("read error");
  if (be(h, 4) != kMagic)
    throw fail(events_ == 0 ? "not an LCM log (no event magic 0xEDA1DA01)"
                            : "no event magic 0xEDA1DA01 after event " + std::to_string(events_) +
                                  ": the log is corrupt from here");
  const std::string n = std::to_string(events_ + 1);
  const std::int64_t channellen = std::int32_t(std::uint32_t(be(h + 20, 4)));
  const std::int64_t datalen = std::int32_t(std::uint32_t(be(h + 24, 4)));
  if (channellen <= 0 || channellen > kMaxChannel)
    throw fail("event " + n + " claims a channel name of " + std::to_string(channellen) + " bytes; must be 1-" +
               std::to_string(kMaxChannel));
  if (datalen < 0) throw fail("event " + n + " claims " + std::to_string(datalen) + " bytes of data");
  if (std::uint64_t(channellen + datalen) > left - kHeader)
    throw fail("event " + n + " is cut short: its header claims a channel name of " + std::to_string(channellen) +
               " bytes and " + std::to_string(datalen) + " bytes of data, the file has " +
               std::to_string(left - kHeader) + " more" + keep());
  e.offset = at_;
  e.eventnum = std::int64_t(be(h + 4, 8));
  e.timestamp_us = std::int64_t(be(h + 12, 8));
  e.channel.resize(std::size_t(channellen));
  if (!in_.read(e.channel.data(), std::streamsize(channellen))) throw fail("read error");
  at_ += kHeader + std::uint64_t(channellen + datalen);
  ++events_;
  e.skipped = datalen > max_data || !want(e.channel);
  e.data.clear();
  if (e.skipped) {
    in_.seekg(std::streamoff(at_), std::ios::beg);  // whatever its size: nothing allocated for it
  } else {
    e.data.resize(std::size_t(datalen));
    if (!in_.read(reinterpret_cast<char*>(e.data.data()), std::streamsize(datalen))) throw fail("read error");
  }
  return true;
}

}  // namespace motioncue
