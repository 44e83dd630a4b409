// Constructed task snapshots for checker tests: a flat block on the desk, the gripper above it.
#pragma once

#include <cmath>

#include "tasks/tasks.h"
#include "tasks/thresholds.h"

namespace pg::test {

inline tasks::Snapshot Base() {
  tasks::Snapshot s;
  s.obs.fill(0);
  s.obs[0] = 0, s.obs[1] = -0.03, s.obs[2] = 0.75;
  s.obs[6] = s.obs[7] = 0.04;
  s.obs[8] = -0.15, s.obs[9] = -0.05, s.obs[10] = tasks::kDeskTopZ + tasks::kBlockHalfShort;  // flat on the desk
  return s;
}
inline tasks::Snapshot Block(tasks::Snapshot s, double x, double y, double z, double roll = 0, double pitch = 0,
                             double yaw = 0) {
  s.obs[8] = x, s.obs[9] = y, s.obs[10] = z, s.obs[11] = roll, s.obs[12] = pitch, s.obs[13] = yaw;
  return s;
}
inline tasks::Snapshot Upright(tasks::Snapshot s) {
  return Block(s, s.obs[8], s.obs[9], tasks::kDeskTopZ + tasks::kBlockHalfLong, 0, M_PI / 2, 0);
}
inline tasks::Snapshot Door(tasks::Snapshot s, double v) { s.obs[14] = v; return s; }
inline tasks::Snapshot Drawer(tasks::Snapshot s, double v) { s.obs[15] = v; return s; }
// The gripper: tool centre at (x, y, z), yaw, both fingers at `fingers`.
inline tasks::Snapshot Gripper(tasks::Snapshot s, double x, double y, double z, double yaw, double fingers) {
  s.obs[0] = x, s.obs[1] = y, s.obs[2] = z, s.obs[3] = 0, s.obs[4] = 0, s.obs[5] = yaw;
  s.obs[6] = s.obs[7] = fingers;
  return s;
}
inline bool Ok(tasks::Task t, const tasks::Snapshot& a, const tasks::Snapshot& b) { return tasks::Success(t, a, b, b); }

}  // namespace pg::test
