// Internal to dataset/: the helpers the writer, the reader and the importer share (HDF5 types and
// writes, error texts, the user-block seal). Not for other layers.
#pragma once

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <H5Cpp.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/files.h"
#include "core/hash.h"
#include "core/json_file.h"
#include "dataset/dataset.h"

namespace pg::dataset::internal {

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

inline const std::set<std::string>& Kinds() {
  static const std::set<std::string> k{"expert", "play", "random"};
  return k;
}

inline std::string Dims(const std::vector<hsize_t>& d) {
  if (d.empty()) return "a scalar";
  std::string s;
  for (size_t i = 0; i < d.size(); ++i) s += (i ? " x " : "") + std::to_string(d[i]);
  return s;
}

inline std::string Num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// "" if `s` is valid JSON (RFC 8259, parsed by nlohmann with the nesting capped), else what is
// wrong: enough to refuse a truncated or hand-mangled env_args / config string.
inline std::string JsonProblem(const std::string& s) {
  try {
    CheckJsonDepth(s, "", 200);
  } catch (const Error&) {
    return "invalid JSON (nested too deeply)";
  }
  // Syntax only, as the dataset format has always checked it: nlohmann also insists on valid
  // UTF-8, which a scene file name written byte for byte (e.g. Latin-1) need not be, and files
  // holding such a name must stay readable. Bytes >= 0x80 are therefore checked as letters.
  std::string ascii = s;
  for (char& ch : ascii)
    if (static_cast<unsigned char>(ch) >= 0x80) ch = 'x';
  try {
    const auto parsed = nlohmann::json::parse(ascii);
    (void)parsed;
  } catch (const nlohmann::json::exception& e) {
    std::string what = e.what();  // "[json.exception.parse_error.101] parse error at line 1, column 7: ..."
    const size_t b = what.find("] ");
    if (what.rfind("[json.exception.", 0) == 0 && b != std::string::npos) what = what.substr(b + 2);
    return "invalid JSON (" + what + ")";
  }
  return "";
}

// The innermost message of HDF5's error stack (e.g. "truncated file: eof = 3000, ..."), which says
// more than the C++ exception's "H5Fopen failed"; the stack is then cleared.
inline herr_t InnermostError(unsigned n, const H5E_error2_t* err, void* out) {
  if (n == 0 && err && err->desc && *err->desc) *static_cast<std::string*>(out) = err->desc;
  return 0;
}
// HDF5 prints its error stack (HDF5-DIAG, dozens of lines) on every failure unless told not to.
inline void QuietHdf5() {
  H5::Exception::dontPrint();
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

// The system's reason for a failed HDF5 write or close, e.g. "; No space left on device" (HDF5's
// own message says only "file write failed"). Empty when errno holds nothing useful.
inline std::string IoCause(int err) {
  if (err == ENOSPC || err == EDQUOT || err == EIO || err == EROFS || err == EFBIG || err == EACCES || err == EPERM)
    return std::string("; ") + std::strerror(err);
  return "";
}

inline std::string Detail(const H5::Exception& e) {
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

inline void WriteUserBlock(const std::string& file, const std::string& text, const std::string& where) {
  std::string block(kUserBlock, '\0');
  block.replace(0, text.size(), text);
  const int fd = ::open(file.c_str(), O_WRONLY | O_CLOEXEC);
  bool ok = fd >= 0 && ::pwrite(fd, block.data(), block.size(), 0) == static_cast<ssize_t>(block.size());
  std::string why = std::strerror(errno);
  if (fd >= 0 && ::close(fd) != 0 && ok) ok = false, why = std::strerror(errno);
  if (!ok) Fail(where, "cannot write the header of " + file + ": " + why);
}

// Hash of the bytes after the user block, and their count (+ the block) = the file size.
inline bool HashContent(const std::string& file, uint64_t* hash, uint64_t* size) {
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

inline bool ValidName(const std::string& n) { return !n.empty() && n != "." && n != ".." && n.find('/') == std::string::npos; }

// Checks that every element of a rows x cols matrix is finite; `names` labels the columns.
inline void CheckFinite(const std::vector<double>& v, int64_t cols, const std::string& where,
                 const std::vector<std::string>& names = {}) {
  for (size_t i = 0; i < v.size(); ++i) {
    if (std::isfinite(v[i])) continue;
    const int64_t r = static_cast<int64_t>(i) / cols, c = static_cast<int64_t>(i) % cols;
    std::string col = cols > 1 ? ", column " + std::to_string(c) : "";
    if (cols > 1 && c < static_cast<int64_t>(names.size())) col += " (" + names[c] + ")";
    throw Error(where + ": row " + std::to_string(r) + col + " is not finite (" + Num(v[i]) + ")");
  }
}

inline void CheckFlags(const std::vector<uint8_t>& v, int64_t cols, const std::string& where) {
  for (size_t i = 0; i < v.size(); ++i)
    if (v[i] > 1)
      throw Error(where + ": row " + std::to_string(i / cols) + (cols > 1 ? ", column " + std::to_string(i % cols) : "") +
                  " is " + std::to_string(v[i]) + ", expected 0 or 1");
}

// ---------------------------------------------------------------------------------------------
// Writing

// Types as stored in the file.
inline const H5::PredType& FileType(const double*) { return H5::PredType::IEEE_F64LE; }
inline const H5::PredType& FileType(const uint8_t*) { return H5::PredType::STD_U8LE; }
inline const H5::PredType& FileType(const int64_t*) { return H5::PredType::STD_I64LE; }
inline const H5::PredType& MemType(const double*) { return H5::PredType::NATIVE_DOUBLE; }
inline const H5::PredType& MemType(const uint8_t*) { return H5::PredType::NATIVE_UINT8; }
inline const H5::PredType& MemType(const int64_t*) { return H5::PredType::NATIVE_INT64; }
inline const H5::PredType& MemType(const uint64_t*) { return H5::PredType::NATIVE_UINT64; }

inline H5::StrType VlenUtf8() {
  H5::StrType t(H5::PredType::C_S1, H5T_VARIABLE);
  t.setCset(H5T_CSET_UTF8);
  return t;
}

// Chunked (about 256 KiB per chunk along the first dimension), shuffled, deflated, no object times.
inline H5::DSetCreatPropList Dcpl(const std::vector<hsize_t>& dims, size_t elem_bytes) {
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

inline H5::DataSpace Space(const std::vector<hsize_t>& dims) {
  // A zero-length first dimension needs an extendible space (chunk dims must fit the maximum).
  std::vector<hsize_t> maxdims = dims;
  if (!dims.empty() && dims[0] == 0) maxdims[0] = H5S_UNLIMITED;
  return H5::DataSpace(static_cast<int>(dims.size()), dims.data(), maxdims.data());
}

// Creates, writes and closes a dataset through the C API, checking each call: the C++ wrapper's
// destructor would swallow a failed close (HDF5 writes the chunks there, so that is where a full
// disk shows) and retry it later, which crashes HDF5. Throws H5::DataSetIException on failure.
inline void WriteDataset(const H5::Group& g, const std::string& name, hid_t file_type, hid_t mem_type, const H5::DataSpace& space,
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
inline void WriteImages(const H5::Group& g, const std::string& name, const uint8_t* data, hsize_t n, int h, int w) {
  const std::vector<hsize_t> dims{n, static_cast<hsize_t>(h), static_cast<hsize_t>(w), 3};
  const hsize_t chunk[4] = {1, dims[1], dims[2], 3};
  H5::DSetCreatPropList p;
  p.setChunk(4, chunk);
  p.setShuffle();
  p.setDeflate(4);
  H5Pset_obj_track_times(p.getId(), false);
  WriteDataset(g, name, FileType(data).getId(), MemType(data).getId(), Space(dims), p, data, true);
}

inline void WriteStrings(const H5::Group& g, const std::string& name, const std::vector<std::string>& v) {
  const std::vector<hsize_t> dims{v.size()};
  const H5::StrType t = VlenUtf8();
  std::vector<const char*> p;
  for (const auto& s : v) p.push_back(s.c_str());
  WriteDataset(g, name, t.getId(), t.getId(), Space(dims), Dcpl(dims, sizeof(char*)), p.data(), !p.empty());
}

// Groups through the C API: the C++ wrapper cannot pass a group creation property list.
inline H5::Group CreateGroup(const H5::H5Location& parent, const std::string& name) {
  const hid_t gcpl = H5Pcreate(H5P_GROUP_CREATE);
  H5Pset_obj_track_times(gcpl, false);
  const hid_t id = H5Gcreate2(parent.getId(), name.c_str(), H5P_DEFAULT, gcpl, H5P_DEFAULT);
  H5Pclose(gcpl);
  if (id < 0) throw H5::GroupIException("CreateGroup", "H5Gcreate2 failed for " + name);
  H5Gclose(id);
  return parent.openGroup(name);
}

inline void AttrString(const H5::H5Object& o, const std::string& name, const std::string& value) {
  const H5::StrType t = VlenUtf8();
  H5::Attribute a = o.createAttribute(name, t, H5::DataSpace(H5S_SCALAR));
  a.write(t, value);
}

inline void AttrStrings(const H5::H5Object& o, const std::string& name, const std::vector<std::string>& v) {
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

inline std::vector<double> Columns(const std::vector<double>& m, int64_t rows, int first, int cols) {
  std::vector<double> out(static_cast<size_t>(rows * cols));
  for (int64_t r = 0; r < rows; ++r)
    std::memcpy(&out[r * cols], &m[r * kObsCols + first], sizeof(double) * cols);
  return out;
}

// ---------------------------------------------------------------------------------------------
// Reading

enum class Kind { kF64, kU8, kI64 };

inline const char* KindName(Kind k) { return k == Kind::kF64 ? "float64" : k == Kind::kU8 ? "uint8" : "int64"; }

inline std::string Describe(const H5::DataType& t) {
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

inline bool Matches(const H5::DataType& t, Kind k) {
  const H5T_class_t c = t.getClass();
  switch (k) {
    case Kind::kF64: return c == H5T_FLOAT && t.getSize() == 8;
    case Kind::kU8: return c == H5T_INTEGER && t.getSize() == 1 && H5Tget_sign(t.getId()) == H5T_SGN_NONE;
    case Kind::kI64: return c == H5T_INTEGER && t.getSize() == 8 && H5Tget_sign(t.getId()) == H5T_SGN_2;
  }
  return false;
}

inline const H5::PredType& MemType(Kind k) {
  return k == Kind::kF64 ? H5::PredType::NATIVE_DOUBLE : k == Kind::kU8 ? H5::PredType::NATIVE_UINT8
                                                                        : H5::PredType::NATIVE_INT64;
}

}  // namespace pg::dataset::internal
