// The immutable Model: the playground as loaded from models/ (scene file + URDF + meshes).
//
// A Model never changes after LoadModel() returns; everything that changes per step lives in
// physics::State. The Model knows nothing of Bullet: physics/ builds a world from it, render/
// draws its visuals, robot/ builds the arm's kinematics from it.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace pg::scene {

// A triangle mesh in its file's coordinates, already scaled.
struct Mesh {
  std::vector<Eigen::Vector3f> vertices;  // (nv)
  std::vector<Eigen::Vector3f> normals;   // (nv), unit length
  std::vector<uint32_t> indices;          // (3 x ntri)
};

enum class ShapeKind { kBox, kSphere, kCylinder, kMesh };

struct Shape {
  ShapeKind kind = ShapeKind::kBox;
  Eigen::Vector3d box_size = Eigen::Vector3d::Zero();  // full extents, kBox
  double radius = 0;                                   // kSphere, kCylinder
  double length = 0;                                   // kCylinder, along local z
  std::string mesh_file;                               // kMesh: path inside the models root
  std::shared_ptr<const Mesh> mesh;                    // kMesh: loaded vertices
};

struct Collision {
  Shape shape;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // in the link frame
};

struct Visual {
  Shape shape;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // in the link frame
  Eigen::Vector4d rgba{0.7, 0.7, 0.7, 1.0};
  std::string material;
};

// Contact settings URDF cannot express (from the scene file's `material` lines).
struct Material {
  double friction = 0.6;
  double restitution = 0.0;
  double spinning = 0.0;
  double rolling = 0.0;
};

enum class JointType { kFixed, kRevolute, kPrismatic };

struct Link {
  std::string name;
  int parent = -1;  // index into Body::links; parents precede children
  JointType joint = JointType::kFixed;
  std::string joint_name;  // empty for the root
  Eigen::Isometry3d joint_origin = Eigen::Isometry3d::Identity();  // parent link -> this at q = 0
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();                 // in this link's frame
  double lower = 0, upper = 0, effort = 0, velocity = 0;           // joint limits
  double mass = 0;
  Eigen::Isometry3d inertial_origin = Eigen::Isometry3d::Identity();  // COM frame in link frame
  Eigen::Vector3d inertia_diag = Eigen::Vector3d::Zero();            // about the COM frame axes
  std::vector<Collision> collisions;
  std::vector<Visual> visuals;
  Material material;
  bool world_fixed = false;  // rigidly attached to the world (static geometry)
  int dof = -1;              // index of this joint's coordinate in State::q, or -1
};

// static: every link is welded to the world; fixed: an articulation with a welded base;
// free: a single free-floating link (a Bullet rigid body).
enum class BodyKind { kStatic, kFixed, kFree };

struct Body {
  std::string name;
  std::string urdf_file;  // path inside the models root
  BodyKind kind = BodyKind::kStatic;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // root link frame in world at start
  std::vector<Link> links;
  int free_index = -1;  // index in State::rigid for kFree bodies
};

// A reference to one link of one body.
struct LinkRef {
  int body = -1;
  int link = -1;
  bool operator==(const LinkRef& o) const { return body == o.body && link == o.link; }
};

struct Motor {  // position-controlled joint
  LinkRef joint;  // the joint's child link
  double kp = 0.2, kd = 1.0, max_force = 0;
};

struct JointFriction {  // passive joint with dry friction (zero-velocity motor)
  LinkRef joint;
  double max_force = 0;
};

struct Coupling {  // two joints held at q_a + ratio * q_b = 0 (e.g. parallel gripper fingers)
  LinkRef a, b;
  double ratio = -1;
  double max_force = 0;
};

struct Button {  // spring-return push button that toggles a lamp
  std::string name;
  LinkRef joint;
  LinkRef lamp;
  double spring = 0, preload = 0, damping = 0;  // N/m, N, N s/m
  double press = 0.6, release = 0.3;            // fractions of travel
};

struct RobotSpec {
  int body = -1;
  std::vector<LinkRef> arm;  // joint child links, base to tip
  LinkRef ee;                // link carrying the tool centre point
  Eigen::Vector3d tcp_offset = Eigen::Vector3d::Zero();  // in the ee link frame
  std::array<LinkRef, 2> fingers;
  std::vector<double> home;  // arm joint positions
  std::array<double, 2> home_fingers{0, 0};
};

struct Observed {  // articulation observed as open amount in [0, 1]
  std::string name;
  LinkRef joint;
};

struct Camera {
  Eigen::Vector3d eye{0, -1, 1}, target{0, 0, 0.7}, up{0, 0, 1};
  double fovy_deg = 50, near_m = 0.05, far_m = 4.0;
};

struct Model {
  std::string root_dir;    // absolute path of the models root
  std::string scene_file;  // path of the scene file as given
  double physics_hz = 240;
  double control_hz = 30;
  int substeps = 8;  // physics steps per control step
  Eigen::Vector3d gravity{0, 0, -9.81};
  int solver_iterations = 30;
  // The solver stops early once an iteration changes the impulses by less than this (sum of
  // squares, (N s)^2); 0 = always run solver_iterations.
  double solver_residual = 0;

  std::vector<Body> bodies;  // in creation order
  std::vector<Motor> motors;
  std::vector<JointFriction> frictions;
  std::vector<Coupling> couplings;
  std::vector<Button> buttons;
  std::vector<Observed> observed;
  RobotSpec robot;
  Camera camera;

  int num_dofs = 0;        // size of State::q
  int num_free = 0;        // size of State::rigid
  uint64_t content_hash = 0;  // hash of the scene file and every file it loads

  double dt() const { return 1.0 / physics_hz; }
  const Link& link(LinkRef r) const { return bodies[r.body].links[r.link]; }
  int FindBody(const std::string& name) const;  // -1 if absent
  // "body:link" or "body:joint" (joint names resolve to the joint's child link).
  LinkRef Resolve(const std::string& ref) const;  // body = -1 if absent
  // Index of the free body named `name` in State::rigid, or -1.
  int FreeIndex(const std::string& name) const;
};

// Loads a scene file and everything it references. Throws pg::Error naming the file, the line
// (or URDF element) and what is wrong.
std::shared_ptr<const Model> LoadModel(const std::string& scene_path);

// The scene file shipped in models/ (PG_MODELS_DIR); the environment variable PG_SCENE names
// another scene file, PG_MODELS another models root.
std::string DefaultScenePath();

}  // namespace pg::scene
