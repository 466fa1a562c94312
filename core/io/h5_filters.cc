#include "core/io/h5_filters.h"

#include <dlfcn.h>
#include <hdf5.h>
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

size_t CheckedLzf(unsigned flags, size_t cd_nelmts, const unsigned cd_values[], size_t nbytes,
                  size_t* buf_size, void** buf) {
  return CheckDecoded(kH5FilterLzf, flags, LzfFilter(flags, cd_nelmts, cd_values, nbytes, buf_size, buf));
}

const H5Z_class2_t kLzfClass = {H5Z_CLASS_T_VERS,
                                static_cast<H5Z_filter_t>(kH5FilterLzf),
                                1,
                                1,
                                "lzf (evtrack, liblzf)",
                                nullptr,
                                nullptr,
                                CheckedLzf};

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

template <int kIndex, H5Z_filter_t kId>
size_t CheckedBuiltin(unsigned flags, size_t cd_nelmts, const unsigned cd_values[], size_t nbytes,
                      size_t* buf_size, void** buf) {
  return CheckDecoded(kId, flags,
                      g_original[kIndex]->filter(flags, cd_nelmts, cd_values, nbytes, buf_size, buf));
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
    wrapped[1].filter = CheckedBuiltin<1, H5Z_FILTER_SHUFFLE>;
    wrapped[2].filter = CheckedBuiltin<2, H5Z_FILTER_FLETCHER32>;
    bool ok = true;
    for (const H5Z_class2_t& c : wrapped) ok = reg(&c) >= 0 && ok;
    g_check_active = ok;
  });
}

constexpr size_t kMaxReadChunkBytes = size_t{1} << 30;

}  // namespace

namespace h5 {

int Read(Id ds, Id mem_type, Id mem_space, Id file_space, void* buf) {
  RegisterCheckedBuiltins();
  RegisterLzfFilter();
  ExpectedChunk expect;
  Handle dcpl(H5Dget_create_plist(ds), H5Pclose);
  if (!dcpl.valid()) return -1;
  if (H5Pget_layout(dcpl.get()) == H5D_CHUNKED) {
    Handle space(H5Dget_space(ds), H5Sclose);
    Handle type(H5Dget_type(ds), H5Tclose);
    const int rank = H5Sget_simple_extent_ndims(space.get());
    if (rank <= 0 || rank > H5S_MAX_RANK || !type.valid()) return -1;
    hsize_t chunk[H5S_MAX_RANK], dims[H5S_MAX_RANK], maxdims[H5S_MAX_RANK];
    if (H5Pget_chunk(dcpl.get(), rank, chunk) != rank ||
        H5Sget_simple_extent_dims(space.get(), dims, maxdims) != rank)
      return -1;
    size_t bytes = H5Tget_size(type.get());
    for (int k = 0; k < rank; ++k) {
      // HDF5 refuses to create a chunk larger than a fixed maximum dimension.
      // nor a dataset larger than its maximum dimensions.
      if (chunk[k] == 0 || (maxdims[k] != H5S_UNLIMITED && (chunk[k] > maxdims[k] || dims[k] > maxdims[k])))
        return -1;
      if (bytes > kMaxReadChunkBytes / chunk[k]) return -1;
      bytes *= chunk[k];
    }
    if (bytes == 0 || bytes > kMaxReadChunkBytes) return -1;
    if (H5Pget_nfilters(dcpl.get()) > 0) {
      unsigned fl = 0, config = 0;
      size_t nelmts = 0;
      expect.head = H5Pget_filter2(dcpl.get(), 0, &fl, &nelmts, nullptr, 0, nullptr, &config);
      expect.bytes = bytes;
    }
  }
  const ExpectedChunk saved = t_expected;
  t_expected = expect;
  const herr_t r = H5Dread(ds, mem_type, mem_space, file_space, H5P_DEFAULT, buf);
  t_expected = saved;
  return r;
}

bool ChunkCheckActive() {
  RegisterCheckedBuiltins();
  return g_check_active;
}

}  // namespace h5

bool RegisterLzfFilter() {
  static std::once_flag once;
  std::call_once(once, [] {
    h5::SilenceErrors();
    H5Zregister(&kLzfClass);
  });
  return H5Zfilter_avail(kH5FilterLzf) > 0;
}

void EnsureEventFilters() {
  RegisterLzfFilter();
  EnsureBloscPlugin();
}

std::string H5FilterPackage(unsigned id) {
  switch (id) {
    case 32000:
      return "liblzf-dev (evtrack registers LZF itself when built with it), or hdf5-plugin-lzf";
    case 32001:
      return "hdf5-filter-plugin-blosc-serial";
    case 307:
    case 32004:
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
