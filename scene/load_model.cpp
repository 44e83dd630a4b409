// LoadModel: scene file parser, URDF (urdfdom) and mesh (assimp) loading.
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

namespace pg {

namespace scene {
namespace {

// Collects urdfdom's console messages so that a parse failure becomes one error line.
class CaptureLog : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error.empty()) first_error = text;
  }
  std::string first_error;
};

std::string ReadFile(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, "cannot open " + what);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Eigen::Isometry3d FromRpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  t.translation() = xyz;
  return t;
}

Eigen::Isometry3d FromUrdf(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return t;
}

bool IsInside(const fs::path& root, const fs::path& p) {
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

std::string NumText(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// Throws "<where>: <what> is <v>, expected a finite number in [lo, hi]" unless lo <= v <= hi.
void CheckRange(double v, double lo, double hi, const std::string& where, const std::string& what) {
  if (std::isfinite(v) && v >= lo && v <= hi) return;
  Fail(where, what + " is " + NumText(v) + ", expected a finite number in [" + NumText(lo) + ", " + NumText(hi) + "]");
}
void CheckPose(const urdf::Pose& p, const std::string& where, const std::string& what) {
  for (double v : {p.position.x, p.position.y, p.position.z}) CheckRange(v, -kMaxLength, kMaxLength, where, what + " xyz");
  for (double v : {p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w}) CheckRange(v, -1, 1, where, what + " rotation");
  const double n = p.rotation.x * p.rotation.x + p.rotation.y * p.rotation.y + p.rotation.z * p.rotation.z +
                   p.rotation.w * p.rotation.w;
  if (!(n > 0.5)) Fail(where, what + " rotation is degenerate");
}

// The deepest element nesting of an XML text, without parsing it (comments, CDATA, processing
// instructions, declarations and quoted attribute values skipped). TinyXML recurses once per
// level, so a hostile file nested a million deep would overflow the stack inside urdfdom.
int XmlDepth(const std::string& t) {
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
void CheckNumericAttributes(const std::string& t, const std::string& file) {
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

Shape ConvertGeometry(const urdf::GeometrySharedPtr& g, const fs::path& urdf_dir, MeshCache* meshes,
                      const std::string& where) {
  if (!g) Fail(where, "missing <geometry>");
  Shape s;
  switch (g->type) {
    case urdf::Geometry::BOX: {
      auto b = std::static_pointer_cast<urdf::Box>(g);
      s.kind = ShapeKind::kBox;
      s.box_size = Eigen::Vector3d(b->dim.x, b->dim.y, b->dim.z);
      if (!(s.box_size.array() > 0).all()) Fail(where, "box size must be positive");
      for (int i = 0; i < 3; ++i) CheckRange(s.box_size[i], 1e-6, kMaxLength, where, "box size");
      break;
    }
    case urdf::Geometry::SPHERE: {
      s.kind = ShapeKind::kSphere;
      s.radius = std::static_pointer_cast<urdf::Sphere>(g)->radius;
      if (!(s.radius > 0)) Fail(where, "sphere radius must be positive");
      CheckRange(s.radius, 1e-6, kMaxLength, where, "sphere radius");
      break;
    }
    case urdf::Geometry::CYLINDER: {
      auto c = std::static_pointer_cast<urdf::Cylinder>(g);
      s.kind = ShapeKind::kCylinder;
      s.radius = c->radius;
      s.length = c->length;
      if (!(s.radius > 0) || !(s.length > 0)) Fail(where, "cylinder radius and length must be positive");
      CheckRange(s.radius, 1e-6, kMaxLength, where, "cylinder radius");
      CheckRange(s.length, 1e-6, kMaxLength, where, "cylinder length");
      break;
    }
    case urdf::Geometry::MESH: {
      auto m = std::static_pointer_cast<urdf::Mesh>(g);
      s.kind = ShapeKind::kMesh;
      for (double v : {m->scale.x, m->scale.y, m->scale.z}) CheckRange(v, 1e-6, kMaxMeshScale, where, "mesh scale");
      s.mesh_file = meshes->Resolve(m->filename, urdf_dir, where);
      s.mesh = meshes->Load(s.mesh_file, Eigen::Vector3d(m->scale.x, m->scale.y, m->scale.z), where);
      break;
    }
    default:
      Fail(where, "unsupported geometry type");
  }
  return s;
}

// Converts one URDF into a Body (links in depth-first order from the root).
void LoadUrdf(const fs::path& root, const std::string& rel, Body* body, MeshCache* meshes,
              Hasher* hasher) {
  const std::string full = (root / rel).string();
  const std::string text = ReadFile(full, "URDF");
  hasher->String(text);
  if (XmlDepth(text) > kMaxXmlDepth)
    Fail(full, "invalid URDF: elements nested deeper than " + std::to_string(kMaxXmlDepth) + " levels");
  CheckNumericAttributes(text, full);
  CaptureLog capture;
  console_bridge::useOutputHandler(&capture);
  urdf::ModelInterfaceSharedPtr u = urdf::parseURDF(text);
  console_bridge::restorePreviousOutputHandler();
  if (!u) Fail(full, "invalid URDF: " + (capture.first_error.empty() ? std::string("parse failed") : Cite(capture.first_error, 200)));
  // urdfdom's links own their children: a loop is a shared_ptr cycle that would leak. Whatever
  // happens below, the child lists are cleared when this function returns.
  struct BreakCycles {
    urdf::ModelInterfaceSharedPtr m;
    ~BreakCycles() {
      for (auto& [name, link] : m->links_)
        if (link) link->child_links.clear(), link->child_joints.clear();
    }
  } break_cycles{u};
  if (!u->getRoot()) Fail(full, "invalid URDF: no root link");
  if (u->links_.size() > kMaxLinks) Fail(full, "invalid URDF: more than " + std::to_string(kMaxLinks) + " links");
  // Loops: urdfdom gives every link the last joint naming it as child, so a joint back to an
  // ancestor (or to the link itself) makes the link tree a cycle that a visitor would follow forever.
  for (const auto& [name, j] : u->joints_) {
    if (j->parent_link_name == j->child_link_name)
      Fail(full + ": joint '" + Cite(name) + "'", "link '" + Cite(j->child_link_name) + "' is its own parent");
  }
  std::set<std::string> children;
  for (const auto& [name, j] : u->joints_)
    if (!children.insert(j->child_link_name).second)
      Fail(full + ": joint '" + Cite(name) + "'", "link '" + Cite(j->child_link_name) +
                                                   "' is the child of two joints (a kinematic loop; only trees are supported)");
  std::set<const urdf::Link*> seen;
  const fs::path dir = fs::path(full).parent_path();

  std::function<void(const urdf::LinkConstSharedPtr&, int, int)> visit = [&](const urdf::LinkConstSharedPtr& ul, int parent,
                                                                               int depth) {
    Link l;
    l.name = ul->name;
    l.parent = parent;
    const std::string where = full + ": link '" + Cite(l.name) + "'";
    if (!seen.insert(ul.get()).second) Fail(where, "reached twice: the joints form a loop (only trees are supported)");
    if (depth > kMaxLinkDepth) Fail(where, "more than " + std::to_string(kMaxLinkDepth) + " links deep");
    if (parent >= 0) {
      const urdf::JointConstSharedPtr& j = ul->parent_joint;
      l.joint_name = j->name;
      const std::string jwhere = full + ": joint '" + Cite(j->name) + "'";
      switch (j->type) {
        case urdf::Joint::FIXED: l.joint = JointType::kFixed; break;
        case urdf::Joint::REVOLUTE: l.joint = JointType::kRevolute; break;
        case urdf::Joint::PRISMATIC: l.joint = JointType::kPrismatic; break;
        default: Fail(jwhere, "only fixed, revolute and prismatic joints are supported");
      }
      CheckPose(j->parent_to_joint_origin_transform, jwhere, "origin");
      l.joint_origin = FromUrdf(j->parent_to_joint_origin_transform);
      if (l.joint != JointType::kFixed) {
        for (double v : {j->axis.x, j->axis.y, j->axis.z}) CheckRange(v, -kMaxLength, kMaxLength, jwhere, "axis");
        l.axis = Eigen::Vector3d(j->axis.x, j->axis.y, j->axis.z);
        if (!(l.axis.norm() > 1e-9)) Fail(jwhere, "axis must be non-zero");
        l.axis.normalize();
        if (!j->limits) Fail(jwhere, "movable joints need a <limit>");
        l.lower = j->limits->lower;
        l.upper = j->limits->upper;
        l.effort = j->limits->effort;
        l.velocity = j->limits->velocity;
        if (!(l.lower <= l.upper)) Fail(jwhere, "limit lower > upper");
        const double span = l.joint == JointType::kRevolute ? kMaxAngle : kMaxLength;
        CheckRange(l.lower, -span, span, jwhere, "limit lower");
        CheckRange(l.upper, -span, span, jwhere, "limit upper");
        CheckRange(l.effort, 0, kMaxForce, jwhere, "limit effort");
        CheckRange(l.velocity, 0, kMaxVelocity, jwhere, "limit velocity");
      }
    }
    if (ul->inertial) {
      l.mass = ul->inertial->mass;
      CheckPose(ul->inertial->origin, where, "<inertial> origin");
      l.inertial_origin = FromUrdf(ul->inertial->origin);
      const auto& in = *ul->inertial;
      CheckRange(l.mass, 0, kMaxMass, where, "mass");
      for (double v : {in.ixx, in.iyy, in.izz}) CheckRange(v, 0, kMaxInertia, where, "inertia");
      for (double v : {in.ixy, in.ixz, in.iyz}) CheckRange(v, -kMaxInertia, kMaxInertia, where, "inertia");
      const double off = std::abs(in.ixy) + std::abs(in.ixz) + std::abs(in.iyz);
      if (off > 1e-9 * (in.ixx + in.iyy + in.izz))
        Fail(where, "inertia must be diagonal in the inertial frame (rotate <inertial><origin> instead)");
      l.inertia_diag = Eigen::Vector3d(in.ixx, in.iyy, in.izz);
      if (!(l.mass >= 0) || !(l.inertia_diag.array() >= 0).all()) Fail(where, "negative mass or inertia");
    }
    for (const auto& c : ul->collision_array) {
      Collision col;
      CheckPose(c->origin, where + " <collision>", "origin");
      col.origin = FromUrdf(c->origin);
      col.shape = ConvertGeometry(c->geometry, dir, meshes, where + " <collision>");
      l.collisions.push_back(col);
    }
    for (const auto& v : ul->visual_array) {
      Visual vis;
      CheckPose(v->origin, where + " <visual>", "origin");
      vis.origin = FromUrdf(v->origin);
      vis.shape = ConvertGeometry(v->geometry, dir, meshes, where + " <visual>");
      if (v->material) {
        vis.material = v->material->name;
        const auto& c = v->material->color;
        for (double x : {c.r, c.g, c.b, c.a}) CheckRange(x, 0, 1, where + " <visual>", "material colour");
        vis.rgba = Eigen::Vector4d(c.r, c.g, c.b, c.a);
        if (!v->material->texture_filename.empty()) Fail(where, "textures are not supported");
      }
      l.visuals.push_back(vis);
    }
    const int self = static_cast<int>(body->links.size());
    body->links.push_back(l);
    for (const auto& child : ul->child_links) visit(child, self, depth + 1);
  };
  visit(u->getRoot(), -1, 0);
  if (seen.size() != u->links_.size())
    Fail(full, "invalid URDF: " + std::to_string(u->links_.size() - seen.size()) +
                   " link(s) not connected to the root (a kinematic loop?)");
}

struct LineReader {
  std::string file;
  int line = 0;
  std::vector<std::string> tok;
  size_t pos = 0;

  std::string Where() const { return file + ":" + std::to_string(line); }
  [[noreturn]] void Error(const std::string& what) const { Fail(Where(), what); }
  bool More() const { return pos < tok.size(); }
  std::string Word(const char* what) {
    if (!More()) Error(std::string("expected ") + what + " after '" + Cite(tok[pos - 1]) + "'");
    return tok[pos++];
  }
  // Every number of a scene file must be finite and within [lo, hi] (the default: 1e6 in size).
  double Number(const char* what, double lo = -1e6, double hi = 1e6) {
    const std::string w = Word(what);
    char* end = nullptr;
    const double v = std::strtod(w.c_str(), &end);
    if (end == w.c_str() || *end != '\0') Error(std::string("expected a number for ") + what + ", got '" + Cite(w) + "'");
    if (!std::isfinite(v)) Error(std::string(what) + " must be finite, got '" + Cite(w) + "'");
    if (v < lo || v > hi)
      Error(std::string(what) + " is " + Cite(w) + ", expected a number in [" + NumText(lo) + ", " + NumText(hi) + "]");
    return v;
  }
  Eigen::Vector3d Vec3(const char* what, double lo = -kMaxLength, double hi = kMaxLength) {
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) v[i] = Number(what, lo, hi);
    return v;
  }
  void Expect(const char* key) {
    const std::string w = Word(key);
    if (w != key) Error(std::string("expected '") + key + "', got '" + Cite(w) + "'");
  }
  void End() const {
    if (More()) Error("unexpected '" + Cite(tok[pos]) + "'");
  }
};

}  // namespace

int Model::FindBody(const std::string& name) const {
  for (size_t i = 0; i < bodies.size(); ++i)
    if (bodies[i].name == name) return static_cast<int>(i);
  return -1;
}

LinkRef Model::Resolve(const std::string& ref) const {
  LinkRef r;
  const size_t colon = ref.find(':');
  const std::string bname = ref.substr(0, colon);
  const int b = FindBody(bname);
  if (b < 0) return r;
  if (colon == std::string::npos) return LinkRef{b, 0};
  const std::string lname = ref.substr(colon + 1);
  const auto& links = bodies[b].links;
  for (size_t i = 0; i < links.size(); ++i)
    if (links[i].name == lname || (!links[i].joint_name.empty() && links[i].joint_name == lname))
      return LinkRef{b, static_cast<int>(i)};
  return r;
}

int Model::FreeIndex(const std::string& name) const {
  const int b = FindBody(name);
  return b < 0 ? -1 : bodies[b].free_index;
}

std::string DefaultScenePath() {
  if (const char* scene = std::getenv("PG_SCENE")) return scene;
  if (const char* env = std::getenv("PG_MODELS")) return (fs::path(env) / "playground.scene").string();
#ifdef PG_MODELS_DIR
  return (fs::path(PG_MODELS_DIR) / "playground.scene").string();
#else
  return "models/playground.scene";
#endif
}

std::shared_ptr<const Model> LoadModel(const std::string& scene_path) {
  auto model = std::make_shared<Model>();
  Model& m = *model;
  m.scene_file = scene_path;
  if (!fs::is_regular_file(scene_path)) Fail(scene_path, "scene file not found");
  const fs::path root = fs::weakly_canonical(fs::absolute(scene_path)).parent_path();
  m.root_dir = root.string();
  Hasher hasher;
  const std::string text = ReadFile(scene_path, "scene file");
  hasher.String(text);
  MeshCache meshes(root, &hasher);

  LineReader r;
  r.file = scene_path;
  std::istringstream lines(text);
  std::string raw;
  std::map<std::string, Material> materials;
  std::vector<std::pair<LineReader, std::string>> deferred;  // need all bodies first
  bool saw_camera = false;
  while (std::getline(lines, raw)) {
    ++r.line;
    const size_t hash = raw.find('#');
    if (hash != std::string::npos) raw.resize(hash);
    std::istringstream ws(raw);
    r.tok.clear();
    r.pos = 0;
    for (std::string w; ws >> w;) r.tok.push_back(w);
    if (r.tok.empty()) continue;
    const std::string key = r.Word("directive");
    if (key == "physics_hz") {
      m.physics_hz = r.Number("physics_hz", 1, 100000);
    } else if (key == "control_hz") {
      m.control_hz = r.Number("control_hz", 0.1, 10000);
    } else if (key == "gravity") {
      m.gravity = r.Vec3("gravity", -1000, 1000);
    } else if (key == "solver_iterations") {
      const double it = r.Number("solver_iterations");
      if (it < 1 || it > 1000 || it != std::floor(it)) r.Error("solver_iterations must be an integer in [1, 1000]");
      m.solver_iterations = static_cast<int>(it);
    } else if (key == "solver_residual") {
      m.solver_residual = r.Number("solver_residual", 0, 1e6);
      if (m.solver_residual < 0) r.Error("solver_residual must be >= 0");
    } else if (key == "body") {
      Body b;
      b.name = r.Word("body name");
      if (b.name.find(':') != std::string::npos) r.Error("body names may not contain ':'");
      if (m.FindBody(b.name) >= 0) r.Error("duplicate body '" + Cite(b.name) + "'");
      const std::string file = r.Word("URDF file");
      const std::string kind = r.Word("body kind");
      if (kind == "static") b.kind = BodyKind::kStatic;
      else if (kind == "fixed") b.kind = BodyKind::kFixed;
      else if (kind == "free") b.kind = BodyKind::kFree;
      else r.Error("body kind must be static, fixed or free, got '" + Cite(kind) + "'");
      const Eigen::Vector3d pos = r.Vec3("position");
      const Eigen::Vector3d rpy = r.Vec3("rpy", -kMaxAngle, kMaxAngle);
      r.End();
      b.pose = FromRpy(pos, rpy);
      const fs::path full = fs::weakly_canonical(root / file);
      if (!IsInside(root, full)) r.Error("URDF '" + Cite(file) + "' resolves outside the models root");
      if (!fs::is_regular_file(full)) r.Error("URDF file '" + Cite(file) + "' not found");
      b.urdf_file = full.lexically_relative(root).string();
      LoadUrdf(root, b.urdf_file, &b, &meshes, &hasher);
      const std::string where = (root / b.urdf_file).string();
      // Which links are welded to the world, and how many collision elements each may carry.
      for (auto& l : b.links) {
        const bool parent_fixed = l.parent < 0 ? b.kind != BodyKind::kFree : b.links[l.parent].world_fixed;
        l.world_fixed = parent_fixed && (l.parent < 0 || l.joint == JointType::kFixed);
        if (b.kind == BodyKind::kStatic && !l.world_fixed)
          Fail(where, "static body '" + b.name + "' has a movable joint '" + l.joint_name + "'; declare it fixed");
        if (!l.world_fixed && l.collisions.size() > 1)
          Fail(where, "link '" + l.name + "' has " + std::to_string(l.collisions.size()) +
                          " collision elements; a moving link may have at most one (compose with fixed joints)");
        if (!l.world_fixed && !(l.mass > 0))
          Fail(where, "link '" + l.name + "' moves and needs a positive mass");
      }
      if (b.kind == BodyKind::kFree) {
        if (b.links.size() != 1) Fail(where, "a free body must have exactly one link");
        b.free_index = m.num_free++;
      }
      for (auto& l : b.links)
        if (l.joint == JointType::kRevolute || l.joint == JointType::kPrismatic) l.dof = m.num_dofs++;
      m.bodies.push_back(std::move(b));
    } else if (key == "camera") {
      Camera& c = m.camera;
      r.Expect("eye");
      c.eye = r.Vec3("eye");
      r.Expect("target");
      c.target = r.Vec3("target");
      r.Expect("up");
      c.up = r.Vec3("up");
      r.Expect("fovy_deg");
      c.fovy_deg = r.Number("fovy_deg", 1, 170);
      r.Expect("near");
      c.near_m = r.Number("near", 0, kMaxLength);
      r.Expect("far");
      c.far_m = r.Number("far", 0, 1e4);
      r.End();
      if (!(c.fovy_deg > 1 && c.fovy_deg < 170) || !(c.near_m > 0) || !(c.far_m > c.near_m))
        r.Error("camera needs 1 < fovy_deg < 170 and 0 < near < far");
      if ((c.target - c.eye).norm() < 1e-6 || (c.target - c.eye).normalized().cross(c.up).norm() < 1e-6)
        r.Error("camera eye, target and up are degenerate");
      saw_camera = true;
    } else if (key == "material" || key == "motor" || key == "friction" || key == "button" || key == "couple" ||
               key == "robot" || key == "observe") {
      deferred.emplace_back(r, key);
    } else {
      r.Error("unknown directive '" + Cite(key) + "'");
    }
  }
  r.line = 0;
  if (m.bodies.empty()) Fail(scene_path, "no bodies");
  if (!(m.physics_hz > 0) || !(m.control_hz > 0)) Fail(scene_path, "physics_hz and control_hz must be positive");
  const double ratio = m.physics_hz / m.control_hz;
  if (std::abs(ratio - std::round(ratio)) > 1e-9 || ratio < 1)
    Fail(scene_path, "physics_hz must be a whole multiple of control_hz");
  if (ratio > 10000) Fail(scene_path, "physics_hz / control_hz is " + NumText(ratio) + ", at most 10000 substeps per control step");
  m.substeps = static_cast<int>(std::lround(ratio));
  if (!saw_camera) Fail(scene_path, "no camera");

  auto joint_ref = [&](LineReader& lr, bool movable) {
    const std::string name = lr.Word("body:joint");
    LinkRef ref = m.Resolve(name);
    if (ref.body < 0 || name.find(':') == std::string::npos) lr.Error("no joint or link '" + Cite(name) + "'");
    if (movable && m.link(ref).dof < 0) lr.Error("'" + Cite(name) + "' is not a movable joint");
    return ref;
  };
  bool saw_robot_arm = false;
  for (auto& [lr, key] : deferred) {
    if (key == "material") {
      const std::string target = lr.Word("material target");
      Material mat;
      if (target != "default") {
        const LinkRef ref = m.Resolve(target);
        if (ref.body < 0) lr.Error("no body or link '" + Cite(target) + "'");
      }
      auto base = materials.find("default");
      if (base != materials.end()) mat = base->second;
      while (lr.More()) {
        const std::string p = lr.Word("material property");
        const double v = lr.Number("material property value", -1e6, 1e6);
        if (v < 0) lr.Error(Cite(p) + " must be >= 0");
        if (v > 100) lr.Error(Cite(p) + " is " + NumText(v) + ", at most 100");
        if (p == "friction") mat.friction = v;
        else if (p == "restitution") mat.restitution = v;
        else if (p == "spinning") mat.spinning = v;
        else if (p == "rolling") mat.rolling = v;
        else lr.Error("unknown material property '" + Cite(p) + "'");
      }
      materials[target] = mat;
    } else if (key == "motor") {
      Motor mo;
      mo.joint = joint_ref(lr, true);
      lr.Expect("kp"); mo.kp = lr.Number("kp");
      lr.Expect("kd"); mo.kd = lr.Number("kd");
      lr.Expect("max_force"); mo.max_force = lr.Number("max_force", 0, kMaxForce);
      lr.End();
      if (!(mo.kp > 0 && mo.kp <= 1) || !(mo.kd >= 0 && mo.kd <= 1) || !(mo.max_force > 0))
        lr.Error("motor needs 0 < kp <= 1, 0 <= kd <= 1, max_force > 0");
      for (const auto& other : m.motors)
        if (other.joint == mo.joint) lr.Error("joint has two motors");
      m.motors.push_back(mo);
    } else if (key == "friction") {
      JointFriction fr;
      fr.joint = joint_ref(lr, true);
      lr.Expect("max_force"); fr.max_force = lr.Number("max_force", 0, kMaxForce);
      lr.End();
      if (!(fr.max_force > 0)) lr.Error("max_force must be positive");
      m.frictions.push_back(fr);
    } else if (key == "couple") {
      Coupling c;
      c.a = joint_ref(lr, true);
      c.b = joint_ref(lr, true);
      lr.Expect("ratio"); c.ratio = lr.Number("ratio", -1000, 1000);
      lr.Expect("max_force"); c.max_force = lr.Number("max_force", 0, kMaxForce);
      lr.End();
      if (c.a.body != c.b.body) lr.Error("coupled joints must belong to one body");
      if (!(c.max_force > 0) || c.ratio == 0) lr.Error("coupling needs a non-zero ratio and max_force > 0");
      m.couplings.push_back(c);
    } else if (key == "button") {
      Button bt;
      bt.name = lr.Word("button name");
      lr.Expect("joint"); bt.joint = joint_ref(lr, true);
      lr.Expect("lamp"); bt.lamp = joint_ref(lr, false);
      lr.Expect("spring"); bt.spring = lr.Number("spring", 0, kMaxForce);
      lr.Expect("preload"); bt.preload = lr.Number("preload", 0, kMaxForce);
      lr.Expect("damping"); bt.damping = lr.Number("damping", 0, kMaxForce);
      lr.Expect("press"); bt.press = lr.Number("press");
      lr.Expect("release"); bt.release = lr.Number("release");
      lr.End();
      if (!(bt.spring > 0) || bt.preload < 0 || bt.damping < 0 || !(bt.release > 0 && bt.release < bt.press && bt.press < 1))
        lr.Error("button needs spring > 0, preload, damping >= 0 and 0 < release < press < 1");
      m.buttons.push_back(bt);
    } else if (key == "observe") {
      Observed ob;
      ob.name = lr.Word("observation name");
      ob.joint = joint_ref(lr, true);
      lr.End();
      m.observed.push_back(ob);
    } else if (key == "robot") {
      RobotSpec& rs = m.robot;
      const std::string what = lr.Word("robot property");
      if (what == "arm") {
        while (lr.More()) rs.arm.push_back(joint_ref(lr, true));
        if (rs.arm.empty()) lr.Error("robot arm lists no joints");
        rs.body = rs.arm[0].body;
        for (const auto& a : rs.arm)
          if (a.body != rs.body) lr.Error("robot arm joints must belong to one body");
        saw_robot_arm = true;
      } else if (what == "ee") {
        rs.ee = joint_ref(lr, false);
        lr.Expect("offset");
        rs.tcp_offset = lr.Vec3("offset", -10, 10);
      } else if (what == "fingers") {
        rs.fingers[0] = joint_ref(lr, true);
        rs.fingers[1] = joint_ref(lr, true);
      } else if (what == "home") {
        rs.home.clear();
        while (lr.More()) rs.home.push_back(lr.Number("home joint position", -kMaxAngle, kMaxAngle));
      } else if (what == "home_fingers") {
        rs.home_fingers[0] = lr.Number("finger position", -kMaxLength, kMaxLength);
        rs.home_fingers[1] = lr.Number("finger position", -kMaxLength, kMaxLength);
      } else {
        lr.Error("unknown robot property '" + Cite(what) + "'");
      }
      lr.End();
    }
  }
  if (!saw_robot_arm) Fail(scene_path, "no 'robot arm' line");
  if (m.robot.home.size() != m.robot.arm.size())
    Fail(scene_path, "robot home has " + std::to_string(m.robot.home.size()) + " values for " +
                         std::to_string(m.robot.arm.size()) + " arm joints");
  if (m.robot.ee.body != m.robot.body || m.robot.fingers[0].body != m.robot.body || m.robot.fingers[1].body != m.robot.body)
    Fail(scene_path, "robot ee and fingers must belong to the arm's body");
  for (size_t i = 0; i < m.robot.arm.size(); ++i) {
    const Link& l = m.link(m.robot.arm[i]);
    if (m.robot.home[i] < l.lower || m.robot.home[i] > l.upper)
      Fail(scene_path, "robot home position of '" + l.joint_name + "' is outside its limits");
  }
  // Apply materials: body-wide first, then per link (the default applies to everything else).
  for (auto& b : m.bodies)
    for (auto& l : b.links) {
      auto d = materials.find("default");
      if (d != materials.end()) l.material = d->second;
      auto bm = materials.find(b.name);
      if (bm != materials.end()) l.material = bm->second;
      auto lm = materials.find(b.name + ":" + l.name);
      if (lm != materials.end()) l.material = lm->second;
    }
  m.content_hash = hasher.Digest();
  return model;
}

}  // namespace scene
}  // namespace pg
