// timeseries.h5's own chunk compression (issue 17; docs/engine.md): the zlib stream with the
// nearly random leading byte planes stored must decode, with a strict RFC 1950 decoder, to
// the very bytes it was given, whatever mix of random and compressible planes.
#include <catch2/catch.hpp>

#include <libdeflate.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <random>
#include <vector>

#include "motioncue/tools/timeseries.hpp"

using namespace motioncue::report;

namespace {
struct Codec {
  libdeflate_compressor* c = libdeflate_alloc_compressor(1);
  libdeflate_decompressor* d = libdeflate_alloc_decompressor();
  ~Codec() {
    libdeflate_free_compressor(c);
    libdeflate_free_decompressor(d);
  }
};

// Shuffled as HDF5's filter does: byte j of element i at j·n + i.
std::vector<unsigned char> shuffled(const std::vector<double>& v) {
  const std::size_t n = v.size();
  std::vector<unsigned char> out(n * 8);
  const auto* b = reinterpret_cast<const unsigned char*>(v.data());
  for (std::size_t j = 0; j < 8; ++j)
    for (std::size_t i = 0; i < n; ++i) out[j * n + i] = b[i * 8 + j];
  return out;
}
}  // namespace

TEST_CASE("timeseries.h5: a chunk's zlib stream with stored planes decodes to its bytes", "[tools][hdf5]") {
  Codec k;
  REQUIRE(k.c);
  REQUIRE(k.d);
  std::mt19937_64 rng(17);
  std::normal_distribution<double> noise(0.0, 1.0);
  const std::size_t n = 16384;
  struct Case {
    const char* name;
    std::vector<double> v;
    bool some_stored;  // at least its lowest byte plane is random
  };
  std::vector<Case> cases;
  {
    std::vector<double> a(n), b(n), c(n), d(n), e(n);
    std::uniform_int_distribution<std::uint64_t> bits;
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint64_t r = bits(rng);
      std::memcpy(&e[i], &r, 8);  // random bytes in every plane: the whole stream stored
      a[i] = 0.2 * std::sin(1e-3 * double(i)) + 1e-3 * noise(rng);  // a measured signal
      b[i] = 1.25;                                                    // a constant column
      c[i] = double(i % 7);                                           // a code
      d[i] = noise(rng);                                              // noise alone
    }
    cases.push_back({"signal with noise", a, true});
    cases.push_back({"constant", b, false});
    cases.push_back({"small whole numbers", c, false});
    cases.push_back({"noise", d, true});
    cases.push_back({"random bytes", e, true});
  }
  for (const Case& t : cases) {
    INFO(t.name);
    const std::vector<unsigned char> in = shuffled(t.v);
    std::vector<unsigned char> out(libdeflate_deflate_compress_bound(k.c, in.size()) + 5 * (in.size() / 65535 + 2) + 6);
    const std::size_t z = zlib_with_stored_planes(k.c, in.data(), n, 8, out.data(), out.size());
    REQUIRE(z > 0);
    std::vector<unsigned char> back(in.size());
    std::size_t got = 0;
    REQUIRE(libdeflate_zlib_decompress(k.d, out.data(), z, back.data(), back.size(), &got) == LIBDEFLATE_SUCCESS);
    CHECK(got == in.size());
    CHECK(std::memcmp(back.data(), in.data(), in.size()) == 0);
    // Stored planes cost size only where deflate gains little: against a whole deflate
    // stream of the same bytes, at most 2 % larger.
    std::vector<unsigned char> whole(libdeflate_zlib_compress_bound(k.c, in.size()));
    const std::size_t zw = libdeflate_zlib_compress(k.c, in.data(), in.size(), whole.data(), whole.size());
    INFO("stream " << z << " bytes, deflate alone " << zw << " bytes, raw " << in.size());
    CHECK(double(z) <= 1.02 * double(zw) + 64.0);
    // A stored plane is copied as it is: the stream then holds its first bytes verbatim
    // right after the zlib header and the first stored block's five-byte header.
    const bool verbatim = z > 7 + 16 && std::memcmp(out.data() + 7, in.data(), 16) == 0 && out[2] == 0x00;
    CHECK(verbatim == t.some_stored);
  }
  // Too small an output buffer: 0, never a write past it; in the stored part, in the
  // deflated part (room for the stored planes, 24 bytes short of the rest) and at the
  // checksum (2 bytes short). Nothing to write: 0.
  const std::vector<unsigned char> in = shuffled(cases[0].v);
  std::vector<unsigned char> full(2 * in.size()), tiny(1000);
  const std::size_t z = zlib_with_stored_planes(k.c, in.data(), n, 8, full.data(), full.size());
  REQUIRE(z > 1000);
  CHECK(zlib_with_stored_planes(k.c, in.data(), n, 8, tiny.data(), tiny.size()) == 0);
  for (std::size_t short_by : {std::size_t(24), std::size_t(2)}) {
    std::vector<unsigned char> buf(z - short_by + 64, 0xAB);  // 64 guard bytes past the cap
    CHECK(zlib_with_stored_planes(k.c, in.data(), n, 8, buf.data(), z - short_by) == 0);
    bool guard_intact = true;
    for (std::size_t i = z - short_by; i < buf.size(); ++i) guard_intact = guard_intact && buf[i] == 0xAB;
    CHECK(guard_intact);
  }
  CHECK(zlib_with_stored_planes(k.c, in.data(), 0, 8, tiny.data(), tiny.size()) == 0);
  CHECK(zlib_with_stored_planes(k.c, in.data(), n, 0, tiny.data(), tiny.size()) == 0);
}
