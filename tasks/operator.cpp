#include "tasks/operator.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "robot/arm.h"
#include "tasks/thresholds.h"

namespace pg::tasks {
namespace {

using prim::Path;

constexpr double kFlatZ = kDeskTopZ + kBlockHalfShort;

struct Choice {
  const char* name;
  double weight;
  std::function<Path()> make;
};

// A random free spot on the open desk surface.
Eigen::Vector3d DeskSpot(Rng& rng) { return {rng.Uniform(-0.38, 0.38), rng.Uniform(-0.15, -0.03), kFlatZ}; }
Eigen::Vector3d ShelfSpot(Rng& rng) { return {rng.Uniform(-0.40, -0.05), rng.Uniform(0.16, 0.22), kShelfZ + kBlockHalfShort}; }

}  // namespace

const std::vector<std::string>& Operator::RareBehaviours() {
  static const std::vector<std::string> v = {"stand_up", "lift_upright", "put_in_drawer", "pick_from_drawer",
                                             "sweep_into_drawer", "place_by_drawer"};
  return v;
}

const std::vector<std::string>& Operator::Repertoire() {
  static const std::vector<std::string> r = {
      "open_door", "close_door", "slide_door_partly", "open_drawer", "close_drawer", "drawer_partly",
      "press_button", "press_button_twice", "pick_place_desk", "lift_and_hold", "put_in_shelf",
      "put_in_drawer", "sweep_into_drawer", "push_block", "rotate_block", "knock_over", "drop_block",
      "door_with_block", "pull_from_shelf", "push_in_shelf", "pick_from_drawer", "grab_anywhere", "stand_up",
      "lift_upright", "place_by_drawer", "turn_block", "fidget"};
  return r;
}

bool Operator::BlockLost(const Snapshot& s) {
  if (BlockInDrawer(s)) return false;
  const Eigen::Vector3d b = BlockPos(s);
  return b.z() < 0.45 || b.x() < -0.55 || b.x() > 0.55 || b.y() < -0.45 || b.y() > 0.30;
}

std::vector<Task> Operator::ExpertFeasible(const Snapshot& s) {
  std::vector<Task> t;
  const double door = s.obs[14], drawer = s.obs[15];
  const Eigen::Vector3d b = BlockPos(s);
  const bool desk = BlockOnDesk(s), flat = desk && BlockFlat(s), upright = desk && BlockUpright(s);
  const bool front = b.y() > -0.14 && b.y() < -0.02 && std::abs(b.x()) < 0.38;  // where the experts' starts lie
  if (BlockInDrawer(s) && drawer > 0.9) t.push_back(Task::kGraspLift);
  if (upright && front) t.insert(t.end(), {Task::kGraspUpright, Task::kKnockObject});
  if (flat && front) t.insert(t.end(), {Task::kGraspFlat, Task::kRotateLeft, Task::kRotateRight, Task::kPutIntoShelf});
  t.push_back(door < 0.5 ? Task::kOpenSliding : Task::kCloseSliding);
  if (!BlockInDrawer(s)) t.push_back(drawer < 0.5 ? Task::kOpenDrawer : Task::kCloseDrawer);
  if (flat && drawer > 0.92 && b.x() > 0.19 && b.x() < 0.33 && b.y() > -0.11 && b.y() < -0.05) t.push_back(Task::kSweepObject);
  t.insert(t.end(), {Task::kPushRed, Task::kPushGreen, Task::kPushBlue});
  if (flat && front && b.x() > -0.2) t.push_back(Task::kSweepLeft);
  if (flat && front && b.x() < 0.2) t.push_back(Task::kSweepRight);
  if (BlockInShelf(s)) t.push_back(Task::kPullOutOfShelf);
  return t;
}

prim::Path Operator::Next(const Snapshot& s, Rng& rng, std::string* behaviour, const std::string& retry) const {
  using namespace prim;
  // rest_seconds > 0: the arm held still where the behaviour ended (drawn only when enabled).
  auto rest = [&](Path* p) {
    if (o_.rest_seconds > 0)
      p->push_back({p->back().position, p->back().rpy, p->back().fingers, rng.Uniform(0.3, std::max(0.3, o_.rest_seconds))});
  };
  // With the experts' habits: one of their task plans, as they would play it from here (drawn
  // only when enabled, so the default stream of random numbers is the operator's without it).
  if (o_.expert_share > 0 && rng.Bernoulli(o_.expert_share)) {
    const std::vector<Task> feasible = ExpertFeasible(s);
    const Task t = feasible[rng.Below(feasible.size())];
    Snapshot intended;
    Path p = Experts(c_).Plan(t, s, rng, &intended);
    if (t == Task::kGraspFlat || t == Task::kGraspUpright) {
      // Held up: put it down again somewhere on the desk.
      const Path place = PlaceBlock(DeskSpot(rng), p.back().rpy.z(), kExpertPace, rng, p.back().position.z());
      p.insert(p.end(), place.begin(), place.end());
    }
    if (behaviour) *behaviour = std::string("expert_") + Name(t);
    rest(&p);
    return p;
  }
  const double speed = o_.pace * rng.Uniform(o_.min_speed, o_.max_speed);
  const double door = s.obs[14], drawer = s.obs[15];
  const bool lost = BlockLost(s);
  const bool on_desk = BlockOnDesk(s), in_shelf = BlockInShelf(s), in_drawer = BlockInDrawer(s);
  const Eigen::Vector3d b = BlockPos(s);

  // Imperfect execution: the operator sometimes aims a few centimetres off.
  auto aim = [&](Snapshot t) {
    if (rng.Bernoulli(o_.miss_probability)) {
      const double a = rng.Uniform(-M_PI, M_PI), r = rng.Uniform(0.02, 0.035);
      t.obs[8] += r * std::cos(a);
      t.obs[9] += r * std::sin(a);
    }
    return t;
  };
  // Play grasps anywhere along the block, not at its centre as the experts do.
  auto offgrip = [&](Snapshot t) {
    if (BlockFlat(t)) {
      const double h = BlockHeadingRad(t), a = rng.Uniform(-o_.offgrip_m, o_.offgrip_m);
      t.obs[8] += a * std::cos(h);
      t.obs[9] += a * std::sin(h);
    }
    return aim(t);
  };
  auto jitter = [&](Path p) {
    for (auto& w : p) {
      w.position.x() += rng.Uniform(-o_.noise_m, o_.noise_m);
      w.position.y() += rng.Uniform(-o_.noise_m, o_.noise_m);
      w.position.z() += rng.Uniform(0.0, o_.noise_m);  // never lower than planned: no desk crashes
      w.rpy.z() += rng.Uniform(-0.05, 0.05);
    }
    return p;
  };
  // Grasp, carry and place; sometimes the block slips out on the way.
  auto carry = [&](const Eigen::Vector3d& to, double yaw, double travel_z) {
    Path p = GraspBlock(offgrip(s), speed, rng, travel_z);
    if (rng.Bernoulli(o_.drop_probability)) {
      const Eigen::Vector3d mid = 0.5 * (b + to) + Eigen::Vector3d(0, 0, travel_z - 0.5 * (b.z() + to.z()));
      p.push_back({mid, Eigen::Vector3d(0, 0, yaw), 0.0, 0.8 / speed});
      p.push_back({mid, Eigen::Vector3d(0, 0, yaw), 0.04, 0.3 / speed});
      return p;
    }
    const Path place = PlaceBlock(to, yaw, speed, rng, travel_z);
    p.insert(p.end(), place.begin(), place.end());
    return p;
  };

  std::vector<Choice> c;
  // Articulated parts: always afforded.
  c.push_back({"open_door", door < 0.6 ? 1.0 : 0.0, [&] { return SlideDoor(s, rng.Uniform(0.8, 1.0), speed, rng); }});
  c.push_back({"close_door", door > 0.4 ? 1.0 : 0.0, [&] { return SlideDoor(s, rng.Uniform(0.0, 0.2), speed, rng); }});
  c.push_back({"slide_door_partly", 0.4, [&] { return SlideDoor(s, rng.Uniform(0.0, 1.0), speed, rng); }});
  c.push_back({"open_drawer", drawer < 0.6 ? (in_drawer ? 2.5 : 1.6) : 0.0,
               [&] { return MoveDrawer(s, rng.Uniform(0.85, 1.0), speed, rng); }});
  c.push_back({"close_drawer", drawer > 0.4 && !(in_drawer && drawer < 0.8) ? 1.3 : 0.0,
               [&] { return MoveDrawer(s, rng.Uniform(0.0, 0.15), speed, rng); }});
  c.push_back({"drawer_partly", 0.4, [&] { return MoveDrawer(s, rng.Uniform(0.0, 1.0), speed, rng); }});
  c.push_back({"press_button", 1.2, [&] { return PressButton(static_cast<int>(rng.Below(3)), speed, rng); }});
  c.push_back({"press_button_twice", 0.3, [&] {
                 const int k = static_cast<int>(rng.Below(3));
                 Path p = PressButton(k, speed, rng), q = PressButton(k, speed * 1.3, rng);
                 p.insert(p.end(), q.begin() + 1, q.end());
                 return p;
               }});
  // The block, where it is.
  if (!lost) {
    const double block_w = on_desk ? 1.0 : 0.0;
    c.push_back({"pick_place_desk", 1.2 * block_w, [&] {
                   return carry(DeskSpot(rng), HalfTurn(GraspYaw(s) + rng.Uniform(-1.2, 1.2)), rng.Uniform(0.70, 0.85));
                 }});
    c.push_back({"lift_and_hold", 0.8 * block_w, [&] {
                   Path p = GraspBlock(offgrip(s), speed, rng, rng.Uniform(0.72, 0.9));
                   const Eigen::Vector3d to(b.x() + rng.Uniform(-0.08, 0.08), b.y() + rng.Uniform(-0.06, 0.06),
                                            rng.Uniform(0.75, 0.9));
                   p.push_back({to, p.back().rpy, 0.0, 0.9 / speed});
                   p.push_back({to, p.back().rpy, 0.0, rng.Uniform(0.2, 1.0)});
                   const Path place = PlaceBlock(DeskSpot(rng), p.back().rpy.z(), speed, rng, to.z());
                   p.insert(p.end(), place.begin(), place.end());
                   return p;
                 }});
    c.push_back({"put_in_shelf", 1.6 * block_w, [&] { return carry(ShelfSpot(rng), GraspYaw(s), 0.98); }});
    c.push_back({"put_in_drawer", drawer > 0.85 ? 4.0 * block_w : 0.0, [&] {
                   const double front = kDrawerMinYClosed - drawer * kDrawerTravelM;
                   const Eigen::Vector3d to(rng.Uniform(0.20, 0.32), front + 0.065 + rng.Uniform(0, 0.02),
                                            kDrawerBottomZ + kBlockHalfShort + 0.01);
                   return carry(to, 0.0, 0.72);
                 }});
    const bool sweepable = on_desk && drawer > 0.9 && b.x() > 0.17 && b.x() < 0.35 && BlockFlat(s);
    c.push_back({"sweep_into_drawer", sweepable ? 4.0 : 0.0, [&] {
                   return PushBlock(aim(s), Eigen::Vector2d(0, -1), b.y() + 0.29, speed, rng, kFlatZ + 0.002);
                 }});
    c.push_back({"push_block", 1.2 * block_w, [&] {
                   // A push that keeps the block on the desk.
                   Eigen::Vector2d dir;
                   double dist = 0;
                   for (int tries = 0; tries < 10; ++tries) {
                     const double a = rng.Uniform(-M_PI, M_PI);
                     dir = Eigen::Vector2d(std::cos(a), std::sin(a));
                     dist = rng.Uniform(0.05, 0.2);
                     const Eigen::Vector2d end = b.head<2>() + dist * dir;
                     if (end.x() > -0.4 && end.x() < 0.4 && end.y() > -0.16 && end.y() < 0.0) break;
                     dist = 0.03;
                   }
                   const double z = BlockUpright(s) ? kDeskTopZ + rng.Uniform(0.03, 0.09) : kFlatZ + 0.002;
                   return PushBlock(aim(s), dir, dist, speed, rng, z);
                 }});
    c.push_back({"rotate_block", BlockFlat(s) ? 2.6 * block_w : 0.0, [&] {
                   // Either way, by anything from a third of a turn to a little over a quarter.
                   const double a = (rng.Bernoulli(0.5) ? 1 : -1) * rng.Uniform(0.7, 2.0);
                   return RotateBlock(aim(s), a, speed, rng);
                 }});
    // Turn the block about a quarter either way, gripped off its centre (the experts grip it at
    // the centre and turn exactly 90 degrees).
    c.push_back({"turn_block", BlockFlat(s) ? 1.5 * block_w : 0.0, [&] {
                   const double a = (rng.Bernoulli(0.5) ? 1 : -1) * rng.Uniform(1.2, 1.8);
                   return RotateBlock(offgrip(s), a, speed, rng);
                 }});
    c.push_back({"knock_over", BlockUpright(s) ? 2.5 * block_w : 0.0, [&] {
                   // Any direction but into the cabinet, at a varying height and push length.
                   const double a = rng.Uniform(-M_PI, 0.0) + (rng.Bernoulli(0.3) ? rng.Uniform(-0.5, 0.5) : 0.0);
                   return PushBlock(s, Eigen::Vector2d(std::cos(a), std::sin(a)), rng.Uniform(0.08, 0.16),
                                    speed * rng.Uniform(1.0, 1.8), rng, kDeskTopZ + rng.Uniform(0.075, 0.1));
                 }});
    // Stand a flat block on its end, where it lies or somewhere else on the desk.
    c.push_back({"stand_up", on_desk && BlockFlat(s) ? 1.6 : 0.0, [&] {
                   const Eigen::Vector2d where = rng.Bernoulli(0.5)
                       ? Eigen::Vector2d(b.x() + rng.Uniform(-0.05, 0.05), b.y() + rng.Uniform(-0.03, 0.03))
                       : Eigen::Vector2d(rng.Uniform(-0.3, 0.3), rng.Uniform(-0.13, -0.04));
                   const Eigen::Vector2d w(std::clamp(where.x(), -0.35, 0.35), std::clamp(where.y(), -0.14, -0.03));
                   return StandUp(offgrip(s), w, (rng.Bernoulli(0.5) ? 1 : -1) * rng.Uniform(1.22, 1.38), speed, rng);
                 }});
    // Pick an upright block up by its top and wave it about before setting it down (flat).
    c.push_back({"lift_upright", on_desk && BlockUpright(s) ? 1.5 : 0.0, [&] {
                   Path p = GraspBlock(aim(s), speed, rng, rng.Uniform(0.76, 0.9));
                   const double yaw = p.back().rpy.z();
                   for (int k = 0, n = 1 + static_cast<int>(rng.Below(2)); k < n; ++k)
                     p.push_back({Eigen::Vector3d(b.x() + rng.Uniform(-0.1, 0.1), b.y() + rng.Uniform(-0.05, 0.05),
                                                  rng.Uniform(0.76, 0.9)),
                                  Eigen::Vector3d(0, 0, yaw + rng.Uniform(-0.5, 0.5)), 0.0, rng.Uniform(0.5, 1.2) / speed});
                   const Path place = PlaceBlock(DeskSpot(rng), p.back().rpy.z(), speed, rng, p.back().position.z());
                   p.insert(p.end(), place.begin(), place.end());
                   return p;
                 }});
    // With the drawer open, put the block down in front of it (where it can be swept in).
    c.push_back({"place_by_drawer", on_desk && drawer > 0.85 && !sweepable ? 2.0 : 0.0, [&] {
                   const Eigen::Vector3d to(rng.Uniform(0.2, 0.32), rng.Uniform(-0.11, -0.05), kFlatZ);
                   return carry(to, HalfTurn(rng.Uniform(-0.3, 0.3) + M_PI / 2), rng.Uniform(0.72, 0.85));
                 }});
    c.push_back({"drop_block", 0.4 * block_w, [&] {
                   Path p = GraspBlock(aim(s), speed, rng, rng.Uniform(0.68, 0.8));
                   const Eigen::Vector3d to(rng.Uniform(-0.3, 0.3), rng.Uniform(-0.14, -0.03), p.back().position.z());
                   p.push_back({to, p.back().rpy, 0.0, 1.0 / speed});
                   p.push_back({to, p.back().rpy, 0.04, 0.3 / speed});
                   return p;
                 }});
    c.push_back({"door_with_block", door < 0.85 ? 0.5 * block_w : 0.0, [&] {
                   // Carry the block and shove the door along by its knob with it.
                   const double knob = -0.245 + door * 0.49;
                   Path p = GraspBlock(aim(s), speed, rng, 0.80);
                   const double yaw = p.back().rpy.z();
                   const double x0 = knob - 0.075, x1 = std::min(knob + rng.Uniform(0.1, 0.25), 0.2);
                   p.push_back({Eigen::Vector3d(x0, 0.04, 0.80), Eigen::Vector3d(0, 0, yaw), 0.0, 1.0 / speed});
                   p.push_back({Eigen::Vector3d(x0, 0.04, 0.745), Eigen::Vector3d(0, 0, yaw), 0.0, 0.5 / speed});
                   p.push_back({Eigen::Vector3d(x1, 0.04, 0.745), Eigen::Vector3d(0, 0, yaw), 0.0, 1.2 / speed});
                   p.push_back({Eigen::Vector3d(x1, 0.04, 0.80), Eigen::Vector3d(0, 0, yaw), 0.0, 0.5 / speed});
                   const Path place = PlaceBlock(DeskSpot(rng), yaw, speed, rng, 0.80);
                   p.insert(p.end(), place.begin(), place.end());
                   return p;
                 }});
    c.push_back({"pull_from_shelf", in_shelf ? 3.0 : 0.0, [&] { return carry(DeskSpot(rng), GraspYaw(s), 0.98); }});
    c.push_back({"push_in_shelf", in_shelf ? 0.4 : 0.0, [&] {
                   const double dx = (b.x() > -0.25 ? -1 : 1) * rng.Uniform(0.05, 0.12);
                   return PushBlock(aim(s), Eigen::Vector2d(dx > 0 ? 1 : -1, 0), std::abs(dx), speed, rng,
                                    kShelfZ + kBlockHalfShort + 0.002);
                 }});
    c.push_back({"pick_from_drawer", in_drawer && drawer > 0.8 ? 5.0 : 0.0, [&] {
                   if (rng.Bernoulli(0.15)) return carry(ShelfSpot(rng), GraspYaw(s), 0.98);
                   return carry(DeskSpot(rng), HalfTurn(GraspYaw(s) + rng.Uniform(-0.6, 0.6)), rng.Uniform(0.72, 0.82));
                 }});
    const bool elsewhere = !on_desk && !in_shelf && !in_drawer;
    c.push_back({"grab_anywhere", elsewhere ? 2.0 : 0.0, [&] {
                   // The block is tipped against something or resting oddly: pick it up, put it down.
                   return carry(DeskSpot(rng), GraspYaw(s), 0.85);
                 }});
  }
  c.push_back({"fidget", o_.fidget_probability * 7.0, [&] {
                 Path p;
                 const int n = 1 + static_cast<int>(rng.Below(3));
                 for (int i = 0; i < n; ++i)
                   p.push_back({Eigen::Vector3d(rng.Uniform(-0.35, 0.35), rng.Uniform(-0.25, 0.05), rng.Uniform(0.70, 0.95)),
                                Eigen::Vector3d(rng.Uniform(-0.2, 0.2), rng.Uniform(-0.2, 0.2), rng.Uniform(-1.5, 1.5)),
                                rng.Uniform(0.0, 0.045), rng.Uniform(0.4, 1.5) / speed});
                 return p;
               }});

  // Retrying: a behaviour that just failed to move the block is likely to be tried again.
  for (auto& ch : c)
    if (!retry.empty() && retry == ch.name) ch.weight *= o_.retry_boost;
  if (o_.rare_boost != 1.0) {
    const auto& rare = RareBehaviours();
    for (auto& ch : c)
      if (std::find(rare.begin(), rare.end(), ch.name) != rare.end()) ch.weight *= o_.rare_boost;
  }
  double total = 0;
  for (const auto& ch : c) total += ch.weight;
  double r = rng.Uniform(0.0, total);
  const Choice* pick = &c.back();
  for (const auto& ch : c) {
    if (r < ch.weight) {
      pick = &ch;
      break;
    }
    r -= ch.weight;
  }
  if (behaviour) *behaviour = pick->name;
  Path p = jitter(pick->make());
  // How play moves differently from the experts (docs/play.md): uneven pacing (every segment's
  // duration scaled on its own), a detour on the way to the first waypoint, and hesitations.
  for (auto& w : p) w.seconds *= rng.Uniform(o_.segment_scale_min, o_.segment_scale_max);
  if (rng.Bernoulli(o_.detour_probability)) {
    const Eigen::Vector3d from(s.obs[0], s.obs[1], s.obs[2]);
    const Eigen::Vector3d to = p.front().position;
    Eigen::Vector2d side(-(to - from).y(), (to - from).x());
    if (side.norm() > 1e-6) side.normalize();
    Eigen::Vector3d via = 0.5 * (from + to);
    via.head<2>() += rng.Uniform(-0.08, 0.08) * side;
    via.z() = std::max({via.z() + rng.Uniform(0.02, 0.1), from.z(), 0.70});
    const double sec = p.front().seconds;
    p.front().seconds = 0.6 * sec;
    p.insert(p.begin(), robot::Waypoint{via, p.front().rpy, p.front().fingers, 0.6 * sec});
  }
  if (rng.Bernoulli(o_.pause_probability)) {
    const size_t k = rng.Below(p.size());
    robot::Waypoint pause = p[k];
    pause.seconds = rng.Uniform(0.2, 0.7);
    p.insert(p.begin() + static_cast<long>(k) + 1, pause);
  }
  // Finish clear of the scene, at a varying height, before the next goal.
  const robot::Waypoint& last = p.back();
  p.push_back({Eigen::Vector3d(last.position.x(), last.position.y(), std::max(last.position.z(), rng.Uniform(0.74, 0.9))),
               last.rpy, last.fingers, rng.Uniform(0.3, 0.8) / speed});
  // Sometimes back to rest: near the home pose, where a person would put the controller down
  // between goals (and where the expert demos start). Drawn only when enabled, so the default
  // stream of random numbers is that of the operator without it.
  if (o_.home_probability > 0 && rng.Bernoulli(o_.home_probability)) {
    robot::Waypoint home = prim::GoHome(c_, speed).front();
    home.position += Eigen::Vector3d(rng.Uniform(-0.03, 0.03), rng.Uniform(-0.03, 0.03), rng.Uniform(-0.02, 0.02));
    home.seconds *= rng.Uniform(0.8, 1.3);
    p.push_back(home);
    p.push_back({home.position, home.rpy, home.fingers, rng.Uniform(0.1, 0.6)});
  }
  rest(&p);
  return p;
}

}  // namespace pg::tasks
