#include "core/io/h5_filters.h"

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

const H5Z_class2_t kLzfClass = {H5Z_CLASS_T_VERS,
                                static_cast<H5Z_filter_t>(kH5FilterLzf),
                                1,
                                1,
                                "lzf (evtrack, liblzf)",
                                nullptr,
                                nullptr,
                                LzfFilter};

}  // namespace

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
