#include "core/io/h5_events.h"

#include <hdf5.h>

#include <algorithm>
#include <limits>
#include <type_traits>

#include "core/io/h5_filters.h"
#include "core/io/h5_probe.h"

static_assert(std::is_same<hid_t, int64_t>::value, "HDF5 >= 1.10 (hid_t = int64_t) expected");
static_assert(std::is_same<herr_t, int>::value, "herr_t = int expected");

namespace evtrack {
namespace h5 {

void SilenceErrors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

Status CreateFile(const std::string& path, Handle* file) {
  SilenceErrors();
  hid_t fcpl = H5Pcreate(H5P_FILE_CREATE);
  H5Pset_obj_track_times(fcpl, false);  // root group object header
  const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl, H5P_DEFAULT);
  H5Pclose(fcpl);
  if (f < 0) return Status::Error(path + ": cannot create HDF5 file (folder missing or not writable?)");
  *file = Handle(f, H5Fclose);
  return Status::Ok();
}

Status OpenFileReadOnly(const std::string& path, Handle* file) {
  SilenceErrors();
  htri_t is = H5Fis_hdf5(path.c_str());
  if (is <= 0) return Status::Error(path + ": not an HDF5 file (missing, truncated or damaged)");
  EVTRACK_RETURN_IF_ERROR(ProbeFile(path));  // libhdf5 crashing on it: an error
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return Status::Error(path + ": cannot open HDF5 file (truncated or damaged?)");
  *file = Handle(f, H5Fclose);
  return Status::Ok();
}

Status OpenDataset(Id file, const std::string& file_name, const std::string& name, Handle* ds) {
  // Check each path component so a missing group gives the same clear error.
  std::string prefix;
  size_t pos = 0;
  while (true) {
    const size_t slash = name.find('/', pos);
    prefix = name.substr(0, slash == std::string::npos ? name.size() : slash);
    if (H5Lexists(file, prefix.c_str(), H5P_DEFAULT) <= 0)
      return Status::Error(file_name + ": dataset '" + name + "' is missing");
    if (slash == std::string::npos) break;
    pos = slash + 1;
  }
  const hid_t d = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
  if (d < 0) return Status::Error(file_name + ": '" + name + "' is not a readable dataset");
  *ds = Handle(d, H5Dclose);
  return Status::Ok();
}

Status CheckDataset(Id ds, const std::string& file_name, const std::string& name, bool want_float, int rank,
                    std::vector<uint64_t>* dims) {
  Handle type(H5Dget_type(ds), H5Tclose);
  const H5T_class_t cls = H5Tget_class(type.get());
  if (want_float ? cls != H5T_FLOAT : cls != H5T_INTEGER)
    return Status::Error(file_name + ": dataset '" + name + "' has the wrong type (expected " +
                         (want_float ? "floating point" : "integer") + ")");
  // Any other size is a damaged type message: libhdf5 1.10 converting from,
  // e.g., a 16388-byte float writes past its own buffer (found by tests/fuzz).
  const size_t bytes = H5Tget_size(type.get());
  if (want_float ? (bytes != 4 && bytes != 8) : (bytes != 1 && bytes != 2 && bytes != 4 && bytes != 8))
    return Status::Error(file_name + ": dataset '" + name + "' has a " + std::to_string(bytes) + "-byte " +
                         (want_float ? "floating-point type (expected 4 or 8 bytes)"
                                     : "integer type (expected 1, 2, 4 or 8 bytes)"));
  Handle space(H5Dget_space(ds), H5Sclose);
  const int r = H5Sget_simple_extent_ndims(space.get());
  if (r != rank)
    return Status::Error(file_name + ": dataset '" + name + "' has rank " + std::to_string(r) +
                         ", expected " + std::to_string(rank));
  std::vector<hsize_t> d(std::max(r, 0), 0);
  if (r > 0) H5Sget_simple_extent_dims(space.get(), d.data(), nullptr);
  dims->assign(d.begin(), d.end());
  return Status::Ok();
}

Status CheckStored(Id ds, const std::string& file_name, const std::string& name) {
  Handle space(H5Dget_space(ds), H5Sclose);
  if (H5Sget_simple_extent_npoints(space.get()) <= 0) return Status::Ok();
  H5D_space_status_t st;
  if (H5Dget_space_status(ds, &st) < 0 || st == H5D_SPACE_STATUS_NOT_ALLOCATED)
    return Status::Error(file_name + ": dataset '" + name +
                         "' has no data stored in the file (never written, or the file is damaged)");
  return Status::Ok();
}

Status CheckLoadable(Id ds, const std::string& file_name, const std::string& name, uint64_t elements,
                     uint64_t element_bytes) {
  EVTRACK_RETURN_IF_ERROR(CheckStored(ds, file_name, name));
  // Deflate cannot compress more than ~1032:1, so a dataset declaring far
  // more bytes than it stores is damaged (mostly unwritten chunks).
  const uint64_t stored = H5Dget_storage_size(ds);
  const uint64_t declared = elements * element_bytes;
  if (element_bytes > 0 && elements > (uint64_t{1} << 40) / element_bytes)
    return Status::Error(file_name + ": dataset '" + name + "' declares " + std::to_string(elements) +
                         " elements (too many to load)");
  if (declared > 2048 * stored + (1 << 20))
    return Status::Error(file_name + ": dataset '" + name + "' declares " + std::to_string(declared) +
                         " bytes but stores only " + std::to_string(stored) + " (damaged or truncated file)");
  return Status::Ok();
}

Status ReadRange1D(Id ds, Id mem_type, uint64_t begin, uint64_t count, void* buf,
                   const std::string& file_name, const std::string& name, ReadPlan* plan) {
  if (count == 0) return Status::Ok();
  Handle fspace(H5Dget_space(ds), H5Sclose);
  const hsize_t start[1] = {begin}, cnt[1] = {count};
  if (H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start, nullptr, cnt, nullptr) < 0)
    return Status::Error(file_name + ": dataset '" + name + "': bad range " + std::to_string(begin));
  Handle mspace(H5Screate_simple(1, cnt, nullptr), H5Sclose);
  const int r = plan ? h5::Read(ds, plan, mem_type, mspace.get(), fspace.get(), buf)
                     : h5::Read(ds, mem_type, mspace.get(), fspace.get(), buf);
  if (r < 0)
    return Status::Error(file_name + ": cannot read dataset '" + name + "' at element " +
                         std::to_string(begin) +
                         " (file truncated or damaged, or a compression filter is missing)");
  return Status::Ok();
}

}  // namespace h5

namespace {

constexpr hsize_t kChunk = 65536;
// |t| and |t_offset + t| (us) must stay below this, so that ns fit in int64.
constexpr int64_t kMaxAbsUs = 9000000000000000LL;
constexpr size_t kWriteBuffer = 1 << 18;

Status CreateExtendible(hid_t parent, const std::string& file, const char* name, hid_t file_type,
                        H5Codec codec, h5::Handle* out) {
  const hsize_t dims[1] = {0}, maxdims[1] = {H5S_UNLIMITED}, chunk[1] = {kChunk};
  h5::Handle space(H5Screate_simple(1, dims, maxdims), H5Sclose);
  h5::Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  H5Pset_chunk(dcpl.get(), 1, chunk);
  EVTRACK_RETURN_IF_ERROR(AddCodec(dcpl.get(), codec, H5Tget_size(file_type), 1, file));
  H5Pset_obj_track_times(dcpl.get(), false);
  const hid_t d = H5Dcreate2(parent, name, file_type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT);
  if (d < 0) return Status::Error(file + ": cannot create dataset '" + name + "'");
  *out = h5::Handle(d, H5Dclose);
  return Status::Ok();
}

Status AppendRange(hid_t ds, hid_t mem_type, hsize_t old_n, hsize_t count, const void* buf,
                   const std::string& file, const char* name) {
  if (count == 0) return Status::Ok();
  const hsize_t new_dims[1] = {old_n + count};
  if (H5Dset_extent(ds, new_dims) < 0) return Status::Error(file + ": cannot extend dataset '" + name + "'");
  h5::Handle fspace(H5Dget_space(ds), H5Sclose);
  const hsize_t start[1] = {old_n}, cnt[1] = {count};
  H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start, nullptr, cnt, nullptr);
  h5::Handle mspace(H5Screate_simple(1, cnt, nullptr), H5Sclose);
  if (H5Dwrite(ds, mem_type, mspace.get(), fspace.get(), H5P_DEFAULT, buf) < 0)
    return Status::Error(file + ": cannot write dataset '" + name + "' (disk full?)");
  return Status::Ok();
}

int64_t FloorDiv(int64_t a, int64_t b) { return a / b - ((a % b != 0) && ((a < 0) != (b < 0))); }

}  // namespace

H5EventWriter::~H5EventWriter() {
  if (open_) Close();
}

Status H5EventWriter::Open(const std::string& path, int64_t t_offset_us, H5Codec codec) {
  path_ = path;
  t_offset_us_ = t_offset_us;
  n_ = 0;
  last_t_us_ = 0;
  counts_ = EventCounts();
  ms_to_idx_.clear();
  EVTRACK_RETURN_IF_ERROR(h5::CreateFile(path, &file_));
  h5::Handle gcpl(H5Pcreate(H5P_GROUP_CREATE), H5Pclose);
  H5Pset_obj_track_times(gcpl.get(), false);
  h5::Handle group(H5Gcreate2(file_.get(), "events", H5P_DEFAULT, gcpl.get(), H5P_DEFAULT), H5Gclose);
  if (!group.valid()) return Status::Error(path + ": cannot create group 'events'");
  EVTRACK_RETURN_IF_ERROR(CreateExtendible(group.get(), path, "x", H5T_STD_U16LE, codec, &dx_));
  EVTRACK_RETURN_IF_ERROR(CreateExtendible(group.get(), path, "y", H5T_STD_U16LE, codec, &dy_));
  EVTRACK_RETURN_IF_ERROR(CreateExtendible(group.get(), path, "t", H5T_STD_U32LE, codec, &dt_));
  EVTRACK_RETURN_IF_ERROR(CreateExtendible(group.get(), path, "p", H5T_STD_U8LE, codec, &dp_));
  bx_.clear();
  by_.clear();
  bt_.clear();
  bp_.clear();
  open_ = true;
  return Status::Ok();
}

Status H5EventWriter::Append(const EventView& ev) {
  if (!open_) return Status::Error(path_ + ": writer is not open");
  for (size_t i = 0; i < ev.size; ++i) {
    const int64_t t_us = FloorDiv(ev.t_ns[i], 1000) - t_offset_us_;
    if (t_us < 0 || t_us > static_cast<int64_t>(std::numeric_limits<uint32_t>::max()))
      return Status::Error(path_ + ": event time " + std::to_string(ev.t_ns[i]) +
                           " ns is outside [t_offset, t_offset + 2^32 us)");
    if (t_us < last_t_us_)
      return Status::Error(path_ + ": events are not time-sorted at event " +
                           std::to_string(n_ + bt_.size()));
    last_t_us_ = t_us;
    const uint64_t idx = n_ + bt_.size();
    while (static_cast<int64_t>(ms_to_idx_.size()) * 1000 <= t_us) ms_to_idx_.push_back(idx);
    bx_.push_back(ev.x[i]);
    by_.push_back(ev.y[i]);
    bt_.push_back(static_cast<uint32_t>(t_us));
    bp_.push_back(ev.polarity[i] ? 1 : 0);
    if (ev.polarity[i])
      ++counts_.positive;
    else
      ++counts_.negative;
    ++counts_.total;
    if (bt_.size() >= kWriteBuffer) EVTRACK_RETURN_IF_ERROR(Flush());
  }
  return Status::Ok();
}

Status H5EventWriter::Flush() {
  const hsize_t k = bt_.size();
  EVTRACK_RETURN_IF_ERROR(AppendRange(dx_.get(), H5T_NATIVE_UINT16, n_, k, bx_.data(), path_, "events/x"));
  EVTRACK_RETURN_IF_ERROR(AppendRange(dy_.get(), H5T_NATIVE_UINT16, n_, k, by_.data(), path_, "events/y"));
  EVTRACK_RETURN_IF_ERROR(AppendRange(dt_.get(), H5T_NATIVE_UINT32, n_, k, bt_.data(), path_, "events/t"));
  EVTRACK_RETURN_IF_ERROR(AppendRange(dp_.get(), H5T_NATIVE_UINT8, n_, k, bp_.data(), path_, "events/p"));
  n_ += k;
  bx_.clear();
  by_.clear();
  bt_.clear();
  bp_.clear();
  return Status::Ok();
}

Status H5EventWriter::Close() {
  if (!open_) return Status::Ok();
  open_ = false;
  Status s = Flush();
  // ms_to_idx up to floor(t_last / 1000) + 1, last entry = number of events.
  const int64_t k_last = n_ > 0 ? last_t_us_ / 1000 + 1 : 0;
  while (static_cast<int64_t>(ms_to_idx_.size()) <= k_last) ms_to_idx_.push_back(n_);
  if (s.ok()) {
    h5::Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    H5Pset_obj_track_times(dcpl.get(), false);
    const hsize_t dims[1] = {ms_to_idx_.size()};
    h5::Handle space(H5Screate_simple(1, dims, nullptr), H5Sclose);
    h5::Handle d(H5Dcreate2(file_.get(), "ms_to_idx", H5T_STD_U64LE, space.get(), H5P_DEFAULT, dcpl.get(),
                            H5P_DEFAULT),
                 H5Dclose);
    if (!d.valid() ||
        H5Dwrite(d.get(), H5T_NATIVE_UINT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, ms_to_idx_.data()) < 0)
      s = Status::Error(path_ + ": cannot write dataset 'ms_to_idx'");
    h5::Handle scalar(H5Screate(H5S_SCALAR), H5Sclose);
    h5::Handle o(H5Dcreate2(file_.get(), "t_offset", H5T_STD_I64LE, scalar.get(), H5P_DEFAULT, dcpl.get(),
                            H5P_DEFAULT),
                 H5Dclose);
    if (s.ok() &&
        (!o.valid() || H5Dwrite(o.get(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, &t_offset_us_) < 0))
      s = Status::Error(path_ + ": cannot write dataset 't_offset'");
  }
  dx_.Reset();
  dy_.Reset();
  dt_.Reset();
  dp_.Reset();
  if (file_.valid() && H5Fclose(file_.get()) < 0 && s.ok())
    s = Status::Error(path_ + ": cannot close (disk full?)");
  file_ = h5::Handle();
  return s;
}

Status WriteH5Events(const std::string& path, const EventStream& events, int64_t t_offset_us) {
  if (t_offset_us < 0) t_offset_us = events.empty() ? 0 : FloorDiv(events.t_front_ns(), 1000);
  H5EventWriter w;
  EVTRACK_RETURN_IF_ERROR(w.Open(path, t_offset_us));
  EVTRACK_RETURN_IF_ERROR(w.Append(events.All()));
  return w.Close();
}

// ---------------------------------------------------------------- reader

Status H5EventReader::Open(const std::string& path, const H5EventLayout& layout,
                           std::unique_ptr<H5EventReader>* out) {
  EnsureEventFilters();  // LZF (registered by evtrack), the Blosc plugin folder
  std::unique_ptr<H5EventReader> r(new H5EventReader());
  r->layout_ = layout;
  r->path_ = path;
  EVTRACK_RETURN_IF_ERROR(h5::OpenFileReadOnly(path, &r->file_));
  const hid_t f = r->file_.get();
  std::vector<uint64_t> dims;
  const std::string names[4] = {layout.x, layout.y, layout.t, layout.p};
  h5::Handle* handles[4] = {&r->dx_, &r->dy_, &r->dt_, &r->dp_};
  uint64_t n = 0;
  for (int i = 0; i < 4; ++i) {
    EVTRACK_RETURN_IF_ERROR(h5::OpenDataset(f, path, names[i], handles[i]));
    // A compression filter HDF5 cannot load: named, with its package.
    EVTRACK_RETURN_IF_ERROR(CheckDatasetFilters(handles[i]->get(), path, names[i]));
    EVTRACK_RETURN_IF_ERROR(h5::CheckDataset(handles[i]->get(), path, names[i], false, 1, &dims));
    r->plan_[i] = h5::ReadPlan(handles[i]->get());
    if (i == 2) {
      h5::Handle type(H5Dget_type(handles[i]->get()), H5Tclose);
      r->t_u32_ = H5Tget_size(type.get()) == 4 && H5Tget_sign(type.get()) == H5T_SGN_NONE;
    }
    if (i == 0) n = dims[0];
    if (dims[0] != n)
      return Status::Error(path + ": dataset '" + names[i] + "' has " + std::to_string(dims[0]) +
                           " elements but '" + layout.x + "' has " + std::to_string(n));
  }
  r->n_ = n;
  // t_offset: scalar (or 1-element) integer; absent -> 0.
  if (!layout.t_offset.empty() && H5Lexists(f, layout.t_offset.c_str(), H5P_DEFAULT) > 0) {
    h5::Handle d;
    EVTRACK_RETURN_IF_ERROR(h5::OpenDataset(f, path, layout.t_offset, &d));
    h5::Handle type(H5Dget_type(d.get()), H5Tclose);
    if (H5Tget_class(type.get()) != H5T_INTEGER)
      return Status::Error(path + ": dataset '" + layout.t_offset +
                           "' has the wrong type (expected integer)");
    h5::Handle space(H5Dget_space(d.get()), H5Sclose);
    if (H5Sget_simple_extent_npoints(space.get()) != 1)
      return Status::Error(path + ": dataset '" + layout.t_offset + "' must hold exactly one value");
    int64_t off = 0;
    if (h5::Read(d.get(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, &off) < 0)
      return Status::Error(path + ": cannot read dataset '" + layout.t_offset +
                           "' (file truncated or damaged?)");
    r->t_offset_us_ = off;
  }
  if (r->t_offset_us_ < -kMaxAbsUs || r->t_offset_us_ > kMaxAbsUs)
    return Status::Error(path + ": dataset '" + layout.t_offset + "' = " + std::to_string(r->t_offset_us_) +
                         " us is outside +-" + std::to_string(kMaxAbsUs) + " us");
  if (n > 0) {
    for (int i = 0; i < 4; ++i) EVTRACK_RETURN_IF_ERROR(h5::CheckStored(handles[i]->get(), path, names[i]));
  }
  int64_t t0 = 0, t1 = 0;
  if (n > 0) {
    EVTRACK_RETURN_IF_ERROR(r->ReadT(0, &t0));
    EVTRACK_RETURN_IF_ERROR(r->ReadT(n - 1, &t1));
    if (t1 < t0)
      return Status::Error(path + ": dataset '" + layout.t + "' is not time-sorted (element " +
                           std::to_string(n - 1) + " = " + std::to_string(t1) +
                           " us is before element 0 = " + std::to_string(t0) + " us)");
  }
  r->t_first_ns_ = (r->t_offset_us_ + t0) * 1000;
  r->t_last_ns_ = (r->t_offset_us_ + t1) * 1000;
  if (!layout.ms_to_idx.empty() && H5Lexists(f, layout.ms_to_idx.c_str(), H5P_DEFAULT) > 0) {
    h5::Handle d;
    EVTRACK_RETURN_IF_ERROR(h5::OpenDataset(f, path, layout.ms_to_idx, &d));
    EVTRACK_RETURN_IF_ERROR(h5::CheckDataset(d.get(), path, layout.ms_to_idx, false, 1, &dims));
    EVTRACK_RETURN_IF_ERROR(h5::CheckLoadable(d.get(), path, layout.ms_to_idx, dims[0], 8));
    const uint64_t needed = static_cast<uint64_t>(std::max<int64_t>(0, t1)) / 1000 + 2;
    if (dims[0] > needed + 16)
      return Status::Error(path + ": dataset '" + layout.ms_to_idx + "' has " + std::to_string(dims[0]) +
                           " entries, the events' time span needs " + std::to_string(needed));
    r->ms_to_idx_.resize(dims[0]);
    EVTRACK_RETURN_IF_ERROR(h5::ReadRange1D(d.get(), H5T_NATIVE_UINT64, 0, dims[0], r->ms_to_idx_.data(),
                                            path, layout.ms_to_idx));
    for (size_t k = 0; k < r->ms_to_idx_.size(); ++k) {
      if (r->ms_to_idx_[k] > n || (k > 0 && r->ms_to_idx_[k] < r->ms_to_idx_[k - 1]))
        return Status::Error(path + ": dataset '" + layout.ms_to_idx + "' is inconsistent at entry " +
                             std::to_string(k));
    }
  }
  *out = std::move(r);
  return Status::Ok();
}

Status H5EventReader::ReadTimes(uint64_t begin, uint64_t count, int64_t* t) {
  if (!t_u32_)
    return h5::ReadRange1D(dt_.get(), H5T_NATIVE_INT64, begin, count, t, path_, layout_.t, &plan_[2]);
  // Stored as u32 (DSEC's, and what evtrack writes): read without HDF5's
  // type conversion (its buffer is allocated and zeroed on every read),
  // widened here.
  t32buf_.resize(count);
  EVTRACK_RETURN_IF_ERROR(h5::ReadRange1D(dt_.get(), H5T_NATIVE_UINT32, begin, count, t32buf_.data(), path_,
                                          layout_.t, &plan_[2]));
  for (uint64_t i = 0; i < count; ++i) t[i] = t32buf_[i];
  return Status::Ok();
}

Status H5EventReader::ReadT(uint64_t i, int64_t* t) {
  EVTRACK_RETURN_IF_ERROR(ReadTimes(i, 1, t));
  return CheckT(i, *t);
}

Status H5EventReader::CheckT(uint64_t i, int64_t t) const {
  if (t < -kMaxAbsUs || t > kMaxAbsUs || t_offset_us_ + t < -kMaxAbsUs || t_offset_us_ + t > kMaxAbsUs)
    return Status::Error(path_ + ": dataset '" + layout_.t + "', element " + std::to_string(i) + ": " +
                         std::to_string(t) + " us (+ t_offset) is outside +-" + std::to_string(kMaxAbsUs) +
                         " us");
  return Status::Ok();
}

Status H5EventReader::PeekNextTime(bool* has, int64_t* t_ns) {
  *has = cursor_ < n_;
  if (!*has) return Status::Ok();
  int64_t t = 0;
  EVTRACK_RETURN_IF_ERROR(ReadT(cursor_, &t));
  *t_ns = (t_offset_us_ + t) * 1000;
  return Status::Ok();
}

Status H5EventReader::LowerBound(int64_t t_rel, uint64_t* idx) {
  if (t_rel <= 0 || n_ == 0) {
    *idx = 0;
    return Status::Ok();
  }
  uint64_t lo = 0, hi = n_;
  if (!ms_to_idx_.empty()) {
    const uint64_t k = static_cast<uint64_t>(t_rel / 1000);
    const uint64_t last = ms_to_idx_.size() - 1;
    if (k > last) {
      lo = ms_to_idx_[last];
    } else {
      lo = ms_to_idx_[k];
      if (k + 1 <= last) hi = ms_to_idx_[k + 1];
    }
  }
  // Binary search in [lo, hi), narrowing with single reads, then one block.
  while (hi - lo > 4096) {
    const uint64_t mid = lo + (hi - lo) / 2;
    int64_t t = 0;
    EVTRACK_RETURN_IF_ERROR(ReadT(mid, &t));
    if (t < t_rel)
      lo = mid + 1;
    else
      hi = mid;
  }
  tbuf_.resize(hi - lo);
  EVTRACK_RETURN_IF_ERROR(ReadTimes(lo, hi - lo, tbuf_.data()));
  *idx = lo + (std::lower_bound(tbuf_.begin(), tbuf_.end(), t_rel) - tbuf_.begin());
  return Status::Ok();
}

Status H5EventReader::Seek(int64_t t_ns) {
  // First event with (off + t) * 1000 >= t_ns  <=>  t >= ceil(t_ns / 1000) - off.
  const int64_t t_rel = -FloorDiv(-t_ns, 1000) - t_offset_us_;
  last_t_rel_ = std::numeric_limits<int64_t>::min();
  return LowerBound(t_rel, &cursor_);
}

Status H5EventReader::ReadUntil(int64_t t_end_ns, EventStream* out) {
  if (Done()) return Status::Ok();
  const int64_t t_rel = -FloorDiv(-t_end_ns, 1000) - t_offset_us_;
  uint64_t end = 0;
  EVTRACK_RETURN_IF_ERROR(LowerBound(t_rel, &end));
  if (end <= cursor_) return Status::Ok();
  EVTRACK_RETURN_IF_ERROR(ReadRange(cursor_, end, &last_t_rel_, out));
  cursor_ = end;
  return Status::Ok();
}

Status H5EventReader::ReadIndexRange(uint64_t begin, uint64_t end, EventStream* out) {
  int64_t prev = std::numeric_limits<int64_t>::min();
  return ReadRange(begin, end, &prev, out);
}

Status H5EventReader::ReadRange(uint64_t begin, uint64_t end, int64_t* last_t_rel, EventStream* out) {
  end = std::min(end, n_);
  constexpr uint64_t kBlock = 1 << 20;
  int64_t& prev = *last_t_rel;
  const size_t n0 = out->size();
  for (uint64_t b = begin; b < end; b += kBlock) {
    const uint64_t k = std::min(kBlock, end - b);
    xbuf_.resize(k);
    ybuf_.resize(k);
    tbuf_.resize(k);
    pbuf_.resize(k);
    EVTRACK_RETURN_IF_ERROR(
        h5::ReadRange1D(dx_.get(), H5T_NATIVE_UINT16, b, k, xbuf_.data(), path_, layout_.x, &plan_[0]));
    EVTRACK_RETURN_IF_ERROR(
        h5::ReadRange1D(dy_.get(), H5T_NATIVE_UINT16, b, k, ybuf_.data(), path_, layout_.y, &plan_[1]));
    EVTRACK_RETURN_IF_ERROR(ReadTimes(b, k, tbuf_.data()));
    EVTRACK_RETURN_IF_ERROR(
        h5::ReadRange1D(dp_.get(), H5T_NATIVE_UINT8, b, k, pbuf_.data(), path_, layout_.p, &plan_[3]));
    // The block is sorted (after `prev`) iff no step decreases (a loop the
    // compiler vectorises); then its first and last stamps bound all others,
    // so their range check is every element's. Otherwise the element by
    // element check finds and names the first bad one.
    bool sorted = tbuf_[0] >= prev;
    for (uint64_t i = 1; i < k; ++i) sorted &= tbuf_[i] >= tbuf_[i - 1];
    const bool fast = sorted && CheckT(b, tbuf_[0]).ok() && CheckT(b + k - 1, tbuf_[k - 1]).ok();
    Status bad;
    for (uint64_t i = 0; !fast && bad.ok() && i < k; ++i) {
      const int64_t t = tbuf_[i];
      bad = t < prev ? Status::Error(path_ + ": dataset '" + layout_.t + "' is not time-sorted at element " +
                                     std::to_string(b + i) + " (" + std::to_string(t) + " us after " +
                                     std::to_string(prev) + " us)")
                     : CheckT(b + i, t);
      prev = t;
    }
    if (!bad.ok()) {
      out->Truncate(n0);
      return bad;
    }
    prev = tbuf_[k - 1];
    const int64_t off = t_offset_us_;
    for (uint64_t i = 0; i < k; ++i) {
      tbuf_[i] = (off + tbuf_[i]) * 1000;
      pbuf_[i] = pbuf_[i] ? 1 : 0;
    }
    EventView v;
    v.x = xbuf_.data();
    v.y = ybuf_.data();
    v.t_ns = tbuf_.data();
    v.polarity = pbuf_.data();
    v.size = k;
    out->Append(v);
  }
  return Status::Ok();
}

Status H5EventReader::CountPolarities(EventCounts* c) {
  *c = EventCounts();
  constexpr uint64_t kBlock = 1 << 20;
  for (uint64_t b = 0; b < n_; b += kBlock) {
    const uint64_t k = std::min(kBlock, n_ - b);
    pbuf_.resize(k);
    EVTRACK_RETURN_IF_ERROR(
        h5::ReadRange1D(dp_.get(), H5T_NATIVE_UINT8, b, k, pbuf_.data(), path_, layout_.p, &plan_[3]));
    for (uint8_t p : pbuf_) c->positive += p ? 1 : 0;
  }
  c->total = n_;
  c->negative = n_ - c->positive;
  return Status::Ok();
}

namespace {

class CheckedEventSource : public EventSource {
 public:
  CheckedEventSource(std::unique_ptr<H5EventReader> inner, int width, int height)
      : inner_(std::move(inner)), width_(width), height_(height) {}
  Status ReadUntil(int64_t t_end_ns, EventStream* out) override {
    const size_t n0 = out->size();
    EVTRACK_RETURN_IF_ERROR(inner_->ReadUntil(t_end_ns, out));
    const uint16_t* x = out->x().data();
    const uint16_t* y = out->y().data();
    for (size_t i = n0; i < out->size(); ++i) {
      if (x[i] >= width_ || y[i] >= height_) {
        const std::string msg = inner_->path() + ": events/x,y index " + std::to_string(delivered_ + i - n0) +
                                ": (x " + std::to_string(x[i]) + ", y " + std::to_string(y[i]) +
                                ") is outside the " + std::to_string(width_) + " x " +
                                std::to_string(height_) + " sensor";
        out->Truncate(n0);
        return Status::Error(msg);
      }
    }
    delivered_ += out->size() - n0;
    return Status::Ok();
  }
  bool Done() const override { return inner_->Done(); }
  Status PeekNextTime(bool* has, int64_t* t_ns) override { return inner_->PeekNextTime(has, t_ns); }

 private:
  std::unique_ptr<H5EventReader> inner_;
  int width_, height_;
  uint64_t delivered_ = 0;
};

}  // namespace

std::unique_ptr<EventSource> CheckPixels(std::unique_ptr<H5EventReader> reader, int width, int height) {
  return std::unique_ptr<EventSource>(new CheckedEventSource(std::move(reader), width, height));
}

}  // namespace evtrack
