// physics::State: everything about the playground that changes from step to step.
//
// One list of fields — VisitState() below — drives hashing, serialization, comparison and
// diffing. static_asserts on the struct sizes in state.cpp fail the build when a member is added
// without being listed. Bullet's hidden state that
// matters for the next step (contact manifolds with their warm-start impulses) is part of it.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "scene/model.h"
#include "core/rng.h"

namespace pg::physics {

// A rigid transform stored exactly as Bullet holds it (row-major basis, then origin).
struct Transform {
  std::array<double, 9> basis{1, 0, 0, 0, 1, 0, 0, 0, 1};
  std::array<double, 3> origin{0, 0, 0};
  template <class S, class V>
  static void Visit(S& s, V& v) {
    v("basis", s.basis);
    v("origin", s.origin);
  }
};

// A free body (Bullet rigid body): centre-of-mass frame, velocities and the interpolation
// state Bullet keeps between steps.
struct RigidState {
  Transform com;
  std::array<double, 3> lin_vel{0, 0, 0};
  std::array<double, 3> ang_vel{0, 0, 0};
  Transform interp;
  std::array<double, 3> interp_lin_vel{0, 0, 0};
  std::array<double, 3> interp_ang_vel{0, 0, 0};
  template <class S, class V>
  static void Visit(S& s, V& v) {
    v("com", s.com);
    v("lin_vel", s.lin_vel);
    v("ang_vel", s.ang_vel);
    v("interp", s.interp);
    v("interp_lin_vel", s.interp_lin_vel);
    v("interp_ang_vel", s.interp_ang_vel);
  }
};

// One cached contact point (all of btManifoldPoint that the next step reads).
struct ContactPoint {
  std::array<double, 3> local_a{}, local_b{}, world_a{}, world_b{}, normal_b{};
  std::array<double, 3> lateral_dir1{}, lateral_dir2{};
  double distance = 0, friction = 0, rolling_friction = 0, spinning_friction = 0;
  double restitution = 0, applied_impulse = 0, prev_rhs = 0, applied_lateral1 = 0;
  double applied_lateral2 = 0, contact_motion1 = 0, contact_motion2 = 0, contact_cfm = 0;
  double contact_erp = 0, friction_cfm = 0;
  int32_t part0 = 0, part1 = 0, index0 = 0, index1 = 0, flags = 0, life_time = 0;
  template <class S, class V>
  static void Visit(S& s, V& v) {
    v("local_a", s.local_a);
    v("local_b", s.local_b);
    v("world_a", s.world_a);
    v("world_b", s.world_b);
    v("normal_b", s.normal_b);
    v("lateral_dir1", s.lateral_dir1);
    v("lateral_dir2", s.lateral_dir2);
    v("distance", s.distance);
    v("friction", s.friction);
    v("rolling_friction", s.rolling_friction);
    v("spinning_friction", s.spinning_friction);
    v("restitution", s.restitution);
    v("applied_impulse", s.applied_impulse);
    v("prev_rhs", s.prev_rhs);
    v("applied_lateral1", s.applied_lateral1);
    v("applied_lateral2", s.applied_lateral2);
    v("contact_motion1", s.contact_motion1);
    v("contact_motion2", s.contact_motion2);
    v("contact_cfm", s.contact_cfm);
    v("contact_erp", s.contact_erp);
    v("friction_cfm", s.friction_cfm);
    v("part0", s.part0);
    v("part1", s.part1);
    v("index0", s.index0);
    v("index1", s.index1);
    v("flags", s.flags);
    v("life_time", s.life_time);
  }
};

// The contact manifold of one pair of collision objects (identified by their creation order,
// which is fixed by the Model). At most one manifold per pair exists (see models/generate.py).
struct Manifold {
  int32_t object0 = -1, object1 = -1;
  std::vector<ContactPoint> points;
  template <class S, class V>
  static void Visit(S& s, V& v) {
    v("object0", s.object0);
    v("object1", s.object1);
    v("points", s.points);
  }
};

struct State {
  int64_t step = 0;                  // physics steps since the initial state
  std::vector<double> q;             // joint positions (Model::num_dofs), by Link::dof
  std::vector<double> qd;            // joint velocities (Model::num_dofs)
  std::vector<RigidState> rigid;     // free bodies (Model::num_free)
  std::vector<Manifold> manifolds;   // non-empty contact manifolds, sorted by (object0, object1)
  std::vector<double> motor_target;  // position target per Model::motors entry
  std::vector<uint8_t> button_down;  // per Model::buttons: latched pressed (hysteresis)
  std::vector<uint8_t> light_on;     // per Model::buttons: its lamp is lit
  std::vector<int64_t> presses;      // per Model::buttons: presses counted so far
  int64_t actions_clipped = 0;       // control actions that were clipped to the bounds
  Rng rng;                           // for anything stochastic that belongs to the episode
  template <class S, class V>
  static void Visit(S& s, V& v) {
    v("step", s.step);
    v("q", s.q);
    v("qd", s.qd);
    v("rigid", s.rigid);
    v("manifolds", s.manifolds);
    v("motor_target", s.motor_target);
    v("button_down", s.button_down);
    v("light_on", s.light_on);
    v("presses", s.presses);
    v("actions_clipped", s.actions_clipped);
    v("rng", s.rng.words());
  }
};

// 64-bit hash of every field.
uint64_t Hash(const State& s);
// Versioned little-endian bytes of every field.
std::vector<uint8_t> Serialize(const State& s);
// Inverse of Serialize. Throws pg::Error (prefixed with `where`) on a wrong magic, version,
// truncation, trailing bytes, sizes that do not match `model`, or a non-finite number.
State Deserialize(const std::vector<uint8_t>& bytes, const scene::Model& model, const std::string& where);
// Throws pg::Error (prefixed with `where`) unless the per-model arrays have the model's sizes.
void CheckShape(const State& s, const scene::Model& model, const std::string& where);
// Bitwise equality of every field.
bool Equal(const State& a, const State& b);
// Names of the first differing field ("manifolds[2].points[0].applied_impulse"), or "" if none.
std::string FirstDifference(const State& a, const State& b);

constexpr uint32_t kStateMagic = 0x54534750;  // "PGST"
constexpr uint32_t kStateVersion = 1;

}  // namespace pg::physics
