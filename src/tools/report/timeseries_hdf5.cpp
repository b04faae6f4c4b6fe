// timeseries.h5: one chunked, compressed 1-D dataset per column (docs/replay.md).
#include <hdf5.h>
#include <libdeflate.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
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

// HDF5's shuffle filter: byte j of element i goes to j * n + i (the planes of equal
// significance together, which deflate then finds runs in).
void shuffle8(const unsigned char* in, std::size_t n, unsigned char* out) {
  for (std::size_t j = 0; j < 8; ++j)
    for (std::size_t i = 0; i < n; ++i) out[j * n + i] = in[i * 8 + j];
}

constexpr bool kLittleEndian = __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__;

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
  if (cap < 6) return 0;
  std::size_t w = 0;
  out[w++] = 0x78;  // CMF: deflate, 32 KiB window
  out[w++] = 0x01;  // FLG: fastest, no dictionary ((0x78 · 256 + 0x01) % 31 == 0)
  for (std::size_t at = 0; at < raw;) {
    const std::size_t len = std::min<std::size_t>(65535, raw - at);
    const bool last = at + len == raw && raw == total;
    if (w + 5 + len > cap) return 0;
    out[w++] = last ? 0x01 : 0x00;  // BFINAL, BTYPE = 00 (stored), padded to the byte
    out[w++] = std::uint8_t(len & 0xff);
    out[w++] = std::uint8_t(len >> 8);
    out[w++] = std::uint8_t(~len & 0xff);
    out[w++] = std::uint8_t((~len >> 8) & 0xff);
    std::memcpy(out + w, in + at, len);
    w += len;
    at += len;
  }
  if (raw < total) {
    if (w >= cap) return 0;
    const std::size_t d = libdeflate_deflate_compress(c, in + raw, total - raw, out + w, cap - w);
    if (d == 0) return 0;
    w += d;
  }
  if (w + 4 > cap) return 0;
  const std::uint32_t a = libdeflate_adler32(1, in, total);
  out[w++] = std::uint8_t(a >> 24);
  out[w++] = std::uint8_t(a >> 16);
  out[w++] = std::uint8_t(a >> 8);
  out[w++] = std::uint8_t(a);
  return w;
}

namespace {

class Hdf5Writer final : public TimeseriesWriter {
 public:
  Hdf5Writer(const std::filesystem::path& file, const Hdf5Options& o) : file_(file), chunk_(o.chunk_rows) {
    if (chunk_ < 1) throw std::invalid_argument("HDF5 chunk_rows must be >= 1");
    if (o.deflate_level < 0 || o.deflate_level > 9)
      throw std::invalid_argument("HDF5 deflate_level " + std::to_string(o.deflate_level) + " is not in 0..9");
    const auto& table = timeseries_table();
    buffer_.assign(table.size(), std::vector<double>(chunk_));
    // Full chunks are compressed here with libdeflate (twice zlib's speed at level 1, the same
    // zlib stream) and written as they are stored (H5Dwrite_chunk); the file is the one
    // HDF5's own shuffle + deflate filters would write, read by any HDF5 reader.
    if (o.deflate_level > 0 && kLittleEndian) {
      compressor_.reset(libdeflate_alloc_compressor(o.deflate_level));
      if (!compressor_) throw std::runtime_error("libdeflate: no memory for a compressor");
      shuffled_.resize(chunk_ * 8);
      // Stored planes, their block headers, then the deflated rest: libdeflate's bound of the
      // whole chunk plus a whole chunk's worth, whatever its bound formula.
      packed_.resize(libdeflate_deflate_compress_bound(compressor_.get(), chunk_ * 8) + chunk_ * 8 +
                     5 * (chunk_ * 8 / 65535 + 2) + 6);
      as_integers_.resize(chunk_);
    }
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
    for (std::size_t k = 0; k < buffer_.size(); ++k) buffer_[k][filled_] = row[k];
    if (++filled_ == chunk_) flush();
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
    if (filled_ == chunk_ && compressor_) return flush_compressed();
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

  // A full chunk of every column: shuffled and deflated here (outside the HDF5 lock, so
  // parallel reports compress in parallel), then stored as it is.
  void flush_compressed() {
    const hsize_t start = written_, total = written_ + chunk_;
    bool ok = true;
    const auto& table = timeseries_table();
    for (std::size_t k = 0; k < datasets_.size() && ok; ++k) {
      const unsigned char* bytes = reinterpret_cast<const unsigned char*>(buffer_[k].data());
      if (table[k].kind == ColumnKind::Integer) {  // int64 in the file (codes and flags: whole numbers), as H5Dwrite converts them
        for (std::size_t i = 0; i < chunk_; ++i) as_integers_[i] = static_cast<std::int64_t>(buffer_[k][i]);
        bytes = reinterpret_cast<const unsigned char*>(as_integers_.data());
      }
      shuffle8(bytes, chunk_, shuffled_.data());
      const std::size_t n = zlib_with_stored_planes(compressor_.get(), shuffled_.data(), chunk_, 8, packed_.data(), packed_.size());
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
  std::unique_ptr<libdeflate_compressor, FreeCompressor> compressor_;  // none: HDF5's own filters (or none at level 0)
  std::vector<unsigned char> shuffled_, packed_;
  std::vector<std::int64_t> as_integers_;
  std::size_t filled_ = 0;
  hsize_t written_ = 0;
};

}  // namespace

std::unique_ptr<TimeseriesWriter> make_hdf5_timeseries_writer(const std::filesystem::path& file,
                                                              const Hdf5Options& options) {
  return std::make_unique<Hdf5Writer>(file, options);
}

}  // namespace motioncue::report
