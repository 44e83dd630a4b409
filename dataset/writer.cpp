// DatasetWriter: episodes into a temporary HDF5 file, sealed and renamed when finished.
#include "dataset/h5_util.h"

namespace pg::dataset {
using namespace internal;
// ---------------------------------------------------------------------------------------------
// DatasetWriter

struct DatasetWriter::Impl {
  H5::H5File file;
  H5::Group data;
  bool open = false;
};

namespace {

// After an I/O failure (e.g. ENOSPC) HDF5 still holds dirty metadata for the file, and a second
// close of a file whose close failed crashes inside HDF5 (the C++ wrappers' destructors would
// retry it). So: the temporary is truncated first (on a full disk that frees the space it held),
// then the group and the file are closed exactly once each, and the temporary is removed. If
// that close fails as well, the objects are abandoned (leaked, never closed again).
template <class Impl>
void Abandon(std::unique_ptr<Impl>* impl, const std::string& tmp, bool close_failed = false) {
  if (!*impl) return;
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
  if (fd >= 0) ::close(fd);
  H5Eclear2(H5E_DEFAULT);
  bool closed = false;
  if (!close_failed) try {
    (*impl)->data.close();
    (*impl)->file.close();
    closed = true;
  } catch (const H5::Exception&) {
  }
  H5Eclear2(H5E_DEFAULT);
  (*impl)->open = false;
  if (closed) impl->reset();
  else impl->release();  // intentionally leaked: see above
  std::remove(tmp.c_str());
}

}  // namespace

DatasetWriter::DatasetWriter(const std::string& path, const DatasetInfo& info)
    : path_(path), tmp_(TempNameFor(path)), kind_(info.kind), impl_(new Impl) {
  QuietHdf5();
  ValidateInfo(info, path);
  RemoveStaleTemps(path);
  try {
    H5::FileCreatPropList fcpl;
    H5Pset_obj_track_times(fcpl.getId(), false);  // the root group
    fcpl.setUserblock(kUserBlock);                 // room for the seal (see WriteUserBlock)
    // The 1.10 file format, pinned: its chunk indexes (single chunk, fixed array) are a fraction of
    // the 1.8 B-trees for the many small datasets of a demo file (62 vs 155 KB for 2 x 40 steps),
    // and a pinned upper bound keeps newer libraries writing the same bytes. Readable by
    // HDF5 >= 1.10 (h5py >= 2.7 built against it).
    H5::FileAccPropList fapl;
    H5Pset_libver_bounds(fapl.getId(), H5F_LIBVER_V110, H5F_LIBVER_V110);
    impl_->file = H5::H5File(tmp_, H5F_ACC_TRUNC, fcpl, fapl);
    impl_->open = true;
    WriteUserBlock(tmp_, std::string(kSealMagic) + "unsealed\n", path_);
    impl_->data = CreateGroup(impl_->file, "data");
    const H5::Group& d = impl_->data;
    AttrString(d, "env_args", info.env_json);
    AttrString(d, "kind", info.kind);
    AttrScalar<uint64_t>(d, "seed", H5::PredType::STD_U64LE, info.seed);
    AttrScalar<double>(d, "control_hz", H5::PredType::IEEE_F64LE, info.control_hz);
    AttrScalar<double>(d, "physics_hz", H5::PredType::IEEE_F64LE, info.physics_hz);
    AttrString(d, "model_hash", HexDigest(info.model_hash));
    AttrString(d, "git", info.git);
    AttrString(d, "config", info.config_json);
    AttrStrings(d, "obs_names", info.obs_names);
    AttrStrings(d, "action_names", info.action_names);
  } catch (const H5::Exception& e) {
    const int err = errno;
    const std::string why = Detail(e) + IoCause(err);
    if (impl_->open) Abandon(&impl_, tmp_);
    else impl_.reset();
    std::remove(tmp_.c_str());
    Fail(path_, "cannot create " + tmp_ + " (" + why + ")");
  }
}

DatasetWriter::~DatasetWriter() {
  if (impl_ && impl_->open) {
    try {
      impl_->data.close();
      impl_->file.close();
    } catch (...) {
    }
    std::remove(tmp_.c_str());
  }
}

void DatasetWriter::Add(const Episode& e) {
  if (!impl_ || !impl_->open) Fail(path_, "writer already finished");
  const std::string where = path_ + ": /data/" + e.name;
  ValidateEpisode(e, where, kind_);
  if (std::find(names_.begin(), names_.end(), e.name) != names_.end()) throw Error(where + ": duplicate episode name");
  try {
    const hsize_t n = static_cast<hsize_t>(e.num_samples);
    H5::Group g = CreateGroup(impl_->data, e.name);
    AttrScalar<int64_t>(g, "num_samples", H5::PredType::STD_I64LE, e.num_samples);
    AttrScalar<uint64_t>(g, "seed", H5::PredType::STD_U64LE, e.seed);
    if (!e.task.empty() || kind_ == "expert") AttrString(g, "task", e.task);
    WriteArray(g, "actions", e.actions.data(), {n, kActionCols});
    if (!e.labels.empty()) WriteArray(g, "labels", e.labels.data(), {n, kActionCols});
    H5::Group obs = CreateGroup(g, "obs");
    WriteArray(obs, "state", e.obs_state.data(), {n, kObsCols});
    for (const ObsKey& k : kObsKeys) {
      const std::vector<double> c = Columns(e.obs_state, e.num_samples, k.first, k.cols);
      WriteArray(obs, k.name, c.data(), {n, static_cast<hsize_t>(k.cols)});
    }
    WriteArray(obs, "lights", e.lights.data(), {n, kLightCols});
    if (e.has_rgb()) WriteImages(obs, "rgb", e.rgb.data(), n, e.rgb_height, e.rgb_width);
    H5::Group next = CreateGroup(g, "next_obs");
    WriteArray(next, "state", e.next_obs_state.data(), {n, kObsCols});
    WriteArray(g, "rewards", e.rewards.data(), {n});
    WriteArray(g, "dones", e.dones.data(), {n});
    H5::Group st = CreateGroup(g, "states");
    const hsize_t k = e.keyframe_steps.size();
    WriteArray(st, "keyframe_steps", e.keyframe_steps.data(), {k});
    std::vector<int64_t> offsets{0};
    size_t bytes = 0;
    for (const auto& s : e.keyframe_states) offsets.push_back(static_cast<int64_t>(bytes += s.size()));
    std::vector<uint8_t> all;
    all.reserve(bytes);
    for (const auto& s : e.keyframe_states) all.insert(all.end(), s.begin(), s.end());
    WriteArray(st, "bytes", all.data(), {all.size()});
    WriteArray(st, "offsets", offsets.data(), {offsets.size()});
  } catch (const H5::Exception& ex) {
    const int err = errno;
    const std::string why = Detail(ex) + IoCause(err);
    Abandon(&impl_, tmp_);
    std::remove(tmp_.c_str());
    throw Error(where + ": write failed (" + why + ")");
  }
  names_.push_back(e.name);
  total_ += e.num_samples;
}

void DatasetWriter::Finish(const Masks& masks) {
  if (!impl_ || !impl_->open) Fail(path_, "writer already finished");
  for (const auto& [split, list] : masks) {
    if (!ValidName(split)) Fail(path_, "/mask/" + split + ": not a valid split name");
    std::set<std::string> seen;
    for (const auto& n : list) {
      if (std::find(names_.begin(), names_.end(), n) == names_.end())
        Fail(path_, "/mask/" + split + ": names episode '" + n + "', which was not written");
      if (!seen.insert(n).second) Fail(path_, "/mask/" + split + ": names episode '" + n + "' twice");
    }
  }
  bool flushed = false;
  try {
    AttrScalar<int64_t>(impl_->data, "total", H5::PredType::STD_I64LE, total_);
    if (!masks.empty()) {
      H5::Group m = CreateGroup(impl_->file, "mask");
      for (const auto& [split, list] : masks) WriteStrings(m, split, list);
    }
    impl_->data.close();
    // Everything written before the close: a failure here leaves HDF5 able to close cleanly.
    if (H5Fflush(impl_->file.getId(), H5F_SCOPE_LOCAL) < 0) throw H5::FileIException("H5Fflush", "flush failed");
    flushed = true;
    impl_->file.close();
    impl_->open = false;
  } catch (const H5::Exception& ex) {
    const int err = errno;
    const std::string why = Detail(ex) + IoCause(err);
    Abandon(&impl_, tmp_, flushed);  // a file whose close failed is never closed again
    std::remove(tmp_.c_str());
    Fail(path_, "write failed (" + why + ")");
  }
  try {
    Seal(tmp_, path_);
  } catch (const Error&) {
    std::remove(tmp_.c_str());
    throw;
  }
  // Make the bytes durable before the name appears.
  const int fd = ::open(tmp_.c_str(), O_RDONLY);
  if (fd < 0 || ::fsync(fd) != 0) {
    if (fd >= 0) ::close(fd);
    std::remove(tmp_.c_str());
    Fail(path_, std::string("cannot sync the temporary file: ") + std::strerror(errno));
  }
  ::close(fd);
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp_.c_str());
    Fail(path_, "cannot rename " + tmp_ + " into place: " + why);
  }
}

void WriteDataset(const std::string& path, const DatasetInfo& info, const std::vector<Episode>& episodes,
                  const Masks& masks) {
  DatasetWriter w(path, info);
  for (const auto& e : episodes) w.Add(e);
  w.Finish(masks);
}

}  // namespace pg::dataset
