// DatasetReader and Seal: sealed files only, every field checked on the way in.
#include "dataset/h5_util.h"

namespace pg::dataset {
using namespace internal;
// ---------------------------------------------------------------------------------------------
// DatasetReader

struct DatasetReader::Impl {
  std::string file;
  H5::H5File h5;
  mutable std::string object = "/";  // what is being read, for messages

  [[noreturn]] void Bad(const std::string& obj, const std::string& what) const { Fail(file, obj + ": " + what); }

  // Checks that every component of `path` (absolute) exists; the last one must be of `type`.
  void Require(const std::string& path, H5O_type_t type) const {
    object = path;
    std::string sofar;
    size_t pos = 1;
    while (pos <= path.size()) {
      size_t slash = path.find('/', pos);
      if (slash == std::string::npos) slash = path.size();
      sofar += "/" + path.substr(pos, slash - pos);
      const htri_t ex = H5Lexists(h5.getId(), sofar.c_str(), H5P_DEFAULT);
      if (ex < 0) Bad(sofar, "unreadable (truncated or damaged file?)");
      if (ex == 0) Bad(sofar, "missing");
      // Only hard links: an external link would read another file's bytes (which the seal does
      // not cover), a soft link another object than the one named.
      H5L_info_t li;
      if (H5Lget_info(h5.getId(), sofar.c_str(), &li, H5P_DEFAULT) < 0) Bad(sofar, "unreadable (truncated or damaged file?)");
      if (li.type == H5L_TYPE_EXTERNAL) Bad(sofar, "is an external link to another file (refused: only self-contained files are read)");
      if (li.type != H5L_TYPE_HARD) Bad(sofar, "is a soft or user-defined link (refused: only self-contained files are read)");
      const bool last = slash == path.size();
      H5O_info_t oi;
      if (H5Oget_info_by_name(h5.getId(), sofar.c_str(), &oi, H5P_DEFAULT) < 0)
        Bad(sofar, "unreadable (truncated or damaged file?)");
      const H5O_type_t want = last ? type : H5O_TYPE_GROUP;
      if (oi.type != want) Bad(sofar, want == H5O_TYPE_GROUP ? "expected a group, found another object" : "expected a dataset, found another object");
      pos = slash + 1;
    }
  }

  // A dataset whose data lives in this file: chunked, contiguous or compact, no external raw data
  // files (H5Pset_external) and no virtual (VDS) mapping onto other files.
  H5::DataSet Open(const std::string& path) const {
    H5::DataSet d = h5.openDataSet(path);
    const hid_t dcpl = H5Dget_create_plist(d.getId());
    if (dcpl < 0) Bad(path, "unreadable (truncated or damaged file?)");
    const int external = H5Pget_external_count(dcpl);
    const H5D_layout_t layout = H5Pget_layout(dcpl);
    H5Pclose(dcpl);
    if (external != 0) Bad(path, "keeps its data in external files (refused: only self-contained files are read)");
    if (layout != H5D_CHUNKED && layout != H5D_CONTIGUOUS && layout != H5D_COMPACT)
      Bad(path, "is a virtual dataset or has an unknown layout (refused: only self-contained files are read)");
    return d;
  }

  bool Exists(const std::string& path) const {
    const htri_t ex = H5Lexists(h5.getId(), path.c_str(), H5P_DEFAULT);
    return ex > 0;
  }

  // Reads a dataset of `kind` whose dims must equal `want` (-1 = any; the actual size is returned).
  template <class T>
  std::vector<T> Array(const std::string& path, Kind kind, std::vector<int64_t> want, std::vector<hsize_t>* got_dims = nullptr) const {
    Require(path, H5O_TYPE_DATASET);
    H5::DataSet d = Open(path);
    const H5::DataSpace sp = d.getSpace();
    std::vector<hsize_t> dims(sp.getSimpleExtentNdims());
    if (!dims.empty()) sp.getSimpleExtentDims(dims.data());
    bool ok = dims.size() == want.size();
    for (size_t i = 0; ok && i < dims.size(); ++i) ok = want[i] < 0 || dims[i] == static_cast<hsize_t>(want[i]);
    if (!ok) {
      std::string ws;
      for (size_t i = 0; i < want.size(); ++i) ws += (i ? " x " : "") + (want[i] < 0 ? std::string("any") : std::to_string(want[i]));
      Bad(path, "expected " + ws + ", got " + Dims(dims));
    }
    const H5::DataType t = d.getDataType();
    if (!Matches(t, kind)) Bad(path, std::string("expected ") + KindName(kind) + ", got " + Describe(t));
    hsize_t n = 1;
    for (hsize_t x : dims) n *= x;
    std::vector<T> out(n);
    if (n > 0) d.read(out.data(), MemType(kind));
    if (got_dims) *got_dims = dims;
    return out;
  }

  // Image sizes must be positive and fit an int.
  void CheckImageSize(const std::string& path, const std::vector<hsize_t>& dims) const {
    if (dims[1] < 1 || dims[2] < 1 || dims[1] > 1000000 || dims[2] > 1000000)
      Bad(path, "image size " + std::to_string(dims[1]) + " x " + std::to_string(dims[2]) + " is not a valid image");
  }

  // The dims of an obs/rgb dataset (uint8 n x H x W x 3), validated, without reading it.
  std::vector<hsize_t> ImageDims(const std::string& path, int64_t n) const {
    Require(path, H5O_TYPE_DATASET);
    H5::DataSet d = Open(path);
    const H5::DataSpace sp = d.getSpace();
    std::vector<hsize_t> dims(sp.getSimpleExtentNdims());
    if (!dims.empty()) sp.getSimpleExtentDims(dims.data());
    if (dims.size() != 4 || dims[0] != static_cast<hsize_t>(n) || dims[3] != 3)
      Bad(path, "expected " + std::to_string(n) + " x any x any x 3, got " + Dims(dims));
    const H5::DataType t = d.getDataType();
    if (!Matches(t, Kind::kU8)) Bad(path, std::string("expected uint8, got ") + Describe(t));
    CheckImageSize(path, dims);
    return dims;
  }

  std::vector<std::string> StringArray(const std::string& path) const {
    Require(path, H5O_TYPE_DATASET);
    H5::DataSet d = Open(path);
    const H5::DataSpace sp = d.getSpace();
    if (sp.getSimpleExtentNdims() != 1) Bad(path, "expected a 1-D array of strings");
    const H5::DataType t = d.getDataType();
    if (t.getClass() != H5T_STRING || !H5Tis_variable_str(t.getId()))
      Bad(path, "expected variable-length strings, got " + Describe(t));
    hsize_t n = 0;
    sp.getSimpleExtentDims(&n);
    std::vector<char*> p(n, nullptr);
    const H5::StrType mt = VlenUtf8();
    if (n > 0) d.read(p.data(), mt);
    std::vector<std::string> out;
    for (char* s : p) out.emplace_back(s ? s : "");
    if (n > 0) H5Dvlen_reclaim(mt.getId(), sp.getId(), H5P_DEFAULT, p.data());
    return out;
  }

  H5::Attribute Attr(const H5::H5Object& o, const std::string& opath, const std::string& name) const {
    object = opath + " attribute " + name;
    if (!o.attrExists(name)) Bad(opath, "attribute '" + name + "' missing");
    return o.openAttribute(name);
  }

  std::string AttrString(const H5::H5Object& o, const std::string& opath, const std::string& name) const {
    H5::Attribute a = Attr(o, opath, name);
    const H5::DataType t = a.getDataType();
    if (t.getClass() != H5T_STRING) Bad(opath, "attribute '" + name + "': expected a string, got " + Describe(t));
    if (a.getSpace().getSimpleExtentNpoints() != 1) Bad(opath, "attribute '" + name + "': expected one string");
    std::string s;
    a.read(a.getStrType(), s);
    return s;
  }

  std::vector<std::string> AttrStrings(const H5::H5Object& o, const std::string& opath, const std::string& name) const {
    H5::Attribute a = Attr(o, opath, name);
    const H5::DataType t = a.getDataType();
    if (t.getClass() != H5T_STRING || !H5Tis_variable_str(t.getId()))
      Bad(opath, "attribute '" + name + "': expected variable-length strings, got " + Describe(t));
    const H5::DataSpace sp = a.getSpace();
    if (sp.getSimpleExtentNdims() != 1) Bad(opath, "attribute '" + name + "': expected a 1-D array of strings");
    hsize_t n = 0;
    sp.getSimpleExtentDims(&n);
    std::vector<char*> p(n, nullptr);
    const H5::StrType mt = VlenUtf8();
    if (n > 0) a.read(mt, p.data());
    std::vector<std::string> out;
    for (char* s : p) out.emplace_back(s ? s : "");
    if (n > 0) H5Dvlen_reclaim(mt.getId(), sp.getId(), H5P_DEFAULT, p.data());
    return out;
  }

  template <class T>
  T AttrNumber(const H5::H5Object& o, const std::string& opath, const std::string& name, H5T_class_t cls) const {
    H5::Attribute a = Attr(o, opath, name);
    const H5::DataType t = a.getDataType();
    if (t.getClass() != cls)
      Bad(opath, "attribute '" + name + "': expected " + (cls == H5T_FLOAT ? "a float" : "an integer") + ", got " + Describe(t));
    if (a.getSpace().getSimpleExtentNpoints() != 1) Bad(opath, "attribute '" + name + "': expected one number");
    T v{};
    a.read(MemType(&v), &v);
    return v;
  }
};

namespace {

// Refuses every external link traversal (a second line of defence behind Require's link check).
herr_t RefuseExternalLink(const char*, const char*, const char*, const char*, unsigned*, hid_t, void*) { return -1; }

}  // namespace

void Seal(const std::string& file, const std::string& where) {
  uint64_t hash = 0, size = 0;
  if (!HashContent(file, &hash, &size)) Fail(where, "cannot read back " + file + " to seal it");
  WriteUserBlock(file, std::string(kSealMagic) + "sealed fnv1a64=" + HexDigest(hash) + " bytes=" + std::to_string(size) + "\n",
                 where);
}

DatasetReader::DatasetReader(const std::string& path) : DatasetReader(path, false) {}

DatasetReader::DatasetReader(const std::string& path, bool unsealed_ok) : path_(path), impl_(new Impl) {
  QuietHdf5();
  Impl& m = *impl_;
  m.file = path;
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) Fail(path, std::string("cannot open: ") + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) Fail(path, "not a regular file");
  // The seal, for every file whatever its first bytes: HDF5 parses nothing that is not known to
  // be a complete, unmodified file of ours (HDF5 1.10 crashes or loops on some damaged bytes).
  // Files of other programs have no seal: ImportForeign() reads one in a child process.
  if (!unsealed_ok) {
    std::string head(kUserBlock, '\0');
    FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) Fail(path, std::string("cannot open: ") + std::strerror(errno));
    head.resize(std::fread(head.data(), 1, head.size(), f));
    std::fclose(f);
    const std::string hdf5_sig("\x89HDF\r\n\x1a\n", 8);
    if (head.compare(0, std::strlen(kSealMagic), kSealMagic) != 0) {
      if (head.compare(0, hdf5_sig.size(), hdf5_sig) == 0 || (head.size() == kUserBlock && head.find_first_not_of('\0') == std::string::npos))
        Fail(path, "not sealed by Playground (an HDF5 file of another program, or edited and not re-sealed): "
                   "pg-import reads such a file in a separate process and writes a sealed copy");
      Fail(path, "not a readable HDF5 file (no Playground seal: damaged header, or not a dataset: '" +
                     Cite(head.substr(0, std::min<size_t>(head.size(), 24)), 24) + "')");
    }
    const std::string line = head.substr(0, head.find_first_of(std::string("\n\0", 2)));
    char hex[17] = {0};
    unsigned long long bytes = 0;
    if (line == std::string(kSealMagic) + "unsealed")
      Fail(path, "not a readable HDF5 file (unfinished: its writer stopped before completing it)");
    if (std::sscanf(line.c_str(), "PGDATASET1 sealed fnv1a64=%16[0-9a-f] bytes=%llu", hex, &bytes) != 2 ||
        std::strlen(hex) != 16 || line != std::string(kSealMagic) + "sealed fnv1a64=" + hex + " bytes=" + std::to_string(bytes))
      Fail(path, "not a readable HDF5 file (damaged header: '" + Cite(line) + "')");
    const unsigned long long have = static_cast<unsigned long long>(st.st_size);
    const std::string edited = "; dataset::Seal() re-seals a file edited on purpose)";
    if (have < bytes)
      Fail(path, "not a readable HDF5 file (truncated: " + std::to_string(have) + " bytes, the writer sealed " +
                     std::to_string(bytes) + ")");
    if (have > bytes)
      Fail(path, "not a readable HDF5 file (damaged, or modified after it was written: " + std::to_string(have) +
                     " bytes, the writer sealed " + std::to_string(bytes) + edited);
    uint64_t hash = 0, size = 0;
    if (!HashContent(path, &hash, &size)) Fail(path, std::string("read error: ") + std::strerror(errno));
    if (HexDigest(hash) != hex)
      Fail(path, "not a readable HDF5 file (damaged, or modified after it was written: content checksum mismatch" + edited);
  }
  const htri_t is = H5Fis_hdf5(path.c_str());
  if (is <= 0) Fail(path, "not a readable HDF5 file (no HDF5 signature)");
  try {
    H5::FileAccPropList fapl;
    H5Pset_elink_cb(fapl.getId(), RefuseExternalLink, nullptr);
    m.h5 = H5::H5File(path, H5F_ACC_RDONLY, H5::FileCreatPropList::DEFAULT, fapl);
  } catch (const H5::Exception& e) {
    Fail(path, "not a readable HDF5 file (truncated or damaged: " + Detail(e) + ")");
  }
  try {
    m.Require("/data", H5O_TYPE_GROUP);
    H5::Group d = m.h5.openGroup("/data");
    info_.env_json = m.AttrString(d, "/data", "env_args");
    info_.kind = m.AttrString(d, "/data", "kind");
    info_.seed = m.AttrNumber<uint64_t>(d, "/data", "seed", H5T_INTEGER);
    info_.control_hz = m.AttrNumber<double>(d, "/data", "control_hz", H5T_FLOAT);
    info_.physics_hz = m.AttrNumber<double>(d, "/data", "physics_hz", H5T_FLOAT);
    const std::string hash = m.AttrString(d, "/data", "model_hash");
    if (hash.size() != 16 || hash.find_first_not_of("0123456789abcdef") != std::string::npos)
      m.Bad("/data", "attribute 'model_hash': '" + Cite(hash) + "' is not 16 lowercase hex digits");
    info_.model_hash = std::stoull(hash, nullptr, 16);
    info_.git = m.AttrString(d, "/data", "git");
    info_.config_json = m.AttrString(d, "/data", "config");
    info_.obs_names = m.AttrStrings(d, "/data", "obs_names");
    info_.action_names = m.AttrStrings(d, "/data", "action_names");
    total_ = m.AttrNumber<int64_t>(d, "/data", "total", H5T_INTEGER);
    ValidateInfo(info_, path + ": /data");

    // Episodes.
    m.object = "/data";
    const hsize_t count = d.getNumObjs();
    for (hsize_t i = 0; i < count; ++i) {
      const std::string name = d.getObjnameByIdx(i);
      const std::string ep = "/data/" + name;
      if (!ValidName(name) || Cite(name) != name) m.Bad("/data/" + Cite(name), "not a valid episode name");
      m.Require(ep, H5O_TYPE_GROUP);
      H5::Group g = m.h5.openGroup(ep);
      const int64_t n = m.AttrNumber<int64_t>(g, ep, "num_samples", H5T_INTEGER);
      if (n < 1) m.Bad(ep, "attribute 'num_samples' is " + std::to_string(n) + ", expected at least 1");
      names_.push_back(name);
      num_samples_[name] = n;
    }
    std::sort(names_.begin(), names_.end(), NaturalLess);
    int64_t sum = 0;
    for (const auto& [name, n] : num_samples_) sum += n;
    if (sum != total_)
      m.Bad("/data", "attribute 'total' is " + std::to_string(total_) + " but the episodes hold " + std::to_string(sum) + " samples");

    // Masks.
    if (m.Exists("/mask")) {
      m.Require("/mask", H5O_TYPE_GROUP);
      H5::Group g = m.h5.openGroup("/mask");
      const hsize_t nm = g.getNumObjs();
      for (hsize_t i = 0; i < nm; ++i) {
        const std::string split = g.getObjnameByIdx(i);
        const std::string mp = "/mask/" + Cite(split);
        if (!ValidName(split) || Cite(split) != split) m.Bad(mp, "not a valid split name");
        std::vector<std::string> list = m.StringArray(mp);
        std::set<std::string> seen;
        for (const auto& e : list) {
          if (!num_samples_.count(e)) m.Bad(mp, "names episode '" + Cite(e) + "', which is not in /data");
          if (!seen.insert(e).second) m.Bad(mp, "names episode '" + Cite(e) + "' twice");
        }
        masks_[split] = std::move(list);
      }
    }
  } catch (const H5::Exception& e) {
    m.Bad(m.object, "unreadable (" + Detail(e) + "; truncated or damaged file?)");
  }
}

DatasetReader::~DatasetReader() = default;

bool DatasetReader::Has(const std::string& name) const { return num_samples_.count(name) > 0; }

int64_t DatasetReader::NumSamples(const std::string& name) const {
  const auto it = num_samples_.find(name);
  if (it == num_samples_.end()) Fail(path_, "/data/" + name + ": no such episode");
  return it->second;
}

Episode DatasetReader::ReadObservations(const std::string& name) const {
  // Everything is read and validated as by Read() (the same file is accepted or refused by every
  // app), except the images; only the observations are returned.
  Episode full = Read(name, false);
  Episode e;
  e.name = name;
  e.num_samples = full.num_samples;
  e.obs_state = std::move(full.obs_state);
  e.next_obs_state = std::move(full.next_obs_state);
  return e;
}

bool DatasetReader::HasRgb(const std::string& name, int* height, int* width) const {
  const Impl& m = *impl_;
  const int64_t n = NumSamples(name);
  const std::string path = "/data/" + name + "/obs/rgb";
  try {
    if (!m.Exists("/data/" + name + "/obs") || !m.Exists(path)) return false;
    const std::vector<hsize_t> dims = m.ImageDims(path, n);
    if (height) *height = static_cast<int>(dims[1]);
    if (width) *width = static_cast<int>(dims[2]);
  } catch (const H5::Exception& ex) {
    m.Bad(m.object, "unreadable (" + Detail(ex) + "; truncated or damaged file?)");
  }
  return true;
}

std::vector<uint8_t> DatasetReader::ReadRgb(const std::string& name, int64_t first, int64_t count) const {
  const Impl& m = *impl_;
  const int64_t n = NumSamples(name);
  const std::string path = "/data/" + name + "/obs/rgb";
  if (!HasRgb(name)) m.Bad(path, "missing");
  if (first < 0 || count < 0 || first > n || count > n - first)
    m.Bad(path, "images [" + std::to_string(first) + ", " + std::to_string(first + count) + ") are out of range (" +
                    std::to_string(n) + " images)");
  std::vector<uint8_t> out;
  try {
    const std::vector<hsize_t> dims = m.ImageDims(path, n);
    H5::DataSet d = m.Open(path);
    out.resize(static_cast<size_t>(count) * dims[1] * dims[2] * 3);
    if (count == 0) return out;
    H5::DataSpace file_space = d.getSpace();
    const hsize_t start[4] = {static_cast<hsize_t>(first), 0, 0, 0};
    const hsize_t size[4] = {static_cast<hsize_t>(count), dims[1], dims[2], 3};
    file_space.selectHyperslab(H5S_SELECT_SET, size, start);
    H5::DataSpace mem_space(4, size);
    d.read(out.data(), H5::PredType::NATIVE_UINT8, mem_space, file_space);
  } catch (const H5::Exception& ex) {
    m.Bad(m.object, "unreadable (" + Detail(ex) + "; truncated or damaged file?)");
  }
  return out;
}

Episode DatasetReader::Read(const std::string& name) const { return Read(name, true); }

Episode DatasetReader::Read(const std::string& name, bool images) const {
  const Impl& m = *impl_;
  Episode e;
  e.name = name;
  e.num_samples = NumSamples(name);
  const int64_t n = e.num_samples;
  const std::string ep = "/data/" + name;
  try {
    H5::Group g = m.h5.openGroup(ep);
    e.seed = m.AttrNumber<uint64_t>(g, ep, "seed", H5T_INTEGER);
    if (info_.kind == "expert" || g.attrExists("task")) e.task = m.AttrString(g, ep, "task");
    e.actions = m.Array<double>(ep + "/actions", Kind::kF64, {n, kActionCols});
    if (m.Exists(ep + "/labels")) e.labels = m.Array<double>(ep + "/labels", Kind::kF64, {n, kActionCols});
    e.obs_state = m.Array<double>(ep + "/obs/state", Kind::kF64, {n, kObsCols});
    CheckFinite(e.obs_state, kObsCols, path_ + ": " + ep + "/obs/state", info_.obs_names);
    for (const ObsKey& k : kObsKeys) {
      const std::string kp = ep + "/obs/" + k.name;
      const std::vector<double> v = m.Array<double>(kp, Kind::kF64, {n, k.cols});
      const std::vector<double> want = Columns(e.obs_state, n, k.first, k.cols);
      if (std::memcmp(v.data(), want.data(), v.size() * sizeof(double)) != 0) {
        size_t i = 0;
        while (std::memcmp(&v[i], &want[i], sizeof(double)) == 0) ++i;
        m.Bad(kp, "row " + std::to_string(i / k.cols) + " differs from obs/state column " +
                      std::to_string(k.first + i % k.cols) + " (" + Num(v[i]) + " vs " + Num(want[i]) + ")");
      }
    }
    e.lights = m.Array<uint8_t>(ep + "/obs/lights", Kind::kU8, {n, kLightCols});
    if (!images && m.Exists(ep + "/obs/rgb")) {
      m.ImageDims(ep + "/obs/rgb", n);  // checked, not read
    } else if (m.Exists(ep + "/obs/rgb")) {
      std::vector<hsize_t> rd;
      e.rgb = m.Array<uint8_t>(ep + "/obs/rgb", Kind::kU8, {n, -1, -1, 3}, &rd);
      m.CheckImageSize(ep + "/obs/rgb", rd);
      e.rgb_height = static_cast<int>(rd[1]);
      e.rgb_width = static_cast<int>(rd[2]);
    }
    e.next_obs_state = m.Array<double>(ep + "/next_obs/state", Kind::kF64, {n, kObsCols});
    CheckFinite(e.next_obs_state, kObsCols, path_ + ": " + ep + "/next_obs/state", info_.obs_names);
    CheckFinite(e.actions, kActionCols, path_ + ": " + ep + "/actions", info_.action_names);
    CheckFinite(e.labels, kActionCols, path_ + ": " + ep + "/labels", info_.action_names);
    e.rewards = m.Array<double>(ep + "/rewards", Kind::kF64, {n});
    e.dones = m.Array<uint8_t>(ep + "/dones", Kind::kU8, {n});
    std::vector<hsize_t> kd;
    e.keyframe_steps = m.Array<int64_t>(ep + "/states/keyframe_steps", Kind::kI64, {-1}, &kd);
    const int64_t k = static_cast<int64_t>(kd[0]);
    std::vector<hsize_t> bd;
    const std::vector<uint8_t> bytes = m.Array<uint8_t>(ep + "/states/bytes", Kind::kU8, {-1}, &bd);
    const std::vector<int64_t> off = m.Array<int64_t>(ep + "/states/offsets", Kind::kI64, {k + 1});
    const std::string op = ep + "/states/offsets";
    if (off[0] != 0) m.Bad(op, "the first offset is " + std::to_string(off[0]) + ", expected 0");
    for (int64_t i = 1; i <= k; ++i)
      if (off[i] <= off[i - 1])
        m.Bad(op, "offsets[" + std::to_string(i) + "] = " + std::to_string(off[i]) + " does not exceed offsets[" +
                      std::to_string(i - 1) + "] = " + std::to_string(off[i - 1]));
    if (off[k] != static_cast<int64_t>(bytes.size()))
      m.Bad(op, "the last offset is " + std::to_string(off[k]) + " but states/bytes holds " + std::to_string(bytes.size()) + " bytes");
    for (int64_t i = 0; i < k; ++i) e.keyframe_states.emplace_back(bytes.begin() + off[i], bytes.begin() + off[i + 1]);
  } catch (const H5::Exception& ex) {
    m.Bad(m.object, "unreadable (" + Detail(ex) + "; truncated or damaged file?)");
  }
  ValidateEpisode(e, path_ + ": " + ep, info_.kind);
  return e;
}

Dataset ReadDataset(const std::string& path) {
  DatasetReader r(path);
  Dataset d;
  d.path = path;
  d.info = r.info();
  d.masks = r.masks();
  d.total = r.total();
  for (const auto& n : r.episode_names()) d.episodes.push_back(r.Read(n));
  return d;
}

}  // namespace pg::dataset
