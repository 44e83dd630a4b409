// Bullet world construction, stepping, and exact snapshot/restore.
//
// Exact restore needs three things beyond copying body state (see physics/README.md):
//  1. Deterministic processing order: m_deterministicOverlappingPairs sorts pairs and manifolds
//     by broadphase id, and DeterministicIslandManager unites simulation islands in pair-id order
//     (stock Bullet unites them in the pair cache's history-dependent storage order, and island
//     ids key an unstable sort of the multibody constraints).
//  2. At most one manifold per pair of collision objects (moving links carry one collision shape;
//     no compound shapes with several children), so a manifold is named by its two objects.
//  3. The cached contact points with their warm-start impulses, written back into the manifolds
//     after the broadphase and narrowphase have been rerun on the restored poses.
#include "physics/world.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <btBulletDynamicsCommon.h>
#include <BulletCollision/CollisionDispatch/btSimulationIslandManager.h>
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyGearConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include "core/error.h"
#include "scene/kinematics.h"

#ifndef BT_USE_DOUBLE_PRECISION
#error "physics/ must be built against Bullet's double-precision build (pkg-config bullet-float64)"
#endif

namespace pg::physics {
namespace {

using scene::BodyKind;
using scene::JointType;
using scene::LinkRef;
using scene::Model;

btTransform ToBt(const Eigen::Isometry3d& t) {
  const Eigen::Matrix3d& r = t.linear();
  btMatrix3x3 b(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1), r(2, 2));
  return btTransform(b, btVector3(t.translation().x(), t.translation().y(), t.translation().z()));
}

Eigen::Isometry3d FromBt(const btTransform& t) {
  Eigen::Isometry3d e = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) e.linear()(i, j) = t.getBasis()[i][j];
    e.translation()[i] = t.getOrigin()[i];
  }
  return e;
}

void Put(const btTransform& t, Transform* out) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out->basis[i * 3 + j] = t.getBasis()[i][j];
    out->origin[i] = t.getOrigin()[i];
  }
}

btTransform Get(const Transform& t) {
  const auto& b = t.basis;
  return btTransform(btMatrix3x3(b[0], b[1], b[2], b[3], b[4], b[5], b[6], b[7], b[8]),
                     btVector3(t.origin[0], t.origin[1], t.origin[2]));
}

void Put(const btVector3& v, std::array<double, 3>* out) {
  for (int i = 0; i < 3; ++i) (*out)[i] = v[i];
}
btVector3 Get(const std::array<double, 3>& a) { return btVector3(a[0], a[1], a[2]); }

// Unites islands over pairs that carry contacts, in (uid0, uid1) order. Same semantics as
// Bullet's STATIC_SIMULATION_ISLAND_OPTIMIZATION version otherwise.
class DeterministicIslandManager : public btSimulationIslandManager {
 public:
  void updateActivationState(btCollisionWorld* world, btDispatcher*) override {
    int index = 0;
    btCollisionObjectArray& objs = world->getCollisionObjectArray();
    for (int i = 0; i < objs.size(); ++i) {
      btCollisionObject* o = objs[i];
      if (!o->isStaticOrKinematicObject()) o->setIslandTag(index++);
      o->setCompanionId(-1);
      o->setHitFraction(btScalar(1.));
    }
    initUnionFind(index);
    btOverlappingPairCache* cache = world->getPairCache();
    const int n = cache->getNumOverlappingPairs();
    btBroadphasePair* pairs = cache->getOverlappingPairArrayPtr();
    sorted_.clear();
    for (int i = 0; i < n; ++i) {
      const btBroadphasePair& p = pairs[i];
      auto* a = static_cast<btCollisionObject*>(p.m_pProxy0->m_clientObject);
      auto* b = static_cast<btCollisionObject*>(p.m_pProxy1->m_clientObject);
      if (!a || !b || !a->mergesSimulationIslands() || !b->mergesSimulationIslands()) continue;
      if (!p.m_algorithm) continue;
      manifolds_.resize(0);
      p.m_algorithm->getAllContactManifolds(manifolds_);
      bool touching = false;
      for (int k = 0; k < manifolds_.size(); ++k) touching |= manifolds_[k]->getNumContacts() > 0;
      if (!touching) continue;
      int u0 = p.m_pProxy0->m_uniqueId, u1 = p.m_pProxy1->m_uniqueId;
      if (u0 > u1) std::swap(u0, u1);
      sorted_.push_back({u0, u1, a, b});
    }
    std::sort(sorted_.begin(), sorted_.end(),
              [](const Pair& x, const Pair& y) { return x.u0 != y.u0 ? x.u0 < y.u0 : x.u1 < y.u1; });
    for (const Pair& p : sorted_) getUnionFind().unite(p.a->getIslandTag(), p.b->getIslandTag());
  }

 private:
  struct Pair {
    int u0, u1;
    btCollisionObject* a;
    btCollisionObject* b;
  };
  std::vector<Pair> sorted_;
  btManifoldArray manifolds_;
};

// Links of one body never collide with each other (self-collision off), including the body's
// welded parts: a desk's door does not touch the desk, the arm does not touch its pedestal.
struct SameBodyFilter : public btOverlapFilterCallback {
  bool needBroadphaseCollision(btBroadphaseProxy* p0, btBroadphaseProxy* p1) const override {
    if (!(p0->m_collisionFilterGroup & p1->m_collisionFilterMask) || !(p1->m_collisionFilterGroup & p0->m_collisionFilterMask))
      return false;
    const auto* a = static_cast<const btCollisionObject*>(p0->m_clientObject);
    const auto* b = static_cast<const btCollisionObject*>(p1->m_clientObject);
    return a->getUserIndex2() != b->getUserIndex2();
  }
};

class DeterministicWorld : public btMultiBodyDynamicsWorld {
 public:
  DeterministicWorld(btDispatcher* d, btBroadphaseInterface* b, btMultiBodyConstraintSolver* s,
                     btCollisionConfiguration* c)
      : btMultiBodyDynamicsWorld(d, b, s, c) {
    m_islandManager->~btSimulationIslandManager();
    btAlignedFree(m_islandManager);
    void* mem = btAlignedAlloc(sizeof(DeterministicIslandManager), 16);
    m_islandManager = new (mem) DeterministicIslandManager();
  }
};

void ApplyMaterial(const scene::Material& m, btCollisionObject* o) {
  o->setFriction(m.friction);
  o->setRestitution(m.restitution);
  o->setRollingFriction(m.rolling);
  o->setSpinningFriction(m.spinning);
}

}  // namespace

struct World::Impl {
  std::unique_ptr<btDefaultCollisionConfiguration> config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<btMultiBodyConstraintSolver> solver;
  std::unique_ptr<DeterministicWorld> world;
  SameBodyFilter filter;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btCollisionObject>> objects;  // statics, rigid bodies, link colliders
  std::vector<std::unique_ptr<btMultiBody>> multibodies;
  std::vector<std::unique_ptr<btMultiBodyConstraint>> constraints;
  std::vector<btMultiBodyJointMotor*> motors;   // per Model::motors
  std::vector<btMultiBodyJointMotor*> friction;  // per Model::frictions

  // Per body: its rigid body (kFree).
  std::vector<btRigidBody*> body_rigid;
  // Per body, per link: its multibody and its index there (nullptr / -1: welded to the world).
  std::vector<std::vector<btMultiBody*>> link_mb;
  std::vector<std::vector<int>> mb_link;
  // Per dof: where it lives.
  struct Dof {
    btMultiBody* mb;
    int link;
  };
  std::vector<Dof> dofs;
  std::vector<btRigidBody*> free;  // per free index
  std::vector<scene::LinkRef> object_link;  // per collision object
  std::vector<double> button_travel;
  std::vector<int> button_dof;
  // Finger joints with a hard stop: position, velocity limits (see World::Step).
  struct Stop {
    btMultiBody* mb;
    int link;
    double lower, upper;
  };
  std::vector<Stop> stops;
  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_v;

  btCollisionShape* MakeShape(const scene::Shape& s, const Eigen::Isometry3d& in_com) {
    const bool identity = in_com.isApprox(Eigen::Isometry3d::Identity(), 1e-12);
    std::unique_ptr<btCollisionShape> shape;
    switch (s.kind) {
      case scene::ShapeKind::kBox:
        shape = std::make_unique<btBoxShape>(btVector3(s.box_size.x() / 2, s.box_size.y() / 2, s.box_size.z() / 2));
        break;
      case scene::ShapeKind::kSphere:
        shape = std::make_unique<btSphereShape>(s.radius);
        break;
      case scene::ShapeKind::kCylinder:
        shape = std::make_unique<btCylinderShapeZ>(btVector3(s.radius, s.radius, s.length / 2));
        break;
      case scene::ShapeKind::kMesh: {
        // Convex hull of the mesh's vertices, baked into the centre-of-mass frame.
        auto hull = std::make_unique<btConvexHullShape>();
        for (const auto& v : s.mesh->vertices) {
          const Eigen::Vector3d p = in_com * v.cast<double>();
          hull->addPoint(btVector3(p.x(), p.y(), p.z()), false);
        }
        hull->optimizeConvexHull();
        // Bullet adds a hull's margin outside its points (0.04 m by default): keep it small.
        hull->setMargin(0.001);
        hull->recalcLocalAabb();
        shapes.push_back(std::move(hull));
        return shapes.back().get();
      }
    }
    if (identity) {
      shapes.push_back(std::move(shape));
      return shapes.back().get();
    }
    auto compound = std::make_unique<btCompoundShape>(false, 1);
    compound->addChildShape(ToBt(in_com), shape.get());
    shapes.push_back(std::move(shape));
    shapes.push_back(std::move(compound));
    return shapes.back().get();
  }

  void AddStatic(int body, int link, const scene::Link& l, const Eigen::Isometry3d& frame) {
    for (const auto& c : l.collisions) {
      btCollisionShape* shape = MakeShape(c.shape, Eigen::Isometry3d::Identity());
      btRigidBody::btRigidBodyConstructionInfo info(0.0, nullptr, shape);
      info.m_startWorldTransform = ToBt(frame * c.origin);
      auto rb = std::make_unique<btRigidBody>(info);
      ApplyMaterial(l.material, rb.get());
      rb->setUserIndex(static_cast<int>(objects.size()));
      rb->setUserIndex2(body);
      world->addRigidBody(rb.get(), btBroadphaseProxy::StaticFilter,
                          btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);
      objects.push_back(std::move(rb));
      object_link.push_back({body, link});
    }
  }
};

State InitialState(const Model& model) {
  State s;
  s.q.assign(model.num_dofs, 0.0);
  s.qd.assign(model.num_dofs, 0.0);
  const auto& rs = model.robot;
  for (size_t i = 0; i < rs.arm.size(); ++i) s.q[model.link(rs.arm[i]).dof] = rs.home[i];
  for (int k = 0; k < 2; ++k) s.q[model.link(rs.fingers[k]).dof] = rs.home_fingers[k];
  for (const auto& b : model.bodies) {
    if (b.kind != BodyKind::kFree) continue;
    RigidState r;
    const btTransform t = ToBt(b.pose * b.links[0].inertial_origin);
    Put(t, &r.com);
    Put(t, &r.interp);
    s.rigid.push_back(r);
  }
  s.motor_target.resize(model.motors.size());
  for (size_t i = 0; i < model.motors.size(); ++i) s.motor_target[i] = s.q[model.link(model.motors[i].joint).dof];
  s.button_down.assign(model.buttons.size(), 0);
  s.light_on.assign(model.buttons.size(), 0);
  s.presses.assign(model.buttons.size(), 0);
  return s;
}

std::vector<std::vector<Eigen::Isometry3d>> LinkFrames(const Model& model, const State& s) {
  std::vector<std::vector<Eigen::Isometry3d>> out(model.bodies.size());
  for (size_t b = 0; b < model.bodies.size(); ++b) {
    const auto& body = model.bodies[b];
    Eigen::Isometry3d root = body.pose;
    if (body.kind == BodyKind::kFree)
      root = FromBt(Get(s.rigid[body.free_index].com)) * body.links[0].inertial_origin.inverse();
    scene::BodyLinkFrames(body, root, s.q.data(), &out[b]);
  }
  return out;
}

World::World(std::shared_ptr<const Model> model) : model_(std::move(model)), impl_(std::make_unique<Impl>()) {
  const Model& m = *model_;
  Impl& I = *impl_;
  I.config = std::make_unique<btDefaultCollisionConfiguration>();
  I.dispatcher = std::make_unique<btCollisionDispatcher>(I.config.get());
  I.broadphase = std::make_unique<btDbvtBroadphase>();
  I.solver = std::make_unique<btMultiBodyConstraintSolver>();
  I.world = std::make_unique<DeterministicWorld>(I.dispatcher.get(), I.broadphase.get(), I.solver.get(), I.config.get());
  btMultiBodyDynamicsWorld& w = *I.world;
  w.getPairCache()->setOverlapFilterCallback(&I.filter);
  w.setGravity(btVector3(m.gravity.x(), m.gravity.y(), m.gravity.z()));
  w.getDispatchInfo().m_deterministicOverlappingPairs = true;
  w.getSolverInfo().m_numIterations = m.solver_iterations;
  w.getSolverInfo().m_leastSquaresResidualThreshold = m.solver_residual;
  w.getSolverInfo().m_solverMode &= ~SOLVER_RANDMIZE_ORDER;

  I.body_rigid.assign(m.bodies.size(), nullptr);
  I.link_mb.resize(m.bodies.size());
  I.mb_link.resize(m.bodies.size());
  I.dofs.resize(m.num_dofs);
  for (size_t bi = 0; bi < m.bodies.size(); ++bi) {
    const scene::Body& body = m.bodies[bi];
    std::vector<Eigen::Isometry3d> frames;  // link frames at q = 0, relative to the root
    std::vector<double> zeros(std::max(1, m.num_dofs), 0.0);
    scene::BodyLinkFrames(body, Eigen::Isometry3d::Identity(), zeros.data(), &frames);
    I.mb_link[bi].assign(body.links.size(), -1);
    I.link_mb[bi].assign(body.links.size(), nullptr);

    if (body.kind == BodyKind::kFree) {
      const scene::Link& l = body.links[0];
      if (l.collisions.empty()) Fail(body.urdf_file, "free body '" + body.name + "' needs a collision shape");
      btCollisionShape* shape = I.MakeShape(l.collisions[0].shape, l.inertial_origin.inverse() * l.collisions[0].origin);
      btVector3 inertia(l.inertia_diag.x(), l.inertia_diag.y(), l.inertia_diag.z());
      btRigidBody::btRigidBodyConstructionInfo info(l.mass, nullptr, shape, inertia);
      info.m_startWorldTransform = ToBt(body.pose * l.inertial_origin);
      auto rb = std::make_unique<btRigidBody>(info);
      ApplyMaterial(l.material, rb.get());
      rb->setActivationState(DISABLE_DEACTIVATION);
      rb->setUserIndex(static_cast<int>(I.objects.size()));
      rb->setUserIndex2(static_cast<int>(bi));
      w.addRigidBody(rb.get());
      I.body_rigid[bi] = rb.get();
      I.free.push_back(rb.get());
      I.objects.push_back(std::move(rb));
      I.object_link.push_back({static_cast<int>(bi), 0});
      continue;
    }

    // Welded links become static collision objects.
    for (const auto& l : body.links)
      if (l.world_fixed) I.AddStatic(static_cast<int>(bi), static_cast<int>(&l - &body.links[0]), l, body.pose * frames[&l - &body.links[0]]);
    if (body.kind == BodyKind::kStatic) continue;

    // Every tree of moving links hanging off the welded part becomes its own multibody with a
    // fixed base (so that a contact on the door does not involve the drawer's joints).
    for (size_t root = 0; root < body.links.size(); ++root) {
      const scene::Link& rl = body.links[root];
      if (rl.world_fixed || !body.links[rl.parent].world_fixed) continue;
      std::vector<int> moving;  // the tree below `root`, parents before children
      for (size_t li = root; li < body.links.size(); ++li) {
        const scene::Link& l = body.links[li];
        if (li == root || (l.parent >= 0 && I.mb_link[bi][l.parent] >= 0 && I.link_mb[bi][l.parent] == nullptr)) {
          I.mb_link[bi][li] = static_cast<int>(moving.size());
          moving.push_back(static_cast<int>(li));
        }
      }
      auto mb = std::make_unique<btMultiBody>(static_cast<int>(moving.size()), 0.0, btVector3(0, 0, 0), true, false);
      const Eigen::Isometry3d base_in_root = frames[rl.parent];
      mb->setBaseWorldTransform(ToBt(body.pose * base_in_root));
      for (size_t k = 0; k < moving.size(); ++k) {
        const scene::Link& l = body.links[moving[k]];
        const scene::Link& parent = body.links[l.parent];
        const int mb_parent = static_cast<int>(k) == 0 ? -1 : I.mb_link[bi][l.parent];
        // Parent frame: the parent's centre-of-mass frame, or the base (the welded parent's frame).
        const Eigen::Isometry3d parent_to_joint = mb_parent >= 0 ? parent.inertial_origin.inverse() * l.joint_origin : l.joint_origin;
        const btTransform offset_a = ToBt(parent_to_joint);
        const btTransform offset_b = ToBt(l.inertial_origin.inverse());
        const btQuaternion rot_parent_to_this = offset_b.getRotation() * offset_a.getRotation().inverse();
        const btVector3 inertia(l.inertia_diag.x(), l.inertia_diag.y(), l.inertia_diag.z());
        const btVector3 axis = quatRotate(offset_b.getRotation(), btVector3(l.axis.x(), l.axis.y(), l.axis.z()));
        const int i = static_cast<int>(k);
        switch (l.joint) {
          case JointType::kRevolute:
            mb->setupRevolute(i, l.mass, inertia, mb_parent, rot_parent_to_this, axis, offset_a.getOrigin(), -offset_b.getOrigin(), true);
            break;
          case JointType::kPrismatic:
            mb->setupPrismatic(i, l.mass, inertia, mb_parent, rot_parent_to_this, axis, offset_a.getOrigin(), -offset_b.getOrigin(), true);
            break;
          case JointType::kFixed:
            mb->setupFixed(i, l.mass, inertia, mb_parent, rot_parent_to_this, offset_a.getOrigin(), -offset_b.getOrigin(), true);
            break;
        }
        if (l.dof >= 0) I.dofs[l.dof] = {mb.get(), i};
      }
      for (int li : moving) I.link_mb[bi][li] = mb.get();
      mb->finalizeMultiDof();
      mb->setHasSelfCollision(false);
      mb->setCanSleep(false);
      mb->setLinearDamping(0.0);
      mb->setAngularDamping(0.0);
      mb->setUseGyroTerm(true);
      w.addMultiBody(mb.get());
      for (size_t k = 0; k < moving.size(); ++k) {
        const scene::Link& l = body.links[moving[k]];
        if (l.collisions.empty()) continue;
        btCollisionShape* shape = I.MakeShape(l.collisions[0].shape, l.inertial_origin.inverse() * l.collisions[0].origin);
        auto col = std::make_unique<btMultiBodyLinkCollider>(mb.get(), static_cast<int>(k));
        col->setCollisionShape(shape);
        ApplyMaterial(l.material, col.get());
        col->setActivationState(DISABLE_DEACTIVATION);
        col->setUserIndex(static_cast<int>(I.objects.size()));
        col->setUserIndex2(static_cast<int>(bi));
        w.addCollisionObject(col.get(), btBroadphaseProxy::DefaultFilter, btBroadphaseProxy::AllFilter);
        mb->getLink(static_cast<int>(k)).m_collider = col.get();
        I.objects.push_back(std::move(col));
        I.object_link.push_back({static_cast<int>(bi), moving[k]});
      }
      // Joint limits for the passive joints and the fingers. The arm's motor-driven joints get
      // targets inside their limits (IK clamps) and need no limit rows, which are costly there.
      // The fingers do need them: their motor targets are inside the limits too, but a grasped
      // or pushed object and the coupling between two different finger commands push them
      // past it (without limits they read from -0.14 m to 0.19 m in random data), and the two
      // fingers, links of one body, do not collide with each other.
      for (size_t k = 0; k < moving.size(); ++k) {
        const scene::Link& l = body.links[moving[k]];
        if (l.dof < 0) continue;
        bool driven = false, finger = false;
        for (const auto& mo : m.motors) driven |= mo.joint.body == static_cast<int>(bi) && mo.joint.link == moving[k];
        for (const auto& f : m.robot.fingers) finger |= f.body == static_cast<int>(bi) && f.link == moving[k];
        if (driven && !finger) continue;
        I.stops.push_back({mb.get(), static_cast<int>(k), l.lower, l.upper});
        auto lim = std::make_unique<btMultiBodyJointLimitConstraint>(mb.get(), static_cast<int>(k), l.lower, l.upper);
        w.addMultiBodyConstraint(lim.get());
        I.constraints.push_back(std::move(lim));
      }
      I.multibodies.push_back(std::move(mb));
    }
  }
  // Motors, then joint friction, in scene-file order.
  for (const auto& mo : m.motors) {
    btMultiBody* mb = I.link_mb[mo.joint.body][mo.joint.link];
    const int link = I.mb_link[mo.joint.body][mo.joint.link];
    auto motor = std::make_unique<btMultiBodyJointMotor>(mb, link, 0.0, mo.max_force * m.dt());
    motor->setPositionTarget(0.0, mo.kp);
    motor->setVelocityTarget(0.0, mo.kd);
    w.addMultiBodyConstraint(motor.get());
    I.motors.push_back(motor.get());
    I.constraints.push_back(std::move(motor));
  }
  for (const auto& fr : m.frictions) {
    btMultiBody* mb = I.link_mb[fr.joint.body][fr.joint.link];
    const int link = I.mb_link[fr.joint.body][fr.joint.link];
    auto motor = std::make_unique<btMultiBodyJointMotor>(mb, link, 0.0, fr.max_force * m.dt());
    motor->setVelocityTarget(0.0, 1.0);
    w.addMultiBodyConstraint(motor.get());
    I.friction.push_back(motor.get());
    I.constraints.push_back(std::move(motor));
  }
  for (const auto& cp : m.couplings) {
    btMultiBody* mb_a = I.link_mb[cp.a.body][cp.a.link];
    btMultiBody* mb_b = I.link_mb[cp.b.body][cp.b.link];
    if (mb_a != mb_b) Fail(m.scene_file, "coupled joints must belong to one articulation");
    auto gear = std::make_unique<btMultiBodyGearConstraint>(mb_a, I.mb_link[cp.a.body][cp.a.link], mb_b,
                                                            I.mb_link[cp.b.body][cp.b.link], btVector3(0, 0, 0),
                                                            btVector3(0, 0, 0), btMatrix3x3::getIdentity(),
                                                            btMatrix3x3::getIdentity());
    gear->setGearRatio(cp.ratio);
    gear->setErp(0.2);
    gear->setMaxAppliedImpulse(cp.max_force * m.dt());
    w.addMultiBodyConstraint(gear.get());
    I.constraints.push_back(std::move(gear));
  }
  for (const auto& bt : m.buttons) {
    const scene::Link& l = m.link(bt.joint);
    I.button_travel.push_back(l.upper - l.lower);
    I.button_dof.push_back(l.dof);
  }
  SetState(InitialState(m));
}

World::~World() {
  if (!impl_ || !impl_->world) return;
  auto& w = *impl_->world;
  for (auto& c : impl_->constraints) w.removeMultiBodyConstraint(c.get());
  for (auto& o : impl_->objects) {
    if (auto* rb = btRigidBody::upcast(o.get())) w.removeRigidBody(rb);
    else w.removeCollisionObject(o.get());
  }
  for (auto& mb : impl_->multibodies) w.removeMultiBody(mb.get());
  impl_->world.reset();
}

int World::num_collision_objects() const { return static_cast<int>(impl_->objects.size()); }

std::string World::ObjectName(int object) const {
  if (object < 0 || object >= num_collision_objects()) return "?";
  const auto& o = impl_->object_link[object];
  return model_->bodies[o.body].name + ":" + model_->bodies[o.body].links[o.link].name;
}

double World::q(int dof) const {
  const auto& d = impl_->dofs[dof];
  return d.mb->getJointPos(d.link);
}

double World::qd(int dof) const {
  const auto& d = impl_->dofs[dof];
  return d.mb->getJointVel(d.link);
}

Eigen::Isometry3d World::LinkFrame(LinkRef ref) const {
  const Impl& I = *impl_;
  const scene::Body& body = model_->bodies[ref.body];
  const scene::Link& l = body.links[ref.link];
  if (body.kind == BodyKind::kFree) return FromBt(I.body_rigid[ref.body]->getCenterOfMassTransform()) * l.inertial_origin.inverse();
  const int k = I.mb_link[ref.body][ref.link];
  if (k < 0) {
    std::vector<double> zeros(std::max(1, model_->num_dofs), 0.0);
    std::vector<Eigen::Isometry3d> frames;
    scene::BodyLinkFrames(body, body.pose, zeros.data(), &frames);
    return frames[ref.link];
  }
  btMultiBody* mb = I.link_mb[ref.body][ref.link];
  const btTransform com = mb->getLink(k).m_cachedWorldTransform;
  return FromBt(com) * l.inertial_origin.inverse();
}

void World::SetMotorTarget(size_t i, double target) {
  if (!std::isfinite(target)) Fail("motor " + std::to_string(i), "target is not finite");
  aux_.motor_target[i] = target;
  impl_->motors[i]->setPositionTarget(target, model_->motors[i].kp);
}

State World::GetState() const {
  const Impl& I = *impl_;
  State s = aux_;
  s.q.resize(model_->num_dofs);
  s.qd.resize(model_->num_dofs);
  for (int d = 0; d < model_->num_dofs; ++d) {
    s.q[d] = I.dofs[d].mb->getJointPos(I.dofs[d].link);
    s.qd[d] = I.dofs[d].mb->getJointVel(I.dofs[d].link);
  }
  s.rigid.resize(I.free.size());
  for (size_t i = 0; i < I.free.size(); ++i) {
    const btRigidBody* rb = I.free[i];
    RigidState& r = s.rigid[i];
    Put(rb->getCenterOfMassTransform(), &r.com);
    Put(rb->getLinearVelocity(), &r.lin_vel);
    Put(rb->getAngularVelocity(), &r.ang_vel);
    Put(rb->getInterpolationWorldTransform(), &r.interp);
    Put(rb->getInterpolationLinearVelocity(), &r.interp_lin_vel);
    Put(rb->getInterpolationAngularVelocity(), &r.interp_ang_vel);
  }
  s.manifolds.clear();
  btDispatcher* d = I.world->getDispatcher();
  for (int i = 0; i < d->getNumManifolds(); ++i) {
    const btPersistentManifold* pm = d->getManifoldByIndexInternal(i);
    if (pm->getNumContacts() == 0) continue;
    Manifold mf;
    mf.object0 = pm->getBody0()->getUserIndex();
    mf.object1 = pm->getBody1()->getUserIndex();
    for (int k = 0; k < pm->getNumContacts(); ++k) {
      const btManifoldPoint& p = pm->getContactPoint(k);
      ContactPoint c;
      Put(p.m_localPointA, &c.local_a);
      Put(p.m_localPointB, &c.local_b);
      Put(p.m_positionWorldOnA, &c.world_a);
      Put(p.m_positionWorldOnB, &c.world_b);
      Put(p.m_normalWorldOnB, &c.normal_b);
      Put(p.m_lateralFrictionDir1, &c.lateral_dir1);
      Put(p.m_lateralFrictionDir2, &c.lateral_dir2);
      c.distance = p.m_distance1;
      c.friction = p.m_combinedFriction;
      c.rolling_friction = p.m_combinedRollingFriction;
      c.spinning_friction = p.m_combinedSpinningFriction;
      c.restitution = p.m_combinedRestitution;
      c.applied_impulse = p.m_appliedImpulse;
      c.prev_rhs = p.m_prevRHS;
      c.applied_lateral1 = p.m_appliedImpulseLateral1;
      c.applied_lateral2 = p.m_appliedImpulseLateral2;
      c.contact_motion1 = p.m_contactMotion1;
      c.contact_motion2 = p.m_contactMotion2;
      c.contact_cfm = p.m_contactCFM;
      c.contact_erp = p.m_contactERP;
      c.friction_cfm = p.m_frictionCFM;
      c.part0 = p.m_partId0;
      c.part1 = p.m_partId1;
      c.index0 = p.m_index0;
      c.index1 = p.m_index1;
      c.flags = p.m_contactPointFlags;
      c.life_time = p.m_lifeTime;
      mf.points.push_back(c);
    }
    s.manifolds.push_back(std::move(mf));
  }
  std::sort(s.manifolds.begin(), s.manifolds.end(), [](const Manifold& a, const Manifold& b) {
    return a.object0 != b.object0 ? a.object0 < b.object0 : a.object1 < b.object1;
  });
  return s;
}

void World::SetState(const State& s) {
  const Model& m = *model_;
  Impl& I = *impl_;
  CheckShape(s, m, "SetState");
  btMultiBodyDynamicsWorld& w = *I.world;

  // Bodies.
  for (int d = 0; d < m.num_dofs; ++d) {
    I.dofs[d].mb->setJointPos(I.dofs[d].link, s.q[d]);
    I.dofs[d].mb->setJointVel(I.dofs[d].link, s.qd[d]);
  }
  btAlignedObjectArray<btQuaternion> world_to_local;
  btAlignedObjectArray<btVector3> local_origin;
  for (auto& mb : I.multibodies) {
    mb->clearForcesAndTorques();
    mb->forwardKinematics(world_to_local, local_origin);
    mb->updateCollisionObjectWorldTransforms(world_to_local, local_origin);
  }
  for (size_t i = 0; i < I.free.size(); ++i) {
    btRigidBody* rb = I.free[i];
    const RigidState& r = s.rigid[i];
    rb->setCenterOfMassTransform(Get(r.com));
    rb->setLinearVelocity(Get(r.lin_vel));
    rb->setAngularVelocity(Get(r.ang_vel));
    rb->setInterpolationWorldTransform(Get(r.interp));
    rb->setInterpolationLinearVelocity(Get(r.interp_lin_vel));
    rb->setInterpolationAngularVelocity(Get(r.interp_ang_vel));
    rb->clearForces();
  }

  // Contacts: rerun the broadphase on the restored poses, make sure every saved pair has a
  // pair-cache entry, create the algorithms and manifolds, then replace their points.
  w.updateAabbs();
  w.computeOverlappingPairs();
  btOverlappingPairCache* cache = w.getPairCache();
  for (const Manifold& mf : s.manifolds) {
    if (mf.object0 < 0 || mf.object1 < 0 || mf.object0 >= num_collision_objects() || mf.object1 >= num_collision_objects())
      Fail("SetState", "manifold names collision object " + std::to_string(std::max(mf.object0, mf.object1)) + " of " + std::to_string(num_collision_objects()));
    btBroadphaseProxy* p0 = I.objects[mf.object0]->getBroadphaseHandle();
    btBroadphaseProxy* p1 = I.objects[mf.object1]->getBroadphaseHandle();
    if (!cache->findPair(p0, p1)) cache->addOverlappingPair(p0, p1);
  }
  I.dispatcher->dispatchAllCollisionPairs(cache, w.getDispatchInfo(), I.dispatcher.get());
  std::map<std::pair<int, int>, const Manifold*> saved;
  for (const Manifold& mf : s.manifolds) saved[{mf.object0, mf.object1}] = &mf;
  size_t matched = 0;
  for (int i = 0; i < I.dispatcher->getNumManifolds(); ++i) {
    btPersistentManifold* pm = I.dispatcher->getManifoldByIndexInternal(i);
    pm->clearManifold();
    auto it = saved.find({pm->getBody0()->getUserIndex(), pm->getBody1()->getUserIndex()});
    if (it == saved.end()) continue;
    ++matched;
    for (const ContactPoint& c : it->second->points) {
      btManifoldPoint p(Get(c.local_a), Get(c.local_b), Get(c.normal_b), c.distance);
      p.m_positionWorldOnA = Get(c.world_a);
      p.m_positionWorldOnB = Get(c.world_b);
      p.m_lateralFrictionDir1 = Get(c.lateral_dir1);
      p.m_lateralFrictionDir2 = Get(c.lateral_dir2);
      p.m_combinedFriction = c.friction;
      p.m_combinedRollingFriction = c.rolling_friction;
      p.m_combinedSpinningFriction = c.spinning_friction;
      p.m_combinedRestitution = c.restitution;
      p.m_appliedImpulse = c.applied_impulse;
      p.m_prevRHS = c.prev_rhs;
      p.m_appliedImpulseLateral1 = c.applied_lateral1;
      p.m_appliedImpulseLateral2 = c.applied_lateral2;
      p.m_contactMotion1 = c.contact_motion1;
      p.m_contactMotion2 = c.contact_motion2;
      p.m_contactCFM = c.contact_cfm;
      p.m_contactERP = c.contact_erp;
      p.m_frictionCFM = c.friction_cfm;
      p.m_partId0 = c.part0;
      p.m_partId1 = c.part1;
      p.m_index0 = c.index0;
      p.m_index1 = c.index1;
      p.m_contactPointFlags = c.flags;
      p.m_lifeTime = c.life_time;
      pm->addManifoldPoint(p, true);
    }
  }
  if (matched != s.manifolds.size())
    Fail("SetState", std::to_string(s.manifolds.size() - matched) + " saved contact manifolds have no counterpart in this world");

  // Controller and scene logic.
  aux_ = State();
  aux_.step = s.step;
  aux_.motor_target = s.motor_target;
  aux_.button_down = s.button_down;
  aux_.light_on = s.light_on;
  aux_.presses = s.presses;
  aux_.actions_clipped = s.actions_clipped;
  aux_.rng = s.rng;
  for (size_t i = 0; i < I.motors.size(); ++i) I.motors[i]->setPositionTarget(s.motor_target[i], m.motors[i].kp);
}

void World::Step() {
  const Model& m = *model_;
  Impl& I = *impl_;
  // Button springs: a force pushing the cap back up, plus damping.
  for (size_t b = 0; b < m.buttons.size(); ++b) {
    const auto& d = I.dofs[I.button_dof[b]];
    const double q = d.mb->getJointPos(d.link), v = d.mb->getJointVel(d.link);
    const auto& bt = m.buttons[b];
    d.mb->addJointTorque(d.link, -(bt.spring * q + bt.preload) - bt.damping * v);
  }
  I.world->stepSimulation(m.dt(), 0, m.dt());
  // Hard end stops on every limited joint (fingers, door, drawer, buttons). The limit rows hold
  // in ordinary use, but when the hand is jammed into the desk, an object or a handle, a contact
  // (solved after the limits, with no force bound) can push a joint several millimetres past its
  // stop. Put it back on the stop, drop the velocity that points outwards and move the link
  // colliders with it: an inelastic end stop. Depends only on the state, so restore stays exact.
  btMultiBody* moved = nullptr;
  for (const auto& st : I.stops) {
    const double q = st.mb->getJointPos(st.link), v = st.mb->getJointVel(st.link);
    if (q >= st.lower && q <= st.upper) continue;
    st.mb->setJointPos(st.link, q < st.lower ? st.lower : st.upper);
    if (q < st.lower ? v < 0 : v > 0) st.mb->setJointVel(st.link, 0.0);
    if (moved && moved != st.mb) {
      moved->forwardKinematics(I.scratch_q, I.scratch_v);
      moved->updateCollisionObjectWorldTransforms(I.scratch_q, I.scratch_v);
    }
    moved = st.mb;
  }
  if (moved) {
    moved->forwardKinematics(I.scratch_q, I.scratch_v);
    moved->updateCollisionObjectWorldTransforms(I.scratch_q, I.scratch_v);
  }
  ++aux_.step;
  for (size_t b = 0; b < m.buttons.size(); ++b) {
    const auto& d = I.dofs[I.button_dof[b]];
    const double frac = d.mb->getJointPos(d.link) / I.button_travel[b];
    if (!aux_.button_down[b] && frac >= m.buttons[b].press) {
      aux_.button_down[b] = 1;
      aux_.light_on[b] = !aux_.light_on[b];
      ++aux_.presses[b];
    } else if (aux_.button_down[b] && frac <= m.buttons[b].release) {
      aux_.button_down[b] = 0;
    }
  }
}

}  // namespace pg::physics
