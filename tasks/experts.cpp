#include "tasks/experts.h"

#include <cmath>

#include "robot/arm.h"
#include "core/error.h"
#include "physics/free_body.h"
#include "tasks/thresholds.h"

namespace pg::tasks {
namespace {

// Positions in the scene the primitives use (mirrors models/generate.py).
constexpr double kKnockY = 0.055, kKnockZ = 0.76;  // door knob straddle point (TCP)
constexpr double kDoorClosedX = -0.245, kDoorTravel = 0.49;
constexpr double kDrawerHookY = -0.23, kDrawerHookZ = 0.47, kDrawerHandleX = 0.26;
constexpr double kButtonX[3] = {0.18, 0.28, 0.38};
constexpr double kButtonY = 0.20, kButtonPressZ = 0.83, kButtonAboveZ = 0.93;
constexpr double kFlatGraspZ = kDeskTopZ + kBlockHalfShort + 0.003;    // TCP for a flat block
constexpr double kUprightGraspZ = kDeskTopZ + 2 * kBlockHalfLong - 0.025;
constexpr double kOpen = 0.038, kClosed = 0.0;

robot::Waypoint W(const Eigen::Vector3d& p, double yaw, double fingers, double seconds) {
  return {p, Eigen::Vector3d(0, 0, yaw), fingers, seconds};
}
robot::Waypoint W(double x, double y, double z, double yaw, double fingers, double seconds) {
  return W(Eigen::Vector3d(x, y, z), yaw, fingers, seconds);
}

double Tcp(const Snapshot& s, int i) { return s.obs[i]; }

}  // namespace

double prim::HalfTurn(double a) {
  a = WrapAngle(a);
  if (a > M_PI / 2) a -= M_PI;
  if (a < -M_PI / 2) a += M_PI;
  return a;
}

void PlaceBlock(const scene::Model& m, physics::State* s, const Eigen::Vector3d& pos, const Eigen::Matrix3d& rot) {
  Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
  x.linear() = rot;
  x.translation() = pos;
  physics::SetFreeBodyPose(m, s, m.FindBody("block"), x);
}

void SetOpenAmount(const robot::Controller& c, physics::State* s, int which, double fraction) {
  const auto& m = c.model();
  const scene::Link& l = m.link(m.observed[which].joint);
  s->q[l.dof] = l.lower + fraction * (l.upper - l.lower);
  s->qd[l.dof] = 0;
}

physics::State Settle(const robot::Controller& c, physics::World* world, const physics::State& s, int steps) {
  world->SetState(s);
  const robot::Action hold = c.HoldAction(s);
  for (int i = 0; i < steps; ++i) c.Step(world, hold);
  physics::State out = world->GetState();
  out.actions_clipped = s.actions_clipped;
  return out;
}

namespace prim {

double GraspYaw(const Snapshot& s) {
  const Eigen::Matrix3d r = BlockRot(s);
  if (BlockUpright(s)) {
    // Square cross-section: close across either horizontal face pair; pick the nearer to 0.
    const Eigen::Vector3d h = r.col(1);
    double a = std::atan2(h.y(), h.x());
    a = std::fmod(a, M_PI / 2);
    if (a > M_PI / 4) a -= M_PI / 2;
    if (a < -M_PI / 4) a += M_PI / 2;
    return a;
  }
  // Fingers close along the gripper's -x(world at yaw 0): perpendicular to the long axis.
  return HalfTurn(BlockHeadingRad(s) + M_PI / 2);
}

Path GraspBlock(const Snapshot& s, double speed, Rng& rng, double lift_z) {
  const Eigen::Vector3d b = BlockPos(s);
  const double yaw = GraspYaw(s);
  const bool upright = BlockUpright(s);
  // Grasp height relative to the block centre: flat blocks at the centre, upright ones high.
  const double dz = upright ? kUprightGraspZ - (kDeskTopZ + kBlockHalfLong) : kFlatGraspZ - (kDeskTopZ + kBlockHalfShort);
  const double gz = b.z() + dz;
  const double above = std::max(gz + 0.12, std::min(lift_z, gz + 0.2));
  const double t = 1.0 / speed;
  const double jx = rng.Uniform(-0.004, 0.004), jy = rng.Uniform(-0.004, 0.004);
  return {W(b.x() + jx, b.y() + jy, above, yaw, kOpen, 1.3 * t), W(b.x() + jx, b.y() + jy, gz, yaw, kOpen, 0.9 * t),
          W(b.x() + jx, b.y() + jy, gz, yaw, kClosed, 0.5 * t), W(b.x() + jx, b.y() + jy, gz, yaw, kClosed, 0.15 * t),
          W(b.x() + jx, b.y() + jy, lift_z, yaw, kClosed, 1.0 * t)};
}

Path PlaceBlock(const Eigen::Vector3d& where, double yaw, double speed, Rng& rng, double travel_z) {
  const double t = 1.0 / speed;
  const double z = where.z() + 0.003;
  return {W(where.x(), where.y(), travel_z, yaw, kClosed, 1.4 * t), W(where.x(), where.y(), z + 0.01, yaw, kClosed, 0.9 * t),
          W(where.x(), where.y(), z, yaw, kClosed, 0.2 * t), W(where.x(), where.y(), z, yaw, kOpen, 0.4 * t),
          W(where.x(), where.y(), std::max(z + 0.12, kSafeZ), yaw, kOpen, 0.8 * t)};
}

Path SlideDoor(const Snapshot& s, double target, double speed, Rng& rng) {
  const double t = 1.0 / speed;
  const double x0 = kDoorClosedX + s.obs[14] * kDoorTravel;
  const double dir = target > s.obs[14] ? 1 : -1;
  const double x1 = kDoorClosedX + target * kDoorTravel + dir * 0.01;
  const double z = kKnockZ + rng.Uniform(-0.01, 0.01);
  const double dist = std::abs(x1 - x0);
  return {W(x0, kKnockY, kKnockZ + 0.15, 0, 0.02, 1.2 * t), W(x0, kKnockY, z, 0, 0.02, 0.8 * t),
          W(x1, kKnockY, z, 0, 0.02, (0.6 + 3.0 * dist) * t), W(x1, kKnockY, kKnockZ + 0.15, 0, 0.02, 0.6 * t)};
}

Path MoveDrawer(const Snapshot& s, double target, double speed, Rng& rng) {
  const double t = 1.0 / speed;
  const double q0 = s.obs[15] * kDrawerTravelM, q1 = target * kDrawerTravelM;
  const double y0 = kDrawerHookY - q0;
  // Opening pulls on the handle bar; closing pushes the front panel a little past closed.
  const double y1 = target > s.obs[15] ? kDrawerHookY - q1 - 0.012 : kDrawerHookY - q1 + 0.016;
  const double x = kDrawerHandleX + rng.Uniform(-0.02, 0.02);
  const double dist = std::abs(y1 - y0);
  return {W(x, y0, 0.70, 0, kClosed, 1.2 * t), W(x, y0, kDrawerHookZ, 0, kClosed, 0.9 * t),
          W(x, y1, kDrawerHookZ, 0, kClosed, (0.5 + 5.0 * dist) * t), W(x, y1, 0.70, 0, kClosed, 0.7 * t)};
}

Path PressButton(int k, double speed, Rng& rng) {
  const double t = 1.0 / speed;
  const double x = kButtonX[k] + rng.Uniform(-0.006, 0.006), y = kButtonY + rng.Uniform(-0.006, 0.006);
  return {W(x, y, kButtonAboveZ, 0, kClosed, 1.2 * t), W(x, y, kButtonPressZ, 0, kClosed, 0.5 * t),
          W(x, y, kButtonPressZ, 0, kClosed, 0.2 * t), W(x, y, kButtonAboveZ, 0, kClosed, 0.4 * t)};
}

Path PushBlock(const Snapshot& s, const Eigen::Vector2d& dir, double distance, double speed, Rng& rng, double push_z) {
  const double t = 1.0 / speed;
  const Eigen::Vector3d b = BlockPos(s);
  const Eigen::Matrix3d r = BlockRot(s);
  // Half extent of the block along the push direction.
  const Eigen::Vector3d d3(dir.x(), dir.y(), 0);
  const double ext = std::abs(r.col(0).dot(d3)) * kBlockHalfLong + std::abs(r.col(1).dot(d3)) * kBlockHalfShort +
                     std::abs(r.col(2).dot(d3)) * kBlockHalfShort;
  // The closed finger pair is widest across the gripper's x: face it along the push.
  const double yaw = HalfTurn(std::atan2(dir.y(), dir.x()) + M_PI / 2);
  const double gap = 0.012 + 0.01;  // finger half thickness + clearance
  const Eigen::Vector2d start = b.head<2>() - dir * (ext + gap + 0.02);
  const Eigen::Vector2d end = b.head<2>() + dir * (distance - ext - gap + 0.012);
  const double lat = rng.Uniform(-0.003, 0.003);
  const Eigen::Vector2d n(-dir.y(), dir.x());
  const Eigen::Vector2d s0 = start + lat * n, s1 = end + lat * n;
  return {W(s0.x(), s0.y(), std::max(push_z + 0.12, kSafeZ), yaw, kClosed, 1.3 * t),
          W(s0.x(), s0.y(), push_z, yaw, kClosed, 0.9 * t),
          W(s1.x(), s1.y(), push_z, yaw, kClosed, (0.6 + 4.0 * (s1 - s0).norm()) * t),
          W(s1.x(), s1.y(), std::max(push_z + 0.12, kSafeZ), yaw, kClosed, 0.7 * t)};
}

Path RotateBlock(const Snapshot& s, double angle, double speed, Rng& rng) {
  const double t = 1.0 / speed;
  const Eigen::Vector3d b = BlockPos(s);
  const double yaw0 = GraspYaw(s), yaw1 = yaw0 + angle;
  const double gz = kFlatGraspZ;
  return {W(b.x(), b.y(), gz + 0.15, yaw0, kOpen, 1.3 * t), W(b.x(), b.y(), gz, yaw0, kOpen, 0.9 * t),
          W(b.x(), b.y(), gz, yaw0, kClosed, 0.5 * t),   W(b.x(), b.y(), gz + 0.03, yaw0, kClosed, 0.4 * t),
          W(b.x(), b.y(), gz + 0.03, yaw1, kClosed, 1.6 * t), W(b.x(), b.y(), gz + 0.003, yaw1, kClosed, 0.4 * t),
          W(b.x(), b.y(), gz + 0.003, yaw1, kOpen, 0.4 * t), W(b.x(), b.y(), gz + 0.15, yaw1, kOpen, 0.7 * t)};
}

Path Retreat(const Snapshot& s, double speed, Rng& rng) {
  return {W(Tcp(s, 0), Tcp(s, 1), std::max(Tcp(s, 2) + 0.1, kSafeZ), s.obs[5], s.obs[6], 0.6 / speed)};
}

Path StandUp(const Snapshot& s, const Eigen::Vector2d& where, double roll, double speed, Rng& rng) {
  const double t = 1.0 / speed;
  const Eigen::Vector3d b = BlockPos(s);
  const double yaw = GraspYaw(s);
  const double gz = b.z() + (kFlatGraspZ - (kDeskTopZ + kBlockHalfShort));
  const double lift = kDeskTopZ + 0.16 + rng.Uniform(0.0, 0.04);
  const Eigen::Vector3d up_rpy(0, 0, yaw), turned(roll, 0, yaw);
  // After the roll the block hangs at the tool centre with its long axis |roll| from horizontal:
  // its lowest corner is half its length (projected) plus half its width (projected) below.
  const double tilt = M_PI / 2 - std::abs(roll);
  const double low = kBlockHalfLong * std::cos(tilt) + kBlockHalfShort * std::sin(tilt);
  const Eigen::Vector3d set(where.x(), where.y(), kDeskTopZ + low + 0.004);
  // Approach direction after the roll (reference approach is -z).
  const Eigen::Vector3d approach = robot::MatrixFromEuler(turned) * Eigen::Vector3d(0, 0, -1);
  auto at = [](const Eigen::Vector3d& p, const Eigen::Vector3d& rpy, double f, double sec) {
    return robot::Waypoint{p, rpy, f, sec};
  };
  return {at({b.x(), b.y(), gz + 0.13}, up_rpy, kOpen, 1.3 * t), at({b.x(), b.y(), gz}, up_rpy, kOpen, 0.9 * t),
          at({b.x(), b.y(), gz}, up_rpy, kClosed, 0.5 * t), at({b.x(), b.y(), gz}, up_rpy, kClosed, 0.15 * t),
          at({b.x(), b.y(), lift}, up_rpy, kClosed, 0.9 * t),
          at({set.x(), set.y(), lift}, turned, kClosed, 1.5 * t),
          at(set + Eigen::Vector3d(0, 0, 0.015), turned, kClosed, 0.7 * t), at(set, turned, kClosed, 0.3 * t),
          at(set, turned, kOpen, 0.4 * t), at(set - 0.07 * approach, turned, kOpen, 0.6 * t),
          at(set - 0.07 * approach + Eigen::Vector3d(0, 0, 0.12), up_rpy, kOpen, 0.8 * t)};
}

Path GoHome(const robot::Controller& c, double speed) {
  const Eigen::Isometry3d home = c.arm().Tcp(c.arm().home());
  return {W(home.translation(), 0, c.model().robot.home_fingers[0], 1.5 / speed)};
}

}  // namespace prim

physics::State Experts::SampleStart(Task t, Rng& rng, physics::World* scratch) const {
  const auto& m = c_.model();
  physics::State s = c_.InitialState(rng.Uniform(0.0, 0.02), rng);
  auto flat = [&](double yaw) { return robot::MatrixFromEuler(Eigen::Vector3d(0, 0, yaw)); };
  auto upright = [&](double yaw) { return robot::MatrixFromEuler(Eigen::Vector3d(0, M_PI / 2, yaw)); };
  const double flat_z = kDeskTopZ + kBlockHalfShort, upright_z = kDeskTopZ + kBlockHalfLong;
  // Default: block flat on the left of the desk, everything closed.
  Eigen::Vector3d p(rng.Uniform(-0.30, -0.08), rng.Uniform(-0.12, -0.04), flat_z);
  Eigen::Matrix3d r = flat(rng.Uniform(-0.3, 0.3));
  switch (t) {
    case Task::kGraspLift:
    {
      const double open = rng.Uniform(0.95, 1.0);
      SetOpenAmount(c_, &s, 1, open);
      // Just behind the drawer's front wall, in the part pulled out from under the desk.
      const double front = kDrawerMinYClosed - open * kDrawerTravelM;
      p = Eigen::Vector3d(rng.Uniform(0.22, 0.30), front + kBlockHalfLong + 0.008 + rng.Uniform(0.0, 0.02),
                          kDrawerBottomZ + kBlockHalfShort);
    }
      r = flat(M_PI / 2 + rng.Uniform(-0.2, 0.2));
      break;
    case Task::kGraspUpright:
    case Task::kKnockObject:
      p.z() = upright_z;
      r = upright(rng.Uniform(-0.4, 0.4));
      break;
    case Task::kOpenSliding:
      SetOpenAmount(c_, &s, 0, rng.Uniform(0.0, 0.1));
      break;
    case Task::kCloseSliding:
      SetOpenAmount(c_, &s, 0, rng.Uniform(0.9, 1.0));
      break;
    case Task::kOpenDrawer:
      SetOpenAmount(c_, &s, 1, rng.Uniform(0.0, 0.1));
      break;
    case Task::kCloseDrawer:
      SetOpenAmount(c_, &s, 1, rng.Uniform(0.85, 1.0));
      break;
    case Task::kSweepObject:
      SetOpenAmount(c_, &s, 1, rng.Uniform(0.92, 1.0));
      p = Eigen::Vector3d(rng.Uniform(0.19, 0.33), rng.Uniform(-0.11, -0.05), flat_z);
      r = flat(rng.Uniform(-0.2, 0.2));
      break;
    case Task::kSweepLeft:
      p.x() = rng.Uniform(-0.05, 0.15);
      break;
    case Task::kSweepRight:
      p.x() = rng.Uniform(-0.35, -0.15);
      break;
    case Task::kPullOutOfShelf:
      p = Eigen::Vector3d(rng.Uniform(-0.38, -0.12), rng.Uniform(0.17, 0.21), kShelfZ + kBlockHalfShort);
      break;
    default:
      break;
  }
  PlaceBlock(m, &s, p, r);
  return Settle(c_, scratch, s, 15);
}

prim::Path Experts::Plan(Task t, const Snapshot& start, Rng& rng, Snapshot* intended) const {
  using namespace prim;
  // The experts move kExpertPace times faster than the primitives' nominal timings (demos average
  // about 3 s, as in the paper); the play operator keeps the nominal pace (0.6-1.5).
  const double speed = kExpertPace * rng.Uniform(0.85, 1.2);
  Path p;
  auto add = [&](const Path& q) { p.insert(p.end(), q.begin(), q.end()); };
  Snapshot goal = start;
  auto set_block = [&](const Eigen::Vector3d& b) {
    goal.obs[8] = b.x();
    goal.obs[9] = b.y();
    goal.obs[10] = b.z();
  };
  const Eigen::Vector3d b = BlockPos(start);
  switch (t) {
    case Task::kGraspLift: {
      add(GraspBlock(start, speed, rng, 0.72));
      const Eigen::Vector3d to(rng.Uniform(-0.25, 0.0), rng.Uniform(-0.12, -0.02), kDeskTopZ + kBlockHalfShort);
      add(PlaceBlock(to, GraspYaw(start), speed, rng, 0.72));
      set_block(to);
      break;
    }
    case Task::kGraspUpright:
    case Task::kGraspFlat: {
      const Eigen::Vector3d to(b.x() + rng.Uniform(-0.05, 0.05), b.y() + rng.Uniform(-0.04, 0.04), rng.Uniform(0.76, 0.86));
      Path g = GraspBlock(start, speed, rng, to.z());
      g.push_back(robot::Waypoint{Eigen::Vector3d(to.x(), to.y(), to.z()), g.back().rpy, 0.0, 0.8 / speed});
      g.push_back(robot::Waypoint{g.back().position, g.back().rpy, 0.0, 0.5 / speed});
      add(g);
      // The block hangs at the grasp point: its centre ends where the TCP ends, give or take.
      const double hang = BlockUpright(start) ? kUprightGraspZ - (kDeskTopZ + kBlockHalfLong) : kFlatGraspZ - (kDeskTopZ + kBlockHalfShort);
      set_block(to - Eigen::Vector3d(0, 0, hang));
      break;
    }
    case Task::kOpenSliding:
      add(SlideDoor(start, 1.0, speed, rng));
      goal.obs[14] = 1.0;
      break;
    case Task::kCloseSliding:
      add(SlideDoor(start, 0.0, speed, rng));
      goal.obs[14] = 0.0;
      break;
    case Task::kOpenDrawer:
      add(MoveDrawer(start, 1.0, speed, rng));
      goal.obs[15] = 1.0;
      break;
    case Task::kCloseDrawer:
      add(MoveDrawer(start, 0.0, speed, rng));
      goal.obs[15] = 0.0;
      break;
    case Task::kSweepObject:
      add(PushBlock(start, Eigen::Vector2d(0, -1), b.y() + 0.29, speed, rng, kFlatGraspZ - 0.005));
      break;
    case Task::kKnockObject: {
      // Sideways or towards the robot (away from the cabinet, which would catch the block).
      // Towards the robot only when there is room before the desk's front edge.
      const double centre[3] = {0.0, M_PI, -M_PI / 2};
      const double a = centre[rng.Below(b.y() > -0.08 ? 3 : 2)] + rng.Uniform(-0.4, 0.4);
      // A faster push slides the block instead of tipping it: the knock keeps its own pace.
      add(PushBlock(start, Eigen::Vector2d(std::cos(a), std::sin(a)), 0.14, 1.6 * speed / kExpertPace, rng, kDeskTopZ + 0.095));
      break;
    }
    case Task::kPushRed:
    case Task::kPushGreen:
    case Task::kPushBlue: {
      const int k = static_cast<int>(t) - static_cast<int>(Task::kPushRed);
      add(PressButton(k, speed, rng));
      goal.lights[k] ^= 1;
      break;
    }
    case Task::kRotateLeft:
      add(RotateBlock(start, M_PI / 2, speed, rng));
      break;
    case Task::kRotateRight:
      add(RotateBlock(start, -M_PI / 2, speed, rng));
      break;
    case Task::kSweepLeft:
    case Task::kSweepRight: {
      const double d = rng.Uniform(0.10, 0.18);
      const double dir = t == Task::kSweepLeft ? -1 : 1;
      add(PushBlock(start, Eigen::Vector2d(dir, 0), d, speed, rng, kFlatGraspZ - 0.005));
      set_block(b + Eigen::Vector3d(dir * d, 0, 0));
      break;
    }
    case Task::kPutIntoShelf: {
      add(GraspBlock(start, speed, rng, 0.98));
      const Eigen::Vector3d to(rng.Uniform(-0.36, -0.14), rng.Uniform(0.17, 0.21), kShelfZ + kBlockHalfShort);
      add(PlaceBlock(to, GraspYaw(start), speed, rng, 0.98));
      set_block(to);
      break;
    }
    case Task::kPullOutOfShelf: {
      add(GraspBlock(start, speed, rng, 0.98));
      const Eigen::Vector3d to(rng.Uniform(-0.30, -0.05), rng.Uniform(-0.12, -0.03), kDeskTopZ + kBlockHalfShort);
      add(PlaceBlock(to, GraspYaw(start), speed, rng, 0.98));
      set_block(to);
      break;
    }
  }
  if (intended) *intended = goal;
  return p;
}

}  // namespace pg::tasks
