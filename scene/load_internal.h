// Internal to scene/: what the URDF, mesh and scene-file readers share. Not for other layers.
#pragma once
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include "core/error.h"
#include "core/hash.h"
#include "scene/model.h"

namespace fs = std::filesystem;

namespace pg::scene::internal {


// Collects urdfdom's console messages so that a parse failure becomes one error line.
class CaptureLog : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error.empty()) first_error = text;
  }
  std::string first_error;
};

inline std::string ReadFile(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, "cannot open " + what);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline Eigen::Isometry3d FromRpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  t.translation() = xyz;
  return t;
}

inline Eigen::Isometry3d FromUrdf(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return t;
}

inline bool IsInside(const fs::path& root, const fs::path& p) {
  auto r = root.begin(), q = p.begin();
  for (; r != root.end(); ++r, ++q) {
    if (q == p.end() || *r != *q) return false;
  }
  return true;
}

// Physical ranges every number must fall in before it reaches kinematics or Bullet (SI units).
// Finite but absurd values (a joint origin of 1e308, a mass of 1e200) would otherwise give NaN
// observations or a frozen world with exit 0. The ranges are generous for a table-top scene.
constexpr double kMaxLength = 100;      // m: positions, offsets, shape sizes
constexpr double kMaxAngle = 100;       // rad: rpy, joint limits of revolute joints
constexpr double kMaxMass = 1e5;        // kg
constexpr double kMaxInertia = 1e5;     // kg m^2
constexpr double kMaxForce = 1e6;       // N or N m: efforts, motor and friction forces
constexpr double kMaxVelocity = 1e4;    // m/s or rad/s
constexpr double kMaxMeshScale = 1e3;   // mesh scale factors
constexpr int kMaxLinkDepth = 64;       // links from a URDF's root to its deepest leaf
constexpr int kMaxXmlDepth = 64;        // element nesting in a URDF (the XML parser recurses)
constexpr size_t kMaxLinks = 1000;      // links in one URDF

inline std::string NumText(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// Throws "<where>: <what> is <v>, expected a finite number in [lo, hi]" unless lo <= v <= hi.
inline void CheckRange(double v, double lo, double hi, const std::string& where, const std::string& what) {
  if (std::isfinite(v) && v >= lo && v <= hi) return;
  Fail(where, what + " is " + NumText(v) + ", expected a finite number in [" + NumText(lo) + ", " + NumText(hi) + "]");
}
inline void CheckPose(const urdf::Pose& p, const std::string& where, const std::string& what) {
  for (double v : {p.position.x, p.position.y, p.position.z}) CheckRange(v, -kMaxLength, kMaxLength, where, what + " xyz");
  for (double v : {p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w}) CheckRange(v, -1, 1, where, what + " rotation");
  const double n = p.rotation.x * p.rotation.x + p.rotation.y * p.rotation.y + p.rotation.z * p.rotation.z +
                   p.rotation.w * p.rotation.w;
  if (!(n > 0.5)) Fail(where, what + " rotation is degenerate");
}

// The deepest element nesting of an XML text, without parsing it (comments, CDATA, processing
// instructions, declarations and quoted attribute values skipped). TinyXML recurses once per
// level, so a hostile file nested a million deep would overflow the stack inside urdfdom.
inline int XmlDepth(const std::string& t) {
  int depth = 0, deepest = 0;
  size_t i = 0;
  auto skip_to = [&](const char* end) {
    const size_t e = t.find(end, i);
    i = e == std::string::npos ? t.size() : e + std::strlen(end);
  };
  while (i < t.size()) {
    if (t[i] != '<') { ++i; continue; }
    if (t.compare(i, 4, "<!--") == 0) { skip_to("-->"); continue; }
    if (t.compare(i, 9, "<![CDATA[") == 0) { skip_to("]]>"); continue; }
    if (t.compare(i, 2, "<?") == 0) { skip_to("?>"); continue; }
    if (t.compare(i, 2, "<!") == 0) { skip_to(">"); continue; }
    const bool closing = t.compare(i, 2, "</") == 0;
    // Scan the tag to its '>' (quotes may hold '>').
    size_t j = i + 1;
    char quote = 0;
    for (; j < t.size(); ++j) {
      if (quote) { if (t[j] == quote) quote = 0; }
      else if (t[j] == '"' || t[j] == '\'') quote = t[j];
      else if (t[j] == '>') break;
    }
    const bool self_closing = j < t.size() && j > i && t[j - 1] == '/';
    if (closing) --depth;
    else if (!self_closing) deepest = std::max(deepest, ++depth);
    i = j + 1;
  }
  return deepest;
}

// urdfdom silently drops an element whose numbers do not parse as it likes (a NaN in a
// <collision> origin made the collision vanish, and the error came later: "needs a collision
// shape"). So every numeric attribute is checked in the text first: each of its numbers finite.
inline void CheckNumericAttributes(const std::string& t, const std::string& file) {
  static const std::set<std::string> numeric{"xyz",    "rpy",   "value",  "size", "radius", "length", "scale",
                                             "lower",  "upper", "effort", "velocity", "damping", "friction", "rgba",
                                             "ixx",    "ixy",   "ixz",    "iyy",  "iyz",    "izz"};
  for (size_t eq = t.find('='); eq != std::string::npos; eq = t.find('=', eq + 1)) {
    size_t k = eq;
    while (k > 0 && t[k - 1] == ' ') --k;
    size_t n = k;
    while (n > 0 && (std::isalpha(static_cast<unsigned char>(t[n - 1])) || t[n - 1] == '_')) --n;
    if (n == k || !numeric.count(t.substr(n, k - n))) continue;
    size_t q = eq + 1;
    while (q < t.size() && t[q] == ' ') ++q;
    if (q >= t.size() || (t[q] != '"' && t[q] != '\'')) continue;
    const size_t close = t.find(t[q], q + 1);
    if (close == std::string::npos) continue;
    const std::string value = t.substr(q + 1, close - q - 1);
    std::istringstream words(value);
    for (std::string w; words >> w;) {
      char* end = nullptr;
      const double v = std::strtod(w.c_str(), &end);
      if (end != w.c_str() && *end == '\0' && !std::isfinite(v)) {
        const size_t line = 1 + static_cast<size_t>(std::count(t.begin(), t.begin() + static_cast<long>(n), '\n'));
        Fail(file + ":" + std::to_string(line),
             "attribute " + t.substr(n, k - n) + "=\"" + Cite(value) + "\" holds a non-finite number");
      }
    }
    eq = close;
  }
}

// Loads (and caches) a triangle mesh; `where` names the URDF element for errors.
class MeshCache {
 public:
  MeshCache(fs::path root, Hasher* hasher) : root_(std::move(root)), hasher_(hasher) {}

  // Resolves a URDF mesh filename relative to the URDF's directory, inside the models root.
  std::string Resolve(const std::string& filename, const fs::path& urdf_dir,
                      const std::string& where) const {
    if (filename.empty()) Fail(where, "mesh filename is empty");
    if (filename.find("://") != std::string::npos)
      Fail(where, "mesh '" + Cite(filename) + "': URIs (package://, file://) are not supported; use a path relative to the URDF");
    fs::path p = fs::path(filename);
    if (p.is_absolute()) Fail(where, "mesh '" + Cite(filename) + "' is absolute; use a path relative to the URDF");
    fs::path full = fs::weakly_canonical(urdf_dir / p);
    if (!IsInside(root_, full)) Fail(where, "mesh '" + Cite(filename) + "' resolves outside the models root");
    if (!fs::is_regular_file(full)) Fail(where, "mesh file '" + Cite(filename) + "' not found");
    return full.lexically_relative(root_).string();
  }

  std::shared_ptr<const Mesh> Load(const std::string& rel, const Eigen::Vector3d& scale,
                                   const std::string& where) {
    std::ostringstream key;
    key.precision(17);
    key << rel << "|" << scale.transpose();
    auto it = cache_.find(key.str());
    if (it != cache_.end()) return it->second;
    const std::string full = (root_ / rel).string();
    hasher_->String(ReadFile(full, "mesh"));
    Assimp::Importer importer;
    importer.SetPropertyFloat(AI_CONFIG_PP_GSN_MAX_SMOOTHING_ANGLE, 45.0f);
    const aiScene* sc = importer.ReadFile(
        full, aiProcess_Triangulate | aiProcess_GenSmoothNormals |
                  aiProcess_PreTransformVertices);
    if (!sc || !sc->mRootNode) Fail(where, "cannot read mesh '" + rel + "': " + importer.GetErrorString());
    auto mesh = std::make_shared<Mesh>();
    for (unsigned m = 0; m < sc->mNumMeshes; ++m) {
      const aiMesh* am = sc->mMeshes[m];
      const uint32_t base = static_cast<uint32_t>(mesh->vertices.size());
      for (unsigned v = 0; v < am->mNumVertices; ++v) {
        const aiVector3D& p = am->mVertices[v];
        Eigen::Vector3f pv(float(p.x * scale.x()), float(p.y * scale.y()), float(p.z * scale.z()));
        if (!pv.allFinite()) Fail(where, "mesh '" + rel + "' has a non-finite vertex");
        if (!(pv.cwiseAbs().maxCoeff() <= kMaxLength)) Fail(where, "mesh '" + rel + "' has a vertex farther than 100 m out");
        mesh->vertices.push_back(pv);
        Eigen::Vector3f n(0, 0, 1);
        if (am->mNormals) n = Eigen::Vector3f(am->mNormals[v].x, am->mNormals[v].y, am->mNormals[v].z);
        if (!n.allFinite() || n.norm() < 1e-6f) n = Eigen::Vector3f(0, 0, 1);
        mesh->normals.push_back(n.normalized());
      }
      for (unsigned f = 0; f < am->mNumFaces; ++f) {
        if (am->mFaces[f].mNumIndices != 3) continue;
        for (int k = 0; k < 3; ++k) mesh->indices.push_back(base + am->mFaces[f].mIndices[k]);
      }
    }
    if (mesh->vertices.size() < 4 || mesh->indices.empty())
      Fail(where, "mesh '" + rel + "' has no triangles");
    cache_[key.str()] = mesh;
    return mesh;
  }

 private:
  fs::path root_;
  Hasher* hasher_;
  std::map<std::string, std::shared_ptr<const Mesh>> cache_;
};


// A URDF geometry element as a Shape (boxes, cylinders, spheres, meshes through `meshes`).
Shape ConvertGeometry(const urdf::GeometrySharedPtr& g, const fs::path& urdf_dir, MeshCache* meshes,
                      const std::string& where);

// Converts one URDF into a Body (links in depth-first order from the root).
void LoadUrdf(const fs::path& root, const std::string& rel, Body* body, MeshCache* meshes,
              Hasher* hasher);

}  // namespace pg::scene::internal
