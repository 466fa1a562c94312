#include "core/io/h5_unknown.h"

#include <hdf5.h>

#include <cstring>
#include <fstream>
#include <vector>

#include "core/io/h5_events.h"
#include "core/io/sequence.h"

namespace evtrack {
namespace {

constexpr unsigned char kSignature[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};

herr_t CollectName(hid_t, const char* name, const H5L_info_t*, void* data) {
  auto* names = static_cast<std::vector<std::string>*>(data);
  if (names->size() < 12) names->push_back(name);
  return 0;
}

Status OpenUnknownHdf5(const std::string& path, const SequenceOpenOptions&, std::unique_ptr<Sequence>*) {
  std::ifstream f(path, std::ios::binary | std::ios::ate);
  const uint64_t size = f ? static_cast<uint64_t>(f.tellg()) : 0;
  uint64_t eof = 0;
  EVTRACK_RETURN_IF_ERROR(ReadHdf5EndOfFileAddress(path, &eof));
  if (eof > size)
    return Status::Error(path + ": truncated HDF5 file: its superblock puts the end of the file at byte " +
                         std::to_string(eof) + ", but the file ends at byte " + std::to_string(size));
  h5::Handle file;
  EVTRACK_RETURN_IF_ERROR(h5::OpenFileReadOnly(path, &file));
  std::vector<std::string> names;
  H5Literate(file.get(), H5_INDEX_NAME, H5_ITER_NATIVE, nullptr, &CollectName, &names);
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  return Status::Error(path +
                       ": an HDF5 file of no known layout (M3ED: prophesee/left/{x,y,t,p}; TUM-VIE: "
                       "events/{x,y,t,p} without t_offset; DSEC: events/{x,y,t,p} with t_offset; MVSEC: "
                       "davis/left/events); its top-level objects: " +
                       (list.empty() ? std::string("none") : list));
}

uint64_t LittleEndian(const unsigned char* p, int bytes) {
  uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

}  // namespace

bool HasHdf5Signature(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  unsigned char sig[8];
  return f.read(reinterpret_cast<char*>(sig), 8) && std::memcmp(sig, kSignature, 8) == 0;
}

Status ReadHdf5EndOfFileAddress(const std::string& path, uint64_t* eof_address) {
  std::ifstream f(path, std::ios::binary);
  unsigned char b[64] = {0};
  f.read(reinterpret_cast<char*>(b), sizeof(b));
  const size_t got = static_cast<size_t>(f.gcount());
  if (got < 9 || std::memcmp(b, kSignature, 8) != 0)
    return Status::Error(path + ": no HDF5 signature at byte 0");
  const int version = b[8];
  // Versions 0/1: size of offsets at byte 13, base address at 24 (v0) or 28
  // (v1), then free-space, end-of-file addresses. Versions 2/3: size of
  // offsets at byte 9, base address at 12, then extension, end-of-file.
  size_t offsets_at, base_at;
  if (version == 0 || version == 1) {
    offsets_at = 13;
    base_at = version == 0 ? 24 : 28;
  } else if (version == 2 || version == 3) {
    offsets_at = 9;
    base_at = 12;
  } else {
    return Status::Error(path + ": HDF5 superblock version " + std::to_string(version) +
                         " at byte 8 is not one evtrack knows (0..3)");
  }
  if (got <= offsets_at)
    return Status::Error(path + ": truncated HDF5 superblock (ends at byte " + std::to_string(got) + ")");
  const int o = b[offsets_at];
  if (o != 2 && o != 4 && o != 8)
    return Status::Error(path + ": HDF5 superblock: size of offsets " + std::to_string(o) + " at byte " +
                         std::to_string(offsets_at) + " is not 2, 4 or 8");
  const size_t eof_at = base_at + 2 * static_cast<size_t>(o);
  if (got < eof_at + o)
    return Status::Error(path + ": truncated HDF5 superblock (ends at byte " + std::to_string(got) +
                         ", the end-of-file address is at byte " + std::to_string(eof_at) + ")");
  *eof_address = LittleEndian(b + base_at, o) + LittleEndian(b + eof_at, o);
  return Status::Ok();
}

void RegisterUnknownHdf5Format() {
  RegisterSequenceFormat(
      "hdf5", [](const std::string& p) { return HasHdf5Signature(p); }, &OpenUnknownHdf5);
}

}  // namespace evtrack
