// LoadModel: the scene file parser; URDFs and meshes are read by urdf.cpp and mesh.cpp.
#include "scene/load_internal.h"

namespace pg::scene {
using namespace internal;
namespace {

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


}  // namespace pg::scene
