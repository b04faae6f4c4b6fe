// timeseries.h5: one chunked, compressed 1-D dataset per column (docs/replay.md).
#include <hdf5.h>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include <libdeflate.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <mutex>
#include <stdexcept>

#include "motioncue/tools/timeseries.hpp"

namespace motioncue::report {

namespace {

// Debian's libhdf5 is built without its thread-safe option, and replay writes several
// reports from parallel threads: every HDF5 call of this file holds this lock.
std::mutex& hdf5_lock() {
  static std::mutex m;
  return m;
}

void check(herr_t rc, const std::string& what) {
  if (rc < 0) throw std::runtime_error(what);
}
hid_t checked(hid_t id, const std::string& what) {
  if (id < 0) throw std::runtime_error(what);
  return id;
}

// A variable-length UTF-8 string type (h5py reads it as str).
hid_t string_type() {
  const hid_t t = checked(H5Tcopy(H5T_C_S1), "H5Tcopy");
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return t;
}

void string_attribute(hid_t obj, const std::string& name, const std::string& value) {
  const hid_t t = string_type(), s = H5Screate(H5S_SCALAR);
  const hid_t a = checked(H5Acreate2(obj, name.c_str(), t, s, H5P_DEFAULT, H5P_DEFAULT), "attribute " + name);
  const char* v = value.c_str();
  const herr_t rc = H5Awrite(a, t, &v);
  H5Aclose(a);
  H5Sclose(s);
  H5Tclose(t);
  check(rc, "attribute " + name);
}

void number_attribute(hid_t obj, const std::string& name, double value) {
  const hid_t s = H5Screate(H5S_SCALAR);
  const hid_t a = checked(H5Acreate2(obj, name.c_str(), H5T_IEEE_F64LE, s, H5P_DEFAULT, H5P_DEFAULT), "attribute " + name);
  const herr_t rc = H5Awrite(a, H5T_NATIVE_DOUBLE, &value);
  H5Aclose(a);
  H5Sclose(s);
  check(rc, "attribute " + name);
}

constexpr bool kLittleEndian = __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__;
constexpr std::size_t kStageRows = 64;  // rows staged before their shuffle (a multiple of 16)

// 16 consecutive 8-byte values (128 bytes at `in`) to their eight byte planes: plane j's 16
// bytes (byte j of each value, in order) at out + j·stride. With SSE2, four rounds of byte
// unpacks: each moves one bit of a byte's position from the register index into the lane,
// and after four the lane is the value's index and the register the plane's (in the order
// j0 j2 j1).
inline void planes_of_16(const unsigned char* in, unsigned char* out, std::size_t stride) {
#if defined(__SSE2__)
  __m128i a[8], b[8];
  for (int r = 0; r < 8; ++r) a[r] = _mm_loadu_si128(reinterpret_cast<const __m128i*>(in + 16 * r));
  auto round = [](const __m128i* x, __m128i* y, int bit) {
    for (int r = 0; r < 8; ++r) {
      if (r & (1 << bit)) continue;
      const int t = r | (1 << bit);
      y[r] = _mm_unpacklo_epi8(x[r], x[t]);
      y[t] = _mm_unpackhi_epi8(x[r], x[t]);
    }
  };
  round(a, b, 2);
  round(b, a, 1);
  round(a, b, 0);
  round(b, a, 2);
  for (int j = 0; j < 8; ++j) {
    const int r = ((j & 1) << 2) | (((j >> 2) & 1) << 1) | ((j >> 1) & 1);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + std::size_t(j) * stride), a[r]);
  }
#else
  for (std::size_t j = 0; j < 8; ++j)
    for (std::size_t i = 0; i < 16; ++i) out[j * stride + i] = in[8 * i + j];
#endif
}

// A code or flag as the file's int64, saturating as HDF5's own conversion does (a cast of
// NaN, ±inf or beyond ±2^63 would be undefined): NaN 0.
inline std::int64_t to_int64(double v) {
  if (std::isnan(v)) return 0;
  if (v >= 9223372036854775807.0) return std::numeric_limits<std::int64_t>::max();
  if (v <= -9223372036854775808.0) return std::numeric_limits<std::int64_t>::min();
  return static_cast<std::int64_t>(v);
}

// Shannon entropy of a byte plane's values, bits per byte (8: as random as bytes get).
double plane_entropy(const unsigned char* b, std::size_t n) {
  std::uint32_t h[256] = {};
  for (std::size_t i = 0; i < n; ++i) ++h[b[i]];
  double e = 0.0;
  for (std::uint32_t c : h)
    if (c) {
      const double q = double(c) / double(n);
      e -= q * std::log2(q);
    }
  return e;
}

// Deflate's bits go out least significant first; its Huffman codes most significant first,
// so a code is written bit-reversed.
constexpr std::uint32_t reversed(std::uint32_t code, unsigned len) {
  std::uint32_t r = 0;
  for (unsigned i = 0; i < len; ++i) r |= ((code >> i) & 1u) << (len - 1 - i);
  return r;
}

// The fixed Huffman code of RFC 1951 §3.2.6 as bits ready to write: a literal byte, and a
// match of length 3..258 at distance 1 (its length symbol, extra bits and the distance
// code 0, five zero bits).
struct FixedCode {
  std::uint32_t lit[256] = {};
  std::uint8_t lit_len[256] = {};
  std::uint32_t run[259] = {};
  std::uint8_t run_len[259] = {};
  constexpr FixedCode() {
    for (unsigned v = 0; v < 256; ++v) {
      if (v < 144) {
        lit[v] = reversed(0x30 + v, 8);
        lit_len[v] = 8;
      } else {
        lit[v] = reversed(0x190 + (v - 144), 9);
        lit_len[v] = 9;
      }
    }
    constexpr unsigned base[29] = {3,  4,  5,  6,  7,  8,  9,  10, 11,  13,  15,  17,  19,  23, 27,
                                   31, 35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258};
    constexpr unsigned extra[29] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
    for (unsigned L = 3; L <= 258; ++L) {
      unsigned s = 0;
      while (s + 1 < 29 && base[s + 1] <= L) ++s;  // 258 is symbol 285, never 284 + 31
      const unsigned sym = 257 + s;
      const unsigned len = sym <= 279 ? 7 : 8;
      const std::uint32_t code = sym <= 279 ? reversed(sym - 256, 7) : reversed(0xC0 + (sym - 280), 8);
      run[L] = code | ((L - base[s]) << len);
      run_len[L] = std::uint8_t(len + extra[s] + 5);
    }
  }
};
constexpr FixedCode kFixed{};

// A little bit writer; the caller has made sure of the room (zlib_fast_planes_bound).
struct BitWriter {
  unsigned char* out;
  std::size_t pos = 0;
  std::uint64_t acc = 0;
  unsigned n = 0;
  void put(std::uint32_t bits, unsigned len) {
    acc |= std::uint64_t(bits) << n;
    n += len;
    if (n >= 32) {
      out[pos] = std::uint8_t(acc);
      out[pos + 1] = std::uint8_t(acc >> 8);
      out[pos + 2] = std::uint8_t(acc >> 16);
      out[pos + 3] = std::uint8_t(acc >> 24);
      pos += 4;
      acc >>= 32;
      n -= 32;
    }
  }
  void align() {  // to the next byte boundary, with zero bits
    while (n > 0) {
      out[pos++] = std::uint8_t(acc);
      acc >>= 8;
      n = n >= 8 ? n - 8 : 0;
    }
    acc = 0;
  }
};

// One plane of n bytes as stored blocks (at most 65 535 bytes each).
void stored_plane(BitWriter& w, const unsigned char* a, std::size_t n, bool last) {
  for (std::size_t at = 0; at < n;) {
    const std::size_t len = std::min<std::size_t>(65535, n - at);
    w.put(last && at + len == n ? 1u : 0u, 3);  // BFINAL, BTYPE = 00 (stored)
    w.align();
    w.out[w.pos++] = std::uint8_t(len & 0xff);
    w.out[w.pos++] = std::uint8_t(len >> 8);
    w.out[w.pos++] = std::uint8_t(~len & 0xff);
    w.out[w.pos++] = std::uint8_t((~len >> 8) & 0xff);
    std::memcpy(w.out + w.pos, a + at, len);
    w.pos += len;
    at += len;
  }
}

// The zlib stream's two header bytes, and its Adler-32 of the `bytes` uncompressed bytes
// (RFC 1950; after the deflate data, byte-aligned).
void zlib_header(BitWriter& w) {
  w.out[w.pos++] = 0x78;  // CMF: deflate, 32 KiB window
  w.out[w.pos++] = 0x01;  // FLG: fastest, no dictionary ((0x78 · 256 + 0x01) % 31 == 0)
}
void zlib_trailer(BitWriter& w, const unsigned char* in, std::size_t bytes) {
  w.align();
  const std::uint32_t adler = libdeflate_adler32(1, in, bytes);
  w.out[w.pos++] = std::uint8_t(adler >> 24);
  w.out[w.pos++] = std::uint8_t(adler >> 16);
  w.out[w.pos++] = std::uint8_t(adler >> 8);
  w.out[w.pos++] = std::uint8_t(adler);
}

// One plane of n bytes as a fixed-Huffman block of literals and runs (a run: the byte once,
// then matches at distance 1).
void run_length_plane(BitWriter& w, const unsigned char* a, std::size_t n, bool last) {
  w.put(last ? 3u : 2u, 3);  // BFINAL, BTYPE = 01 (fixed Huffman)
  for (std::size_t i = 0; i < n;) {
    const unsigned char v = a[i];
    if (i + 1 == n || a[i + 1] != v) {  // a literal alone, the common case of a busy plane
      w.put(kFixed.lit[v], kFixed.lit_len[v]);
      ++i;
      continue;
    }
    std::size_t j = i + 2;
    const std::uint64_t pattern = 0x0101010101010101ull * v;
    for (;;) {
      if (j + 8 <= n) {
        std::uint64_t word;
        std::memcpy(&word, a + j, 8);
        const std::uint64_t diff = word ^ pattern;
        if (diff == 0) {
          j += 8;
          continue;
        }
        j += kLittleEndian ? std::size_t(__builtin_ctzll(diff)) / 8 : std::size_t(__builtin_clzll(diff)) / 8;
        break;
      }
      while (j < n && a[j] == v) ++j;
      break;
    }
    w.put(kFixed.lit[v], kFixed.lit_len[v]);
    std::size_t left = j - i - 1;
    for (; left >= 258; left -= 258) w.put(kFixed.run[258], kFixed.run_len[258]);
    if (left >= 3)
      w.put(kFixed.run[left], kFixed.run_len[left]);
    else
      for (; left > 0; --left) w.put(kFixed.lit[v], kFixed.lit_len[v]);
    i = j;
  }
  w.put(0, 7);  // end of block (symbol 256)
}

}  // namespace

// The zlib stream (RFC 1950/1951) of a shuffled chunk of `planes` byte planes of n bytes each,
// as HDF5's deflate filter reads it. The leading planes whose bytes are nearly random (the
// mantissa's low bytes of a measured signal: entropy >= kStoredPlaneEntropy bits per byte,
// which deflate would shrink by a few per cent at most of its cost) go in as stored blocks,
// copied; the rest is deflated by libdeflate as the stream's final part. A raw deflate
// stream is a sequence of blocks, and a stored block ends on a byte boundary, so the two
// parts join into one valid stream. Returns its size, or 0 when `cap` is too small or there is
// nothing to write. (The entropy estimate is biased low on short planes: below about 4 096
// bytes a random plane measures under 7.9 bits and is deflated, which costs only time.)
std::size_t zlib_with_stored_planes(libdeflate_compressor* c, const unsigned char* in, std::size_t n, int planes,
                                    unsigned char* out, std::size_t cap) {
  if (n == 0 || planes <= 0) return 0;
  int stored = 0;
  while (stored < planes && plane_entropy(in + std::size_t(stored) * n, n) >= kStoredPlaneEntropy) ++stored;
  const std::size_t total = n * std::size_t(planes), raw = n * std::size_t(stored);
  // The header, the stored planes with their block headers, then at least the checksum.
  if (cap < 2 + raw + 5 * std::size_t(stored) * (n / 65535 + 1) + 4) return 0;
  BitWriter w{out};
  zlib_header(w);
  for (int p = 0; p < stored; ++p) stored_plane(w, in + std::size_t(p) * n, n, p + 1 == planes);
  if (raw < total) {
    if (w.pos >= cap) return 0;
    const std::size_t d = libdeflate_deflate_compress(c, in + raw, total - raw, out + w.pos, cap - w.pos);
    if (d == 0) return 0;
    w.pos += d;
  }
  if (w.pos + 4 > cap) return 0;
  zlib_trailer(w, in, total);
  return w.pos;
}

std::size_t zlib_fast_planes_bound(std::size_t n, int planes) {
  if (planes <= 0) return 0;
  // Per plane the larger of its two forms (9 bits a byte, or five header bytes per 65 535),
  // plus the 3 header bits and the alignment of each; the zlib header and checksum.
  const std::size_t fixed = (9 * n + 7) / 8 + 2, stored = n + 5 * (n / 65535 + 1) + 1;
  return 2 + std::size_t(planes) * (std::max(fixed, stored) + 8) + 4 + 8;
}

// The zlib stream of `planes` shuffled byte planes of n bytes each, coded plane by plane as
// whichever is smaller of a stored block (a random plane: copied) and a fixed-Huffman block of
// literals and runs of equal bytes (a constant or slowly changing high byte: a run of 258 bytes
// costs 13 bits). No search for matches, no Huffman table to build: a few nanoseconds a byte
// (docs/engine.md). A plane with fewer than n/8 bytes equal to their predecessor is stored
// without trying (its runs could not pay for the fixed code's 8.5 bits a literal).
std::size_t zlib_fast_planes(const unsigned char* in, std::size_t n, int planes, unsigned char* out, std::size_t cap) {
  if (n == 0 || planes <= 0 || cap < zlib_fast_planes_bound(n, planes)) return 0;
  BitWriter w{out};
  zlib_header(w);
  for (int p = 0; p < planes; ++p) {
    const unsigned char* a = in + std::size_t(p) * n;
    const bool last = p + 1 == planes;
    std::size_t equal = 0;
    for (std::size_t i = 1; i < n; ++i) equal += a[i] == a[i - 1];
    if (8 * equal >= n) {
      const BitWriter before = w;
      run_length_plane(w, a, n, last);
      if ((w.pos - before.pos) * 8 + w.n - before.n < 8 * n) continue;
      w = before;  // no smaller than the bytes themselves: stored instead
    }
    stored_plane(w, a, n, last);
  }
  zlib_trailer(w, in, n * std::size_t(planes));
  return w.pos;
}

namespace {

class Hdf5Writer final : public TimeseriesWriter {
 public:
  Hdf5Writer(const std::filesystem::path& file, const Hdf5Options& o) : file_(file), chunk_(o.chunk_rows) {
    if (chunk_ < 1) throw std::invalid_argument("HDF5 chunk_rows must be >= 1");
    if (o.deflate_level < 0 || o.deflate_level > 9)
      throw std::invalid_argument("HDF5 deflate_level " + std::to_string(o.deflate_level) + " is not in 0..9");
    const auto& table = timeseries_table();
    // Chunks are compressed here (level 1: zlib_fast_planes; 2..9: libdeflate, twice zlib's
    // speed, the same zlib stream) and written as they are stored (H5Dwrite_chunk); the file
    // is one HDF5's own shuffle + deflate filters read, by any HDF5 reader.
    if (o.deflate_level > 0 && kLittleEndian) {
      compress_ = true;
      if (o.deflate_level > 1) {
        compressor_.reset(libdeflate_alloc_compressor(o.deflate_level));
        if (!compressor_) throw std::runtime_error("libdeflate: no memory for a compressor");
      }
      planes_.assign(table.size(), std::vector<unsigned char>(chunk_ * 8));
      stage_.resize(kStageRows * table.size());
      for (std::size_t k = 0; k < table.size(); ++k)
        if (table[k].kind == ColumnKind::Integer) integer_columns_.push_back(k);

      // Stored planes, their block headers, then the deflated rest: libdeflate's bound of the
      // whole chunk plus a whole chunk's worth, whatever its bound formula; or the fast code's.
      packed_.resize(std::max(zlib_fast_planes_bound(chunk_, 8),
                              (compressor_ ? libdeflate_deflate_compress_bound(compressor_.get(), chunk_ * 8) : 0) +
                                  chunk_ * 8 + 5 * (chunk_ * 8 / 65535 + 2) + 6));
    }
    if (!compress_) buffer_.assign(table.size(), std::vector<double>(chunk_));
    std::lock_guard<std::mutex> lock(hdf5_lock());
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors come back as exceptions naming the file
    file_id_ = checked(H5Fcreate(file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), "cannot create " + file.string());
    const hsize_t zero = 0, unlimited = H5S_UNLIMITED, chunk = chunk_;
    const hid_t space = H5Screate_simple(1, &zero, &unlimited);
    const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    check(H5Pset_chunk(dcpl, 1, &chunk), "H5Pset_chunk");
    if (o.deflate_level > 0) {
      check(H5Pset_shuffle(dcpl), "H5Pset_shuffle");
      check(H5Pset_deflate(dcpl, unsigned(o.deflate_level)), "H5Pset_deflate");
    }
    // No chunk cache: whole chunks are written as they fill (a cache per column would hold
    // a megabyte each).
    const hid_t dapl = H5Pcreate(H5P_DATASET_ACCESS);
    H5Pset_chunk_cache(dapl, H5D_CHUNK_CACHE_NSLOTS_DEFAULT, 0, H5D_CHUNK_CACHE_W0_DEFAULT);
    for (const TimeseriesColumn& c : table) {
      const hid_t type = c.kind == ColumnKind::Integer ? H5T_STD_I64LE : H5T_IEEE_F64LE;
      const hid_t d = H5Dcreate2(file_id_, c.name.c_str(), type, space, H5P_DEFAULT, dcpl, dapl);
      if (d < 0) break;
      datasets_.push_back(d);
      string_attribute(d, "units", c.unit);
    }
    H5Pclose(dapl);
    H5Pclose(dcpl);
    H5Sclose(space);
    if (datasets_.size() != table.size()) throw std::runtime_error("cannot create the datasets of " + file.string());
    // The root: the column order, the tick and the decimation, and the caller's strings.
    {
      const hid_t t = string_type();
      const hsize_t n = table.size();
      const hid_t s = H5Screate_simple(1, &n, nullptr);
      const hid_t a = checked(H5Acreate2(file_id_, "columns", t, s, H5P_DEFAULT, H5P_DEFAULT), "attribute columns");
      std::vector<const char*> names;
      for (const auto& c : table) names.push_back(c.name.c_str());
      const herr_t rc = H5Awrite(a, t, names.data());
      H5Aclose(a);
      H5Sclose(s);
      H5Tclose(t);
      check(rc, "attribute columns");
    }
    number_attribute(file_id_, "tick_s", o.tick_s);
    number_attribute(file_id_, "decimate", double(o.decimate));
    number_attribute(file_id_, "row_period_s", o.tick_s * double(o.decimate));
    for (const auto& [k, v] : o.attributes) string_attribute(file_id_, k, v);
  }

  ~Hdf5Writer() override {
    std::lock_guard<std::mutex> lock(hdf5_lock());
    close_ids();
  }
  Hdf5Writer(const Hdf5Writer&) = delete;
  Hdf5Writer& operator=(const Hdf5Writer&) = delete;

  void write(const double* row) override {
    if (file_id_ < 0) throw std::logic_error("writing a row to " + file_.string() + " after close()");
    if (!compress_) {
      for (std::size_t k = 0; k < buffer_.size(); ++k) buffer_[k][filled_] = row[k];
      if (++filled_ == chunk_) flush();
      return;
    }
    // Compressed: rows gather, column by column, in a stage of 64 (36 KB, in cache), whose
    // columns then go to their byte planes 16 rows at a time (the shuffle, done as the rows
    // come; 64 rows fill a cache line of each plane at once).
    const std::size_t width = planes_.size(), at = staged_;
    double* stage = stage_.data();
    for (std::size_t k = 0; k < width; ++k) stage[k * kStageRows + at] = row[k];
    for (std::size_t k : integer_columns_) {  // int64 in the file (codes and flags: whole numbers), as H5Dwrite converts them
      const std::int64_t v = to_int64(row[k]);
      std::memcpy(&stage[k * kStageRows + at], &v, 8);
    }
    ++filled_;
    if (++staged_ == kStageRows || filled_ == chunk_) unstage();
    if (filled_ == chunk_) flush();
  }

  void close() override {
    flush();
    std::lock_guard<std::mutex> lock(hdf5_lock());
    const bool ok = close_ids();
    if (!ok) throw std::runtime_error("writing " + file_.string() + " failed");
  }

 private:
  void flush() {
    if (filled_ == 0) return;
    if (compress_) return flush_compressed();
    std::lock_guard<std::mutex> lock(hdf5_lock());
    const hsize_t start = written_, count = filled_, total = written_ + filled_;
    const hid_t mem = H5Screate_simple(1, &count, nullptr);
    bool ok = true;
    for (std::size_t k = 0; k < datasets_.size() && ok; ++k) {
      ok = H5Dset_extent(datasets_[k], &total) >= 0;
      const hid_t fs = H5Dget_space(datasets_[k]);
      ok = ok && fs >= 0 && H5Sselect_hyperslab(fs, H5S_SELECT_SET, &start, nullptr, &count, nullptr) >= 0;
      ok = ok && H5Dwrite(datasets_[k], H5T_NATIVE_DOUBLE, mem, fs, H5P_DEFAULT, buffer_[k].data()) >= 0;
      if (fs >= 0) H5Sclose(fs);
    }
    H5Sclose(mem);
    if (!ok) throw std::runtime_error("writing " + file_.string() + " failed (disk full?)");
    written_ = total;
    filled_ = 0;
  }

  // The staged rows to the byte planes of their columns.
  void unstage() {
    const std::size_t width = planes_.size(), base = filled_ - staged_, n = chunk_;  // locals: the stores below may alias members
    const std::size_t blocks = staged_ / 16;
    const unsigned char* stage = reinterpret_cast<const unsigned char*>(stage_.data());
    std::vector<unsigned char>* planes = planes_.data();
    for (std::size_t k = 0; k < width; ++k) {
      const unsigned char* col = stage + k * kStageRows * 8;
      unsigned char* p = planes[k].data() + base;
      for (std::size_t b = 0; b < blocks; ++b) planes_of_16(col + 128 * b, p + 16 * b, n);
      for (std::size_t i = 16 * blocks; i < staged_; ++i)  // the last rows of a run or chunk
        for (std::size_t j = 0; j < 8; ++j) p[j * n + i] = col[8 * i + j];
    }
    staged_ = 0;
  }

  // A chunk of every column: shuffled and compressed here (outside the HDF5 lock, so parallel
  // reports compress in parallel), then stored as it is. The last chunk of a run is padded
  // with zeros: HDF5 stores an edge chunk whole, and its rows past the extent are never read.
  void flush_compressed() {
    if (staged_ > 0) unstage();
    const hsize_t start = written_, total = written_ + filled_;
    bool ok = true;
    for (std::size_t k = 0; k < datasets_.size() && ok; ++k) {
      unsigned char* planes = planes_[k].data();
      if (filled_ < chunk_)
        for (std::size_t j = 0; j < 8; ++j) std::memset(planes + j * chunk_ + filled_, 0, chunk_ - filled_);
      const std::size_t n =
          compressor_ ? zlib_with_stored_planes(compressor_.get(), planes, chunk_, 8, packed_.data(), packed_.size())
                      : zlib_fast_planes(planes, chunk_, 8, packed_.data(), packed_.size());
      ok = n > 0;
      std::lock_guard<std::mutex> lock(hdf5_lock());
      ok = ok && H5Dset_extent(datasets_[k], &total) >= 0;
      ok = ok && H5Dwrite_chunk(datasets_[k], H5P_DEFAULT, 0u, &start, n, packed_.data()) >= 0;
    }
    if (!ok) throw std::runtime_error("writing " + file_.string() + " failed (disk full?)");
    written_ = total;
    filled_ = 0;
  }

  bool close_ids() {
    bool ok = true;
    for (hid_t d : datasets_) ok = H5Dclose(d) >= 0 && ok;
    datasets_.clear();
    if (file_id_ >= 0) ok = H5Fclose(file_id_) >= 0 && ok;
    file_id_ = -1;
    return ok;
  }

  std::filesystem::path file_;
  std::size_t chunk_;
  hid_t file_id_ = -1;
  std::vector<hid_t> datasets_;
  std::vector<std::vector<double>> buffer_;  // per column, one chunk
  struct FreeCompressor {
    void operator()(libdeflate_compressor* c) const noexcept { libdeflate_free_compressor(c); }
  };
  bool compress_ = false;  // chunks compressed here (else no filters: level 0, or a big-endian host's HDF5 filters)
  std::unique_ptr<libdeflate_compressor, FreeCompressor> compressor_;  // levels 2..9; none: zlib_fast_planes
  // Compressed: per column one chunk's eight byte planes (HDF5's shuffle order), the stage of
  // up to kStageRows rows (integer columns as int64 bits) and the coded chunk.
  std::vector<std::vector<unsigned char>> planes_;
  std::vector<double> stage_;  // column by column, kStageRows rows each
  std::vector<std::size_t> integer_columns_;
  std::size_t staged_ = 0;
  std::vector<unsigned char> packed_;
  std::size_t filled_ = 0;
  hsize_t written_ = 0;
};

}  // namespace

std::unique_ptr<TimeseriesWriter> make_hdf5_timeseries_writer(const std::filesystem::path& file,
                                                              const Hdf5Options& options) {
  return std::make_unique<Hdf5Writer>(file, options);
}

}  // namespace motioncue::report
