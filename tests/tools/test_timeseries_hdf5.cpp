// timeseries.h5's own chunk compression (issue 17; docs/engine.md): the zlib stream with the
// nearly random leading byte planes stored must decode, with a strict RFC 1950 decoder, to
// the very bytes it was given, whatever mix of random and compressible planes.
#include <catch2/catch.hpp>

#include <hdf5.h>
#include <libdeflate.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <unistd.h>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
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

// The level-1 form (zlib_fast_planes): plane by plane, stored or a fixed-Huffman block of
// literals and runs. It must decode to the very bytes, with every run length deflate's length
// codes cover (3..258, their extra bits, and runs longer than 258), planes longer than a stored
// block's 65 535 bytes, and in no more room than zlib_fast_planes_bound says.
TEST_CASE("timeseries.h5: the level-1 stream of stored and run-length planes decodes to its bytes", "[tools][hdf5]") {
  Codec k;
  REQUIRE(k.d);
  std::mt19937_64 rng(23);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::uniform_int_distribution<std::uint64_t> bits;
  auto decode = [&](const std::vector<unsigned char>& z, std::size_t bytes) {
    std::vector<unsigned char> back(bytes + 1);
    std::size_t got = 0;
    const bool ok = libdeflate_zlib_decompress(k.d, z.data(), z.size(), back.data(), back.size(), &got) == LIBDEFLATE_SUCCESS;
    back.resize(ok ? got : 0);
    return back;
  };
  auto encode = [](const std::vector<unsigned char>& in, std::size_t n, int planes) {
    std::vector<unsigned char> out(zlib_fast_planes_bound(n, planes));
    out.resize(zlib_fast_planes(in.data(), n, planes, out.data(), out.size()));
    return out;
  };
  SECTION("columns of a drive") {
    const std::size_t n = 16384;
    std::vector<double> signal(n), constant(n, 1.25), flags(n), random(n);
    for (std::size_t i = 0; i < n; ++i) {
      signal[i] = 0.2 * std::sin(1e-3 * double(i)) + 1e-3 * noise(rng);
      flags[i] = i < 5000 ? 0.0 : (i < 9000 ? 4.0 : 6.0);
      const std::uint64_t r = bits(rng);
      std::memcpy(&random[i], &r, 8);
    }
    struct Case {
      const char* name;
      const std::vector<double>* v;
      std::size_t max_bytes;  // what it must shrink to at least
    };
    for (const Case& t : {Case{"signal with noise", &signal, 7 * n}, Case{"constant", &constant, 2000},
                          Case{"a flag's three values", &flags, 2000}, Case{"random bytes", &random, 8 * n + 64}}) {
      INFO(t.name);
      const std::vector<unsigned char> in = shuffled(*t.v);
      const std::vector<unsigned char> z = encode(in, n, 8);
      REQUIRE(!z.empty());
      INFO("stream " << z.size() << " bytes of " << in.size());
      CHECK(z.size() <= t.max_bytes);
      CHECK(decode(z, in.size()) == in);
    }
    // The noisy signal's lowest plane is random: stored, so copied right after the zlib
    // header and the stored block's five header bytes.
    const std::vector<unsigned char> in = shuffled(signal);
    const std::vector<unsigned char> z = encode(in, n, 8);
    REQUIRE(z.size() > 7 + 16);
    CHECK(z[2] == 0x00);
    CHECK(std::memcmp(z.data() + 7, in.data(), 16) == 0);
  }
  SECTION("runs of every length, one plane") {
    std::vector<unsigned char> in;
    std::uniform_int_distribution<int> value(0, 255);
    for (std::size_t len = 1; len <= 800; ++len) in.insert(in.end(), len, static_cast<unsigned char>(value(rng)));
    for (std::size_t len : {258u, 259u, 260u, 261u, 516u, 517u, 518u, 519u}) in.insert(in.end(), len, 0x90);
    const std::vector<unsigned char> z = encode(in, in.size(), 1);
    REQUIRE(!z.empty());
    CHECK(z.size() < in.size() / 20);
    CHECK(decode(z, in.size()) == in);
  }
  SECTION("planes longer than a stored block") {
    const std::size_t n = 70000;
    std::vector<unsigned char> in(3 * n);
    for (std::size_t i = 0; i < n; ++i) {
      in[i] = static_cast<unsigned char>(bits(rng));             // random: stored in two blocks
      in[n + i] = static_cast<unsigned char>(i / 1000);           // runs of 1000
      in[2 * n + i] = static_cast<unsigned char>(bits(rng) & 1);  // short runs: no smaller coded, stored
    }
    const std::vector<unsigned char> z = encode(in, n, 3);
    REQUIRE(!z.empty());
    CHECK(z.size() < 2 * n + n / 10);
    CHECK(decode(z, in.size()) == in);
  }
  SECTION("too little room, or nothing to write: 0, and nothing written") {
    const std::size_t n = 4096;
    std::vector<unsigned char> in(8 * n, 7);
    std::vector<unsigned char> buf(zlib_fast_planes_bound(n, 8) + 64, 0xAB);
    CHECK(zlib_fast_planes(in.data(), n, 8, buf.data(), zlib_fast_planes_bound(n, 8) - 1) == 0);
    bool untouched = true;
    for (unsigned char b : buf) untouched = untouched && b == 0xAB;
    CHECK(untouched);
    CHECK(zlib_fast_planes(in.data(), 0, 8, buf.data(), buf.size()) == 0);
    CHECK(zlib_fast_planes(in.data(), n, 0, buf.data(), buf.size()) == 0);
  }
}

// The writer itself, read back through HDF5's own shuffle and deflate filters: any chunk size
// (not a multiple of the 16-row shuffle or the 64-row stage, smaller than either) and any last,
// partial chunk, every column to the bit against what was written; codes and flags as int64,
// saturating as HDF5 converts them.
TEST_CASE("timeseries.h5: the writer's chunks read back to the bit, whatever the chunk and run length", "[tools][hdf5]") {
  const auto& table = timeseries_table();
  const std::size_t width = table.size();
  const auto dir = std::filesystem::temp_directory_path() / ("motioncue_h5_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  auto value = [&](std::size_t i, std::size_t k) {
    if (table[k].kind == ColumnKind::Integer) {
      if (i == 3) return std::numeric_limits<double>::infinity();  // beyond int64: saturates
      if (i == 4) return -1e300;
      return double((i / 37 + k) % 5);
    }
    if (k % 7 == 0) return 1.25;  // a constant column: runs in every plane
    return std::sin(0.013 * double(i) * double(k + 1)) * std::pow(10.0, double(k % 5) - 2.0) + 1e-9 * double(i % 3);
  };
  for (std::size_t chunk : {std::size_t(7), std::size_t(100), std::size_t(8192)}) {
    for (std::size_t rows : {std::size_t(1), std::size_t(250), std::size_t(8192 + 17)}) {
      for (int level : {1, 6}) {
        INFO("chunk " << chunk << ", rows " << rows << ", level " << level);
        const auto file = dir / ("c" + std::to_string(chunk) + "_r" + std::to_string(rows) + "_l" + std::to_string(level) + ".h5");
        Hdf5Options o;
        o.chunk_rows = chunk;
        o.deflate_level = level;
        {
          auto w = make_hdf5_timeseries_writer(file, o);
          std::vector<double> row(width);
          for (std::size_t i = 0; i < rows; ++i) {
            for (std::size_t k = 0; k < width; ++k) row[k] = value(i, k);
            w->write(row.data());
          }
          w->close();
          CHECK_THROWS_AS(w->write(row.data()), std::logic_error);  // never a row lost in silence
        }
        const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
        REQUIRE(f >= 0);
        std::size_t bad_columns = 0;
        for (std::size_t k = 0; k < width; ++k) {
          const hid_t d = H5Dopen2(f, table[k].name.c_str(), H5P_DEFAULT);
          REQUIRE(d >= 0);
          const hid_t space = H5Dget_space(d);
          hsize_t n = 0;
          H5Sget_simple_extent_dims(space, &n, nullptr);
          H5Sclose(space);
          bool same = n == rows;
          if (table[k].kind == ColumnKind::Integer) {
            std::vector<std::int64_t> got(rows);
            same = same && H5Dread(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, got.data()) >= 0;
            for (std::size_t i = 0; i < rows && same; ++i) {
              const double v = value(i, k);
              const std::int64_t want = v > 9e18 ? std::numeric_limits<std::int64_t>::max()
                                                 : (v < -9e18 ? std::numeric_limits<std::int64_t>::min() : std::int64_t(v));
              same = got[i] == want;
            }
          } else {
            std::vector<double> got(rows);
            same = same && H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, got.data()) >= 0;
            for (std::size_t i = 0; i < rows && same; ++i) {
              const double v = value(i, k);
              same = std::memcmp(&got[i], &v, 8) == 0;
            }
          }
          H5Dclose(d);
          if (!same) ++bad_columns;
        }
        H5Fclose(f);
        CHECK(bad_columns == 0);
      }
    }
  }
  std::filesystem::remove_all(dir);
}
