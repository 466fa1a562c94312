#include "core/io/h5_filters.h"

#include <dlfcn.h>
#include <hdf5.h>
#include <lz4.h>
#include <lzf.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <mutex>

#include "core/io/dsec.h"

namespace evtrack {

namespace {

// The chunk size the read in progress on this thread expects from the filter
// at the head of its dataset's pipeline (h5::Read sets it; id -1: no check).
struct ExpectedChunk {
  H5Z_filter_t head = -1;
  size_t bytes = 0;
};
thread_local ExpectedChunk t_expected;

// A decoded chunk (REVERSE) from the pipeline's head filter must be the whole
// chunk; 0 (failure) otherwise.
size_t CheckDecoded(H5Z_filter_t id, unsigned flags, size_t n) {
  if (n != 0 && (flags & H5Z_FLAG_REVERSE) && t_expected.head == id && n != t_expected.bytes) return 0;
  return n;
}

// Largest chunk the filter will inflate to (a damaged chunk must not make it
// allocate without bound).
constexpr size_t kMaxChunkBytes = size_t{1} << 30;

size_t LzfFilter(unsigned flags, size_t cd_nelmts, const unsigned cd_values[], size_t nbytes,
                 size_t* buf_size, void** buf) {
  if (!(flags & H5Z_FLAG_REVERSE)) {
    // Compress; 0 = "did not help" (the filter is optional: stored raw).
    void* out = std::malloc(nbytes);
    if (!out) return 0;
    const unsigned n = lzf_compress(*buf, static_cast<unsigned>(nbytes), out, static_cast<unsigned>(nbytes));
    if (n == 0) {
      std::free(out);
      return 0;
    }
    std::free(*buf);
    *buf = out;
    *buf_size = nbytes;
    return n;
  }
  size_t out_size = cd_nelmts >= 3 && cd_values[2] != 0 ? cd_values[2] : *buf_size;
  for (;;) {
    void* out = std::malloc(out_size);
    if (!out) return 0;
    errno = 0;
    const unsigned n =
        lzf_decompress(*buf, static_cast<unsigned>(nbytes), out, static_cast<unsigned>(out_size));
    if (n != 0) {
      std::free(*buf);
      *buf = out;
      *buf_size = out_size;
      return n;
    }
    std::free(out);
    if (errno != E2BIG || out_size >= kMaxChunkBytes) return 0;  // corrupt data
    out_size = std::min(kMaxChunkBytes, out_size + std::max<size_t>(*buf_size, 4096));
  }
}

// The LZ4 stream of HDF5's registered filter 32004 (the HDF Group's
// hdf5_plugins H5Zlz4.c, also h5py's hdf5plugin): an 8-byte big-endian
// decoded size, a 4-byte big-endian block size (cd_values[0], 0: 1 GiB),
// then per block its 4-byte big-endian compressed size and the LZ4 block; a
// block LZ4 does not shrink is stored raw (its size equals the block size).
constexpr size_t kLz4DefaultBlock = size_t{1} << 30;

void PutBigEndian(uint64_t v, int bytes, uint8_t* out) {
  for (int i = bytes - 1; i >= 0; --i, v >>= 8) out[i] = static_cast<uint8_t>(v);
}
uint64_t GetBigEndian(const uint8_t* in, int bytes) {
  uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v = (v << 8) | in[i];
  return v;
}

size_t Lz4Filter(unsigned flags, size_t cd_nelmts, const unsigned cd_values[], size_t nbytes,
                 size_t* buf_size, void** buf) {
  const uint8_t* in = static_cast<const uint8_t*>(*buf);
  if (!(flags & H5Z_FLAG_REVERSE)) {
    if (nbytes == 0 || nbytes > kMaxChunkBytes) return 0;
    const size_t block =
        std::min(nbytes, cd_nelmts > 0 && cd_values[0] > 0 ? size_t{cd_values[0]} : kLz4DefaultBlock);
    const size_t blocks = (nbytes + block - 1) / block;
    const size_t bound = 12 + blocks * (4 + static_cast<size_t>(LZ4_compressBound(static_cast<int>(block))));
    uint8_t* out = static_cast<uint8_t*>(std::malloc(bound));
    if (!out) return 0;
    PutBigEndian(nbytes, 8, out);
    PutBigEndian(block, 4, out + 8);
    size_t pos = 12;
    for (size_t done = 0; done < nbytes; done += block) {
      const int b = static_cast<int>(std::min(block, nbytes - done));
      int c =
          LZ4_compress_default(reinterpret_cast<const char*>(in + done),
                               reinterpret_cast<char*>(out + pos + 4), b, static_cast<int>(bound - pos - 4));
      if (c <= 0 || c >= b) {  // does not shrink: raw
        std::memcpy(out + pos + 4, in + done, static_cast<size_t>(b));
        c = b;
      }
      PutBigEndian(static_cast<uint64_t>(c), 4, out + pos);
      pos += 4 + static_cast<size_t>(c);
    }
    std::free(*buf);
    *buf = out;
    *buf_size = bound;
    return pos;
  }
  // Decode, every size checked against the input and the 1 GiB bound.
  if (nbytes < 12) return 0;
  const uint64_t size = GetBigEndian(in, 8);
  uint64_t block = GetBigEndian(in + 8, 4);
  if (size == 0 || size > kMaxChunkBytes || block == 0) return 0;
  block = std::min(block, size);
  uint8_t* out = static_cast<uint8_t*>(std::malloc(size));
  if (!out) return 0;
  size_t pos = 12;
  for (uint64_t done = 0; done < size; done += block) {
    const uint64_t b = std::min(block, size - done);
    bool ok = nbytes - pos >= 4;  // pos <= nbytes here
    const uint64_t c = ok ? GetBigEndian(in + pos, 4) : 0;
    pos += ok ? 4 : 0;
    ok = ok && c <= nbytes - pos;
    if (ok && c == b)
      std::memcpy(out + done, in + pos, b);
    else if (ok)
      ok = LZ4_decompress_safe(reinterpret_cast<const char*>(in + pos), reinterpret_cast<char*>(out + done),
                               static_cast<int>(c), static_cast<int>(b)) == static_cast<int>(b);
    if (!ok) {
      std::free(out);
      return 0;
    }
    pos += c;
  }
  std::free(*buf);
  *buf = out;
  *buf_size = size;
  return size;
}

// evtrack's own filters, with the decoded-size check.
template <H5Z_filter_t kId, H5Z_func_t kFilter>
size_t CheckedOwn(unsigned flags, size_t cd_nelmts, const unsigned cd_values[], size_t nbytes,
                  size_t* buf_size, void** buf) {
  return CheckDecoded(kId, flags, kFilter(flags, cd_nelmts, cd_values, nbytes, buf_size, buf));
}

constexpr H5Z_class2_t OwnClass(unsigned id, const char* name, H5Z_func_t filter) {
  return {H5Z_CLASS_T_VERS, static_cast<H5Z_filter_t>(id), 1, 1, name, nullptr, nullptr, filter};
}
const H5Z_class2_t kLzfClass =
    OwnClass(kH5FilterLzf, "lzf (evtrack, liblzf)", CheckedOwn<kH5FilterLzf, LzfFilter>);
const H5Z_class2_t kLz4Class =
    OwnClass(kH5FilterLz4, "lz4 (evtrack, liblz4)", CheckedOwn<kH5FilterLz4, Lz4Filter>);

// Registers `c` once; true once its filter is available.
bool RegisterOwn(const H5Z_class2_t& c, std::once_flag* once) {
  std::call_once(*once, [&c] {
    h5::SilenceErrors();
    H5Zregister(&c);
  });
  return H5Zfilter_avail(c.id) > 0;
}

// libhdf5's own deflate, shuffle and fletcher32, re-registered under their
// ids with the filter function wrapped by CheckDecoded; everything else of each
// class (can_apply, set_local, name) is libhdf5's. H5Zregister refuses to
// replace a predefined filter, so this uses libhdf5's internal H5Z_register
// and the classes H5Z_DEFLATE, H5Z_SHUFFLE, H5Z_FLETCHER32 (exported by every
// libhdf5 since 1.8.7, declared only in its private headers), looked up at run
// time: a libhdf5 without them reads without the check (ChunkCheckActive()
// says so, a test asserts it on the machines we support).
using H5ZRegisterFn = herr_t (*)(const H5Z_class2_t*);
const H5Z_class2_t* g_original[3] = {nullptr, nullptr, nullptr};  // deflate, shuffle, fletcher32
bool g_check_active = false;

// Decoding (un-shuffling) HDF5's byte shuffle, the same result as libhdf5's
// H5Z__filter_shuffle (byte b of element j was stored at b * n + j; the
// nbytes % size bytes left over follow unchanged), in loops the compiler
// vectorises for the element sizes of evtrack's files; libhdf5's own code
// for the others. 0 if the output cannot be allocated.
// Element j assembled from its bytes as a little-endian word (the compiler
// vectorises the shifts; byte order checked where it is called).
template <typename Word>
void Unshuffle(const uint8_t* __restrict in, size_t n, Word* __restrict out) {
  constexpr int kSize = sizeof(Word);
  for (size_t j = 0; j < n; ++j) {
    Word w = 0;
    for (int b = 0; b < kSize; ++b) w |= static_cast<Word>(in[b * n + j]) << (8 * b);
    out[j] = w;
  }
}

size_t FastUnshuffle(unsigned flags, size_t cd_nelmts, const unsigned cd_values[], size_t nbytes,
                     size_t* buf_size, void** buf) {
  const size_t size = cd_nelmts > 0 ? cd_values[0] : 0;
  const size_t n = size > 0 ? nbytes / size : 0;
  const bool little_endian = __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__;
  if (!(flags & H5Z_FLAG_REVERSE) || !(size == 2 || size == 4 || size == 8) || n <= 1 || !little_endian)
    return g_original[1]->filter(flags, cd_nelmts, cd_values, nbytes, buf_size, buf);
  uint8_t* out = static_cast<uint8_t*>(std::malloc(nbytes));  // malloc: aligned for any word
  if (!out) return 0;
  const uint8_t* in = static_cast<const uint8_t*>(*buf);
  if (size == 2) Unshuffle(in, n, reinterpret_cast<uint16_t*>(out));
  if (size == 4) Unshuffle(in, n, reinterpret_cast<uint32_t*>(out));
  if (size == 8) Unshuffle(in, n, reinterpret_cast<uint64_t*>(out));
  std::memcpy(out + n * size, in + n * size, nbytes - n * size);
  std::free(*buf);
  *buf = out;
  *buf_size = nbytes;
  return nbytes;
}

template <int kIndex, H5Z_filter_t kId>
size_t CheckedBuiltin(unsigned flags, size_t cd_nelmts, const unsigned cd_values[], size_t nbytes,
                      size_t* buf_size, void** buf) {
  return CheckDecoded(kId, flags,
                      g_original[kIndex]->filter(flags, cd_nelmts, cd_values, nbytes, buf_size, buf));
}

size_t CheckedShuffle(unsigned flags, size_t cd_nelmts, const unsigned cd_values[], size_t nbytes,
                      size_t* buf_size, void** buf) {
  return CheckDecoded(H5Z_FILTER_SHUFFLE, flags,
                      FastUnshuffle(flags, cd_nelmts, cd_values, nbytes, buf_size, buf));
}

void RegisterCheckedBuiltins() {
  static std::once_flag once;
  std::call_once(once, [] {
    h5::SilenceErrors();
    if (H5open() < 0) return;
    const auto reg = reinterpret_cast<H5ZRegisterFn>(dlsym(RTLD_DEFAULT, "H5Z_register"));
    const char* names[3] = {"H5Z_DEFLATE", "H5Z_SHUFFLE", "H5Z_FLETCHER32"};
    const H5Z_filter_t ids[3] = {H5Z_FILTER_DEFLATE, H5Z_FILTER_SHUFFLE, H5Z_FILTER_FLETCHER32};
    for (int i = 0; i < 3; ++i) {
      g_original[i] = static_cast<const H5Z_class2_t*>(dlsym(RTLD_DEFAULT, names[i]));
      if (!g_original[i] || g_original[i]->id != ids[i] || !g_original[i]->filter) return;
    }
    if (!reg) return;
    static H5Z_class2_t wrapped[3] = {*g_original[0], *g_original[1], *g_original[2]};
    wrapped[0].filter = CheckedBuiltin<0, H5Z_FILTER_DEFLATE>;
    wrapped[1].filter = CheckedShuffle;
    wrapped[2].filter = CheckedBuiltin<2, H5Z_FILTER_FLETCHER32>;
    bool ok = true;
    for (const H5Z_class2_t& c : wrapped) ok = reg(&c) >= 0 && ok;
    g_check_active = ok;
  });
}

constexpr size_t kMaxReadChunkBytes = size_t{1} << 30;

}  // namespace

namespace h5 {

ReadPlan::ReadPlan(Id ds) {
  Handle dcpl(H5Dget_create_plist(ds), H5Pclose);
  if (!dcpl.valid()) return;
  if (H5Pget_layout(dcpl.get()) != H5D_CHUNKED) {
    ok_ = true;
    return;
  }
  Handle space(H5Dget_space(ds), H5Sclose);
  Handle type(H5Dget_type(ds), H5Tclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank <= 0 || rank > H5S_MAX_RANK || !type.valid()) return;
  hsize_t chunk[H5S_MAX_RANK], dims[H5S_MAX_RANK], maxdims[H5S_MAX_RANK];
  if (H5Pget_chunk(dcpl.get(), rank, chunk) != rank ||
      H5Sget_simple_extent_dims(space.get(), dims, maxdims) != rank)
    return;
  size_t bytes = H5Tget_size(type.get());
  uint64_t chunks = 1;
  for (int k = 0; k < rank; ++k) {
    // HDF5 refuses to create a chunk larger than a fixed maximum dimension,
    // nor a dataset larger than its maximum dimensions.
    if (chunk[k] == 0 || (maxdims[k] != H5S_UNLIMITED && (chunk[k] > maxdims[k] || dims[k] > maxdims[k])))
      return;
    if (bytes > kMaxReadChunkBytes / chunk[k]) return;
    bytes *= chunk[k];
    const uint64_t along = dims[k] / chunk[k] + (dims[k] % chunk[k] != 0);
    chunks = along != 0 && chunks > kMaxCachedChunks / along ? kMaxCachedChunks + 1 : chunks * along;
    chunk_.push_back(chunk[k]);
    grid_.push_back(along);
  }
  if (bytes == 0 || bytes > kMaxReadChunkBytes) return;
  chunk_bytes_ = bytes;
  {
    Handle f(H5Iget_file_id(ds), H5Fclose);
    hsize_t size = 0;
    if (!f.valid() || H5Fget_filesize(f.get(), &size) < 0) return;
    file_bytes_ = size;
  }
  const int nf = H5Pget_nfilters(dcpl.get());
  for (int i = 0; i < nf; ++i) {
    unsigned fl = 0, config = 0;
    size_t nelmts = 0;
    filters_.push_back(static_cast<int>(
        H5Pget_filter2(dcpl.get(), static_cast<unsigned>(i), &fl, &nelmts, nullptr, 0, nullptr, &config)));
  }
  if (chunks <= kMaxCachedChunks) last_filter_.assign(chunks, kUnknown);
  chunked_ = true;
  ok_ = true;
}

uint8_t ReadPlan::ChunkVerdict(Id ds, const uint64_t* coord) {
  size_t index = 0;
  for (size_t k = 0; k < grid_.size(); ++k) index = index * grid_[k] + coord[k];
  if (!last_filter_.empty() && last_filter_[index] != kUnknown) return last_filter_[index];
  hsize_t offset[H5S_MAX_RANK];
  for (size_t k = 0; k < chunk_.size(); ++k) offset[k] = coord[k] * chunk_[k];
  unsigned mask = 0;
  haddr_t addr = HADDR_UNDEF;
  hsize_t size = 0;
  uint8_t v = kBad;
  if (H5Dget_chunk_info_by_coord(ds, offset, &mask, &addr, &size) >= 0) {
    v = kNoDecode;  // not stored (reads as the fill value), or stored unfiltered at its full size
    if (addr != HADDR_UNDEF && (addr > file_bytes_ || size > file_bytes_ - addr)) {
      // Stored past the end of the file: a damaged index, whose size libhdf5
      // would allocate before failing to read it (4 GB: fuzz_h5_depth).
      v = kBad;
    } else if (addr != HADDR_UNDEF) {
      size_t first = 0;  // bit i of the mask: filter i skipped when the chunk was written
      while (first < filters_.size() && first < 32 && (mask >> first & 1u)) ++first;
      if (first < filters_.size())
        v = static_cast<uint8_t>(kFirstFilter + std::min<size_t>(first, 200));
      else if (size != chunk_bytes_)
        v = kBad;
    }
  }
  if (!last_filter_.empty()) last_filter_[index] = v;
  return v;
}

int ReadPlan::Expect(Id ds, Id file_space, int* head) {
  *head = -1;
  // Unfiltered chunks are checked too: each stored one must have the chunk's
  // size. libhdf5 trusts the index's size and allocates it (a damaged index
  // declaring 1.6 GB for a 40-element chunk made H5Dread allocate 1.6 GB:
  // tests/fuzz/regressions/tumvie/oom-hdf5-damaged-chunk-index).
  if (!chunked_) return 0;
  const size_t rank = chunk_.size();
  hsize_t lo[H5S_MAX_RANK], hi[H5S_MAX_RANK];
  if (file_space == H5S_ALL) {
    for (size_t k = 0; k < rank; ++k) {
      lo[k] = 0;
      hi[k] = grid_[k] * chunk_[k] - 1;
    }
    if (std::find(grid_.begin(), grid_.end(), 0) != grid_.end()) return 0;  // empty
  } else {
    const hssize_t n = H5Sget_select_npoints(file_space);
    if (n < 0) return -1;
    if (n == 0) return 0;
    if (H5Sget_select_bounds(file_space, lo, hi) < 0) return -1;
  }
  // Every chunk of the selection's bounding box, row-major.
  uint64_t c[H5S_MAX_RANK], c0[H5S_MAX_RANK], c1[H5S_MAX_RANK];
  for (size_t k = 0; k < rank; ++k) {
    c0[k] = c[k] = lo[k] / chunk_[k];
    c1[k] = std::min<uint64_t>(hi[k] / chunk_[k], grid_[k] - 1);
    if (c0[k] > c1[k]) return -1;
  }
  int last = -1;
  for (;;) {
    const uint8_t v = ChunkVerdict(ds, c);
    if (v == kBad) return -1;
    if (v >= kFirstFilter) {
      const int f = v - kFirstFilter;
      // Chunks of one read decoded last by different filters: the check
      // below is per read, so such a read (a head filter skipped in some
      // chunks only, with more filters behind it) is refused.
      if (last >= 0 && f != last) return -1;
      last = f;
    }
    size_t k = rank;
    while (k > 0 && c[k - 1] == c1[k - 1]) {
      c[k - 1] = c0[k - 1];
      --k;
    }
    if (k == 0) break;
    ++c[k - 1];
  }
  *head = last >= 0 && static_cast<size_t>(last) < filters_.size() ? filters_[last] : -1;
  return 0;
}

int Read(Id ds, ReadPlan* plan, Id mem_type, Id mem_space, Id file_space, void* buf) {
  RegisterCheckedBuiltins();
  RegisterLzfFilter();
  RegisterLz4Filter();
  if (!plan->ok()) return -1;
  ExpectedChunk expect;
  int head = -1;
  if (plan->Expect(ds, file_space, &head) < 0) return -1;
  if (head >= 0) {
    expect.head = head;
    expect.bytes = plan->chunk_bytes();
  }
  const ExpectedChunk saved = t_expected;
  t_expected = expect;
  const herr_t r = H5Dread(ds, mem_type, mem_space, file_space, H5P_DEFAULT, buf);
  t_expected = saved;
  return r;
}

int Read(Id ds, Id mem_type, Id mem_space, Id file_space, void* buf) {
  ReadPlan plan(ds);
  return Read(ds, &plan, mem_type, mem_space, file_space, buf);
}

bool ChunkCheckActive() {
  RegisterCheckedBuiltins();
  return g_check_active;
}

}  // namespace h5

bool RegisterLzfFilter() {
  static std::once_flag once;
  return RegisterOwn(kLzfClass, &once);
}

bool RegisterLz4Filter() {
  static std::once_flag once;
  return RegisterOwn(kLz4Class, &once);
}

void EnsureEventFilters() {
  RegisterLzfFilter();
  RegisterLz4Filter();
  EnsureBloscPlugin();
}

Status AddCodec(h5::Id dcpl, H5Codec codec, size_t element_bytes, int deflate_level,
                const std::string& file) {
  bool ok = element_bytes <= 1 || H5Pset_shuffle(dcpl) >= 0;
  if (codec == H5Codec::kDeflate) {
    ok = ok && H5Pset_deflate(dcpl, static_cast<unsigned>(deflate_level)) >= 0;
  } else {
    const unsigned block[1] = {0};  // one LZ4 block per chunk
    ok = ok && RegisterLz4Filter() &&
         H5Pset_filter(dcpl, static_cast<H5Z_filter_t>(kH5FilterLz4), H5Z_FLAG_OPTIONAL, 1, block) >= 0;
  }
  if (!ok)
    return Status::Error(file + ": HDF5 refuses the " + (codec == H5Codec::kDeflate ? "deflate" : "LZ4") +
                         " filter");
  return Status::Ok();
}

std::string H5FilterPackage(unsigned id) {
  switch (id) {
    case 32000:
      return "liblzf-dev (evtrack registers LZF itself when built with it), or hdf5-plugin-lzf";
    case 32001:
      return "hdf5-filter-plugin-blosc-serial";
    case 32004:
      return "liblz4-dev (evtrack registers LZ4 itself when built with it), or hdf5-filter-plugin";
    case 307:
    case 32008:
      return "hdf5-filter-plugin";
    case 32013:
      return "hdf5-filter-plugin-zfp-serial";
    case 32015:
      return "python3-hdf5plugin (its plugin folder in HDF5_PLUGIN_PATH)";
    case 4:
      return "libhdf5 built with szip (libaec)";
    default:
      return "";
  }
}

Status CheckDatasetFilters(h5::Id ds, const std::string& file, const std::string& name) {
  h5::Handle dcpl(H5Dget_create_plist(ds), H5Pclose);
  if (!dcpl.valid())
    return Status::Error(file + ": dataset '" + name + "': cannot read its creation properties");
  const int n = H5Pget_nfilters(dcpl.get());
  for (int i = 0; i < n; ++i) {
    unsigned flags = 0, config = 0;
    size_t nelmts = 0;
    char fname[256] = {0};
    const H5Z_filter_t id = H5Pget_filter2(dcpl.get(), static_cast<unsigned>(i), &flags, &nelmts, nullptr,
                                           sizeof(fname), fname, &config);
    if (id < 0) continue;
    if (H5Zfilter_avail(id) > 0) continue;
    const std::string pkg = H5FilterPackage(static_cast<unsigned>(id));
    return Status::Error(
        file + ": dataset '" + name + "' is compressed with HDF5 filter " + std::to_string(id) +
        (fname[0] ? std::string(" (") + fname + ")" : std::string()) + ", which is not available: " +
        (pkg.empty() ? std::string("install the plugin that provides it") : "install Debian's " + pkg) +
        " (or point HDF5_PLUGIN_PATH at a folder with the plugin)");
  }
  return Status::Ok();
}

Status LzfFilterForTest(bool decompress, const uint8_t* in, size_t size, unsigned chunk_bytes,
                        std::string* out) {
  void* buf = std::malloc(std::max<size_t>(size, 1));
  if (!buf) return Status::Error("lzf: out of memory");
  std::memcpy(buf, in, size);
  size_t buf_size = size;
  const unsigned cd[3] = {4, 0, chunk_bytes};
  const size_t n = LzfFilter(decompress ? H5Z_FLAG_REVERSE : 0, 3, cd, size, &buf_size, &buf);
  if (n == 0) {
    std::free(buf);
    return Status::Error(decompress ? "lzf: corrupt compressed data" : "lzf: data does not compress");
  }
  out->assign(static_cast<const char*>(buf), n);
  std::free(buf);
  return Status::Ok();
}

}  // namespace evtrack
