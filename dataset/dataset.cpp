#include "dataset/dataset.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <set>
#include <sstream>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <csignal>
#include <unistd.h>

#include <H5Cpp.h>

#include "core/error.h"
#include "core/files.h"
#include "core/hash.h"

namespace pg::dataset {
namespace {

// ---------------------------------------------------------------------------------------------
// Small helpers

// The named observation keys: columns [first, first + cols) of obs/state.
struct ObsKey {
  const char* name;
  int first, cols;
};
constexpr ObsKey kObsKeys[] = {{"ee_pos", 0, 3},    {"ee_rpy", 3, 3}, {"gripper", 6, 2},
                               {"block_pos", 8, 3}, {"block_rpy", 11, 3}, {"door", 14, 1},
                               {"drawer", 15, 1},   {"buttons", 16, 3}};

const std::set<std::string>& Kinds() {
  static const std::set<std::string> k{"expert", "play", "random"};
  return k;
}

std::string Dims(const std::vector<hsize_t>& d) {
  if (d.empty()) return "a scalar";
  std::string s;
  for (size_t i = 0; i < d.size(); ++i) s += (i ? " x " : "") + std::to_string(d[i]);
  return s;
}

std::string Num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// A JSON syntax check (RFC 8259 grammar, no semantics): enough to refuse a truncated or hand-mangled
// env_args / config string.
class JsonChecker {
 public:
  explicit JsonChecker(const std::string& s) : s_(s) {}
  // "" if valid, else what is wrong.
  std::string Check() {
    Ws();
    if (!Value(0)) return err_;
    Ws();
    if (i_ != s_.size()) return At("trailing characters");
    return "";
  }

 private:
  bool Value(int depth) {
    if (depth > 200) return Bad("nested too deeply");
    if (i_ >= s_.size()) return Bad("unexpected end");
    const char c = s_[i_];
    if (c == '{') {
      ++i_;
      Ws();
      if (Peek('}')) return ++i_, true;
      while (true) {
        Ws();
        if (!String()) return false;
        Ws();
        if (!Eat(':')) return false;
        Ws();
        if (!Value(depth + 1)) return false;
        Ws();
        if (Peek(',')) { ++i_; continue; }
        return Eat('}');
      }
    }
    if (c == '[') {
      ++i_;
      Ws();
      if (Peek(']')) return ++i_, true;
      while (true) {
        Ws();
        if (!Value(depth + 1)) return false;
        Ws();
        if (Peek(',')) { ++i_; continue; }
        return Eat(']');
      }
    }
    if (c == '"') return String();
    if (c == '-' || std::isdigit(static_cast<unsigned char>(c))) return Number();
    for (const char* lit : {"true", "false", "null"}) {
      if (s_.compare(i_, std::strlen(lit), lit) == 0) return i_ += std::strlen(lit), true;
    }
    return Bad("unexpected character");
  }
  bool String() {
    if (!Eat('"')) return false;
    while (i_ < s_.size()) {
      const unsigned char c = s_[i_++];
      if (c == '"') return true;
      if (c < 0x20) return Bad("control character in a string");
      if (c == '\\') {
        if (i_ >= s_.size()) break;
        const char e = s_[i_++];
        if (e == 'u') {
          for (int k = 0; k < 4; ++k, ++i_)
            if (i_ >= s_.size() || !std::isxdigit(static_cast<unsigned char>(s_[i_]))) return Bad("bad \\u escape");
        } else if (!std::strchr("\"\\/bfnrt", e)) {
          return Bad("bad escape");
        }
      }
    }
    return Bad("unterminated string");
  }
  bool Number() {
    const size_t start = i_;
    if (Peek('-')) ++i_;
    if (Peek('0')) ++i_;
    else if (!Digits()) return Bad("bad number");
    if (Peek('.')) {
      ++i_;
      if (!Digits()) return Bad("bad number");
    }
    if (Peek('e') || Peek('E')) {
      ++i_;
      if (Peek('+') || Peek('-')) ++i_;
      if (!Digits()) return Bad("bad number");
    }
    return i_ > start;
  }
  bool Digits() {
    const size_t start = i_;
    while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_]))) ++i_;
    return i_ > start;
  }
  void Ws() {
    while (i_ < s_.size() && std::strchr(" \t\r\n", s_[i_]) && s_[i_] != '\0') ++i_;
  }
  bool Peek(char c) const { return i_ < s_.size() && s_[i_] == c; }
  bool Eat(char c) {
    if (Peek(c)) return ++i_, true;
    return Bad(std::string("expected '") + c + "'");
  }
  bool Bad(const std::string& what) {
    err_ = At(what);
    return false;
  }
  std::string At(const std::string& what) const { return "invalid JSON (" + what + " at offset " + std::to_string(i_) + ")"; }

  const std::string& s_;
  size_t i_ = 0;
  std::string err_;
};

// The innermost message of HDF5's error stack (e.g. "truncated file: eof = 3000, ..."), which says
// more than the C++ exception's "H5Fopen failed"; the stack is then cleared.
herr_t InnermostError(unsigned n, const H5E_error2_t* err, void* out) {
  if (n == 0 && err && err->desc && *err->desc) *static_cast<std::string*>(out) = err->desc;
  return 0;
}
// HDF5 prints its error stack (HDF5-DIAG, dozens of lines) on every failure unless told not to.
void QuietHdf5() {
  H5::Exception::dontPrint();
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

// The system's reason for a failed HDF5 write or close, e.g. "; No space left on device" (HDF5's
// own message says only "file write failed"). Empty when errno holds nothing useful.
std::string IoCause(int err) {
  if (err == ENOSPC || err == EDQUOT || err == EIO || err == EROFS || err == EFBIG || err == EACCES || err == EPERM)
    return std::string("; ") + std::strerror(err);
  return "";
}

std::string Detail(const H5::Exception& e) {
  std::string inner;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, InnermostError, &inner);  // upward: the innermost comes first
  H5Eclear2(H5E_DEFAULT);
  const std::string s = e.getDetailMsg();
  return inner.empty() ? s : s + ": " + inner;
}

// The seal: HDF5 leaves the file's first 512 bytes (its "user block") to the application. The
// writer puts "PGDATASET1 unsealed" there when it starts and, once HDF5 has closed the file,
// "PGDATASET1 sealed fnv1a64=<16 hex> bytes=<size>" with a hash of everything after the block.
// The reader checks it before HDF5 parses anything: HDF5 1.10 does not checksum every structure
// (the global heap holding variable-length strings has none) and can crash on damaged bytes.
constexpr size_t kUserBlock = 512;
constexpr char kSealMagic[] = "PGDATASET1 ";

void WriteUserBlock(const std::string& file, const std::string& text, const std::string& where) {
  std::string block(kUserBlock, '\0');
  block.replace(0, text.size(), text);
  const int fd = ::open(file.c_str(), O_WRONLY | O_CLOEXEC);
  bool ok = fd >= 0 && ::pwrite(fd, block.data(), block.size(), 0) == static_cast<ssize_t>(block.size());
  std::string why = std::strerror(errno);
  if (fd >= 0 && ::close(fd) != 0 && ok) ok = false, why = std::strerror(errno);
  if (!ok) Fail(where, "cannot write the header of " + file + ": " + why);
}

// Hash of the bytes after the user block, and their count (+ the block) = the file size.
bool HashContent(const std::string& file, uint64_t* hash, uint64_t* size) {
  FILE* f = std::fopen(file.c_str(), "rb");
  if (!f) return false;
  Hasher h;
  std::vector<char> buf(1 << 20);
  uint64_t n = 0;
  bool ok = std::fseek(f, kUserBlock, SEEK_SET) == 0;
  size_t got;
  while (ok && (got = std::fread(buf.data(), 1, buf.size(), f)) > 0) {
    h.Bytes(buf.data(), got);
    n += got;
  }
  ok = ok && !std::ferror(f);
  std::fclose(f);
  *hash = h.Digest();
  *size = n + kUserBlock;
  return ok;
}

bool ValidName(const std::string& n) { return !n.empty() && n != "." && n != ".." && n.find('/') == std::string::npos; }

// Checks that every element of a rows x cols matrix is finite; `names` labels the columns.
void CheckFinite(const std::vector<double>& v, int64_t cols, const std::string& where,
                 const std::vector<std::string>& names = {}) {
  for (size_t i = 0; i < v.size(); ++i) {
    if (std::isfinite(v[i])) continue;
    const int64_t r = static_cast<int64_t>(i) / cols, c = static_cast<int64_t>(i) % cols;
    std::string col = cols > 1 ? ", column " + std::to_string(c) : "";
    if (cols > 1 && c < static_cast<int64_t>(names.size())) col += " (" + names[c] + ")";
    throw Error(where + ": row " + std::to_string(r) + col + " is not finite (" + Num(v[i]) + ")");
  }
}

void CheckFlags(const std::vector<uint8_t>& v, int64_t cols, const std::string& where) {
  for (size_t i = 0; i < v.size(); ++i)
    if (v[i] > 1)
      throw Error(where + ": row " + std::to_string(i / cols) + (cols > 1 ? ", column " + std::to_string(i % cols) : "") +
                  " is " + std::to_string(v[i]) + ", expected 0 or 1");
}

// ---------------------------------------------------------------------------------------------
// Writing

// Types as stored in the file.
const H5::PredType& FileType(const double*) { return H5::PredType::IEEE_F64LE; }
const H5::PredType& FileType(const uint8_t*) { return H5::PredType::STD_U8LE; }
const H5::PredType& FileType(const int64_t*) { return H5::PredType::STD_I64LE; }
const H5::PredType& MemType(const double*) { return H5::PredType::NATIVE_DOUBLE; }
const H5::PredType& MemType(const uint8_t*) { return H5::PredType::NATIVE_UINT8; }
const H5::PredType& MemType(const int64_t*) { return H5::PredType::NATIVE_INT64; }
const H5::PredType& MemType(const uint64_t*) { return H5::PredType::NATIVE_UINT64; }

H5::StrType VlenUtf8() {
  H5::StrType t(H5::PredType::C_S1, H5T_VARIABLE);
  t.setCset(H5T_CSET_UTF8);
  return t;
}

// Chunked (about 256 KiB per chunk along the first dimension), shuffled, deflated, no object times.
H5::DSetCreatPropList Dcpl(const std::vector<hsize_t>& dims, size_t elem_bytes) {
  H5::DSetCreatPropList p;
  std::vector<hsize_t> chunk = dims;
  hsize_t row_bytes = elem_bytes;
  for (size_t i = 1; i < dims.size(); ++i) row_bytes *= std::max<hsize_t>(dims[i], 1);
  const hsize_t rows = std::max<hsize_t>(1, (256 * 1024) / row_bytes);
  chunk[0] = std::max<hsize_t>(1, std::min<hsize_t>(dims[0], rows));
  for (size_t i = 1; i < chunk.size(); ++i) chunk[i] = std::max<hsize_t>(chunk[i], 1);
  p.setChunk(static_cast<int>(chunk.size()), chunk.data());
  p.setShuffle();
  p.setDeflate(4);
  H5Pset_obj_track_times(p.getId(), false);
  return p;
}

H5::DataSpace Space(const std::vector<hsize_t>& dims) {
  // A zero-length first dimension needs an extendible space (chunk dims must fit the maximum).
  std::vector<hsize_t> maxdims = dims;
  if (!dims.empty() && dims[0] == 0) maxdims[0] = H5S_UNLIMITED;
  return H5::DataSpace(static_cast<int>(dims.size()), dims.data(), maxdims.data());
}

// Creates, writes and closes a dataset through the C API, checking each call: the C++ wrapper's
// destructor would swallow a failed close (HDF5 writes the chunks there, so that is where a full
// disk shows) and retry it later, which crashes HDF5. Throws H5::DataSetIException on failure.
void WriteDataset(const H5::Group& g, const std::string& name, hid_t file_type, hid_t mem_type, const H5::DataSpace& space,
                  const H5::DSetCreatPropList& dcpl, const void* data, bool write) {
  const hid_t d = H5Dcreate2(g.getId(), name.c_str(), file_type, space.getId(), H5P_DEFAULT, dcpl.getId(), H5P_DEFAULT);
  if (d < 0) throw H5::DataSetIException("H5Dcreate2", "cannot create " + name);
  if (write && H5Dwrite(d, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) {
    H5Dclose(d);  // once, whatever it returns
    throw H5::DataSetIException("H5Dwrite", "cannot write " + name);
  }
  if (H5Dclose(d) < 0) throw H5::DataSetIException("H5Dclose", "cannot write " + name + " (closing it failed)");
}

template <class T>
void WriteArray(const H5::Group& g, const std::string& name, const T* data, const std::vector<hsize_t>& dims) {
  hsize_t n = 1;
  for (hsize_t x : dims) n *= x;
  WriteDataset(g, name, FileType(data).getId(), MemType(data).getId(), Space(dims), Dcpl(dims, sizeof(T)), data, n > 0);
}

// N x H x W x 3 uint8 images, one image per chunk (a reader fetching image t decompresses only
// that image), shuffled and deflated like every other dataset, no object times.
void WriteImages(const H5::Group& g, const std::string& name, const uint8_t* data, hsize_t n, int h, int w) {
  const std::vector<hsize_t> dims{n, static_cast<hsize_t>(h), static_cast<hsize_t>(w), 3};
  const hsize_t chunk[4] = {1, dims[1], dims[2], 3};
  H5::DSetCreatPropList p;
  p.setChunk(4, chunk);
  p.setShuffle();
  p.setDeflate(4);
  H5Pset_obj_track_times(p.getId(), false);
  WriteDataset(g, name, FileType(data).getId(), MemType(data).getId(), Space(dims), p, data, true);
}

void WriteStrings(const H5::Group& g, const std::string& name, const std::vector<std::string>& v) {
  const std::vector<hsize_t> dims{v.size()};
  const H5::StrType t = VlenUtf8();
  std::vector<const char*> p;
  for (const auto& s : v) p.push_back(s.c_str());
  WriteDataset(g, name, t.getId(), t.getId(), Space(dims), Dcpl(dims, sizeof(char*)), p.data(), !p.empty());
}

// Groups through the C API: the C++ wrapper cannot pass a group creation property list.
H5::Group CreateGroup(const H5::H5Location& parent, const std::string& name) {
  const hid_t gcpl = H5Pcreate(H5P_GROUP_CREATE);
  H5Pset_obj_track_times(gcpl, false);
  const hid_t id = H5Gcreate2(parent.getId(), name.c_str(), H5P_DEFAULT, gcpl, H5P_DEFAULT);
  H5Pclose(gcpl);
  if (id < 0) throw H5::GroupIException("CreateGroup", "H5Gcreate2 failed for " + name);
  H5Gclose(id);
  return parent.openGroup(name);
}

void AttrString(const H5::H5Object& o, const std::string& name, const std::string& value) {
  const H5::StrType t = VlenUtf8();
  H5::Attribute a = o.createAttribute(name, t, H5::DataSpace(H5S_SCALAR));
  a.write(t, value);
}

void AttrStrings(const H5::H5Object& o, const std::string& name, const std::vector<std::string>& v) {
  const H5::StrType t = VlenUtf8();
  const hsize_t n = v.size();
  H5::Attribute a = o.createAttribute(name, t, H5::DataSpace(1, &n));
  std::vector<const char*> p;
  for (const auto& s : v) p.push_back(s.c_str());
  a.write(t, p.data());
}

template <class T>
void AttrScalar(const H5::H5Object& o, const std::string& name, const H5::PredType& file_type, T value) {
  H5::Attribute a = o.createAttribute(name, file_type, H5::DataSpace(H5S_SCALAR));
  a.write(MemType(&value), &value);
}

std::vector<double> Columns(const std::vector<double>& m, int64_t rows, int first, int cols) {
  std::vector<double> out(static_cast<size_t>(rows * cols));
  for (int64_t r = 0; r < rows; ++r)
    std::memcpy(&out[r * cols], &m[r * kObsCols + first], sizeof(double) * cols);
  return out;
}

// ---------------------------------------------------------------------------------------------
// Reading

enum class Kind { kF64, kU8, kI64 };

const char* KindName(Kind k) { return k == Kind::kF64 ? "float64" : k == Kind::kU8 ? "uint8" : "int64"; }

std::string Describe(const H5::DataType& t) {
  const H5T_class_t c = t.getClass();
  const size_t bits = t.getSize() * 8;
  if (c == H5T_FLOAT) return "float" + std::to_string(bits);
  if (c == H5T_INTEGER) {
    const bool sgn = H5Tget_sign(t.getId()) == H5T_SGN_2;
    return std::string(sgn ? "int" : "uint") + std::to_string(bits);
  }
  if (c == H5T_STRING) return "string";
  return "HDF5 type class " + std::to_string(static_cast<int>(c));
}

bool Matches(const H5::DataType& t, Kind k) {
  const H5T_class_t c = t.getClass();
  switch (k) {
    case Kind::kF64: return c == H5T_FLOAT && t.getSize() == 8;
    case Kind::kU8: return c == H5T_INTEGER && t.getSize() == 1 && H5Tget_sign(t.getId()) == H5T_SGN_NONE;
    case Kind::kI64: return c == H5T_INTEGER && t.getSize() == 8 && H5Tget_sign(t.getId()) == H5T_SGN_2;
  }
  return false;
}

const H5::PredType& MemType(Kind k) {
  return k == Kind::kF64 ? H5::PredType::NATIVE_DOUBLE : k == Kind::kU8 ? H5::PredType::NATIVE_UINT8
                                                                        : H5::PredType::NATIVE_INT64;
}

}  // namespace

// -----------------------------------------------------------------------------------------------

bool NaturalLess(const std::string& a, const std::string& b) {
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    const bool da = std::isdigit(static_cast<unsigned char>(a[i])), db = std::isdigit(static_cast<unsigned char>(b[j]));
    if (da && db) {
      size_t ie = i, je = j;
      while (ie < a.size() && std::isdigit(static_cast<unsigned char>(a[ie]))) ++ie;
      while (je < b.size() && std::isdigit(static_cast<unsigned char>(b[je]))) ++je;
      // Compare the numbers by value: strip leading zeros, then by length, then digit by digit.
      size_t is = i, js = j;
      while (is + 1 < ie && a[is] == '0') ++is;
      while (js + 1 < je && b[js] == '0') ++js;
      if (ie - is != je - js) return ie - is < je - js;
      const int c = a.compare(is, ie - is, b, js, je - js);
      if (c != 0) return c < 0;
      if (ie - i != je - j) return ie - i < je - j;
      i = ie, j = je;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i, ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

const Episode* Dataset::Find(const std::string& name) const {
  for (const auto& e : episodes)
    if (e.name == name) return &e;
  return nullptr;
}

void ValidateInfo(const DatasetInfo& info, const std::string& where) {
  if (!Kinds().count(info.kind)) Fail(where, "kind: '" + Cite(info.kind) + "' is not one of expert, play, random");
  const std::string env = JsonChecker(info.env_json).Check();
  if (!env.empty()) Fail(where, "env_args: " + env);
  const std::string cfg = JsonChecker(info.config_json).Check();
  if (!cfg.empty()) Fail(where, "config: " + cfg);
  if (!(std::isfinite(info.control_hz) && info.control_hz > 0)) Fail(where, "control_hz: " + Num(info.control_hz) + " is not a positive number");
  if (!(std::isfinite(info.physics_hz) && info.physics_hz > 0)) Fail(where, "physics_hz: " + Num(info.physics_hz) + " is not a positive number");
  if (info.obs_names.size() != kObsCols)
    Fail(where, "obs_names: expected " + std::to_string(kObsCols) + " names, got " + std::to_string(info.obs_names.size()));
  if (info.action_names.size() != kActionCols)
    Fail(where, "action_names: expected " + std::to_string(kActionCols) + " names, got " + std::to_string(info.action_names.size()));
}

void ValidateEpisode(const Episode& e, const std::string& where, const std::string& kind) {
  const int64_t n = e.num_samples;
  if (!ValidName(e.name)) throw Error(where + ": '" + Cite(e.name) + "' is not a valid episode name");
  if (n < 1) throw Error(where + ": num_samples is " + std::to_string(n) + ", expected at least 1");
  auto size = [&](size_t got, int64_t cols, const char* what) {
    if (got != static_cast<size_t>(n * cols))
      throw Error(where + "/" + what + ": expected " + std::to_string(n) + (cols > 1 ? " x " + std::to_string(cols) : "") +
                  " values (" + std::to_string(n * cols) + "), got " + std::to_string(got));
  };
  size(e.actions.size(), kActionCols, "actions");
  size(e.obs_state.size(), kObsCols, "obs/state");
  size(e.next_obs_state.size(), kObsCols, "next_obs/state");
  size(e.lights.size(), kLightCols, "obs/lights");
  size(e.rewards.size(), 1, "rewards");
  size(e.dones.size(), 1, "dones");
  CheckFinite(e.actions, kActionCols, where + "/actions");
  CheckFinite(e.obs_state, kObsCols, where + "/obs/state");
  CheckFinite(e.next_obs_state, kObsCols, where + "/next_obs/state");
  CheckFinite(e.rewards, 1, where + "/rewards");
  CheckFlags(e.lights, kLightCols, where + "/obs/lights");
  CheckFlags(e.dones, 1, where + "/dones");
  if (e.dones.back() != 1) throw Error(where + "/dones: the last step is not done (robomimic's convention: 1 at the end)");
  const size_t k = e.keyframe_steps.size();
  if (k == 0) throw Error(where + "/states/keyframe_steps: empty, expected at least the state at step 0");
  if (e.keyframe_states.size() != k)
    throw Error(where + "/states: " + std::to_string(k) + " keyframe steps but " + std::to_string(e.keyframe_states.size()) +
                " keyframe states");
  if (e.keyframe_steps[0] != 0)
    throw Error(where + "/states/keyframe_steps: the first is " + std::to_string(e.keyframe_steps[0]) + ", expected 0");
  for (size_t i = 0; i < k; ++i) {
    const int64_t s = e.keyframe_steps[i];
    if (i > 0 && s <= e.keyframe_steps[i - 1])
      throw Error(where + "/states/keyframe_steps: [" + std::to_string(i) + "] = " + std::to_string(s) +
                  " does not increase (previous " + std::to_string(e.keyframe_steps[i - 1]) + ")");
    if (s > n)
      throw Error(where + "/states/keyframe_steps: [" + std::to_string(i) + "] = " + std::to_string(s) +
                  " is beyond the episode (num_samples " + std::to_string(n) + ")");
    if (e.keyframe_states[i].empty()) throw Error(where + "/states/bytes: keyframe " + std::to_string(i) + " is empty");
  }
  if (kind == "expert" && e.task.empty()) throw Error(where + ": an expert episode needs a task");
  if (e.has_rgb()) {
    if (e.rgb_height < 1 || e.rgb_width < 1)
      throw Error(where + "/obs/rgb: image size " + std::to_string(e.rgb_height) + " x " + std::to_string(e.rgb_width) +
                  " (height x width), expected both >= 1");
    const uint64_t want = static_cast<uint64_t>(n) * static_cast<uint64_t>(e.rgb_height) *
                          static_cast<uint64_t>(e.rgb_width) * 3;
    if (e.rgb.size() != want)
      throw Error(where + "/obs/rgb: expected " + std::to_string(n) + " x " + std::to_string(e.rgb_height) + " x " +
                  std::to_string(e.rgb_width) + " x 3 bytes (" + std::to_string(want) + "), got " +
                  std::to_string(e.rgb.size()));
  }
}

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

void ImportForeign(const std::string& in, const std::string& out, double timeout_s) {
  struct stat st;
  if (::stat(in.c_str(), &st) != 0) Fail(in, std::string("cannot open: ") + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) Fail(in, "not a regular file");
  int fds[2];
  if (::pipe(fds) != 0) Fail(in, std::string("cannot import: pipe: ") + std::strerror(errno));
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    Fail(in, std::string("cannot import: fork: ") + std::strerror(errno));
  }
  if (pid == 0) {
    // The child: any crash or hang of HDF5 ends here. One message line goes back through the pipe.
    ::close(fds[0]);
    ::alarm(static_cast<unsigned>(std::max(1.0, std::min(timeout_s, 1e6))));
    std::string msg;
    int code = 0;
    try {
      const DatasetReader r(in, true);
      std::vector<Episode> eps;
      for (const auto& n : r.episode_names()) eps.push_back(r.Read(n));
      WriteDataset(out, r.info(), eps, r.masks());
    } catch (const std::exception& e) {
      msg = e.what();
      code = 2;
    }
    size_t done = 0;
    while (done < msg.size()) {
      const ssize_t n = ::write(fds[1], msg.data() + done, msg.size() - done);
      if (n <= 0) break;
      done += static_cast<size_t>(n);
    }
    ::_exit(code);
  }
  ::close(fds[1]);
  std::string msg;
  char buf[4096];
  ssize_t n;
  while ((n = ::read(fds[0], buf, sizeof buf)) != 0) {
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) break;
    msg.append(buf, static_cast<size_t>(n));
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFSIGNALED(status)) {
    ::unlink((out + ".tmp." + std::to_string(pid)).c_str());  // the child's temporary (TempNameFor in the child)
    const int sig = WTERMSIG(status);
    if (sig == SIGALRM)
      Fail(in, "HDF5 did not finish reading it within " + std::to_string(static_cast<long>(timeout_s)) +
                   " s (damaged files can make HDF5 loop); nothing written to " + out);
    Fail(in, std::string("HDF5 crashed reading it (signal ") + std::to_string(sig) + ", " + strsignal(sig) +
                 "): the file is damaged; nothing written to " + out);
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    if (msg.empty()) msg = in + ": import failed (exit status " + std::to_string(WEXITSTATUS(status)) + ")";
    throw Error(msg);
  }
}

}  // namespace pg::dataset
