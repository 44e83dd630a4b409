#include "robot/script.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace pg::robot {
namespace {

Waypoint W(double x, double y, double z, double yaw, double fingers, double seconds) {
  return Waypoint{Eigen::Vector3d(x, y, z), Eigen::Vector3d(0, 0, yaw), fingers, seconds};
}

// Geometry of models/ (see models/generate.py).
constexpr double kOpen = 0.035, kClosed = 0.0;

std::vector<Waypoint> Door() {
  // Straddle the knob with open fingers, slide it right, let go, lift.
  return {W(-0.245, 0.05, 0.92, 0, 0.02, 1.2), W(-0.245, 0.05, 0.76, 0, 0.02, 0.8),
          W(0.245, 0.05, 0.76, 0, 0.02, 2.0), W(0.245, 0.05, 0.92, 0, 0.02, 0.7)};
}

std::vector<Waypoint> Drawer() {
  // Closed fingers down between handle bar and front, pull out, lift clear.
  return {W(0.26, -0.23, 0.70, 0, kClosed, 1.2), W(0.26, -0.23, 0.47, 0, kClosed, 1.0),
          W(0.26, -0.41, 0.47, 0, kClosed, 1.6), W(0.26, -0.41, 0.70, 0, kClosed, 0.8)};
}

std::vector<Waypoint> Buttons() {
  std::vector<Waypoint> p;
  for (double x : {0.18, 0.28, 0.38}) {
    p.push_back(W(x, 0.20, 0.93, 0, kClosed, 1.0));
    p.push_back(W(x, 0.20, 0.83, 0, kClosed, 0.5));
    p.push_back(W(x, 0.20, 0.83, 0, kClosed, 0.2));
    p.push_back(W(x, 0.20, 0.93, 0, kClosed, 0.4));
  }
  return p;
}

std::vector<Waypoint> Grasp() {
  const double yaw = M_PI / 2;  // fingers close along world y, across the lying block
  return {W(-0.15, -0.05, 0.78, yaw, kOpen, 1.5), W(-0.15, -0.05, 0.628, yaw, kOpen, 1.0),
          W(-0.15, -0.05, 0.628, yaw, kClosed, 0.6), W(-0.15, -0.05, 0.85, yaw, kClosed, 1.2),
          W(0.0, -0.05, 0.85, yaw, kClosed, 1.0), W(0.0, -0.05, 0.85, yaw, kClosed, 0.5)};
}

}  // namespace

std::vector<std::string> ScriptNames() { return {"tour", "door", "drawer", "buttons", "grasp"}; }

std::vector<Waypoint> Script(const std::string& name) {
  if (name == "door") return Door();
  if (name == "drawer") return Drawer();
  if (name == "buttons") return Buttons();
  if (name == "grasp") return Grasp();
  if (name == "tour") {
    std::vector<Waypoint> p;
    for (auto part : {Door(), Drawer(), Buttons(), Grasp()}) p.insert(p.end(), part.begin(), part.end());
    return p;
  }
  std::string names;
  for (const auto& n : ScriptNames()) names += (names.empty() ? "" : ", ") + n;
  Fail("--script", "unknown script '" + name + "' (known: " + names + ")");
}

std::vector<Action> Interpolate(const Action& start, const std::vector<Waypoint>& path, double control_hz, int lead) {
  if (lead < 0) Fail("lead", "must be >= 0 control steps");
  std::vector<Action> out;
  Action from = start;
  for (const Waypoint& w : path) {
    Action to{};
    for (int i = 0; i < 3; ++i) to[i] = w.position[i], to[3 + i] = w.rpy[i];
    to[6] = to[7] = w.fingers;
    const int n = std::max(1, static_cast<int>(std::lround(w.seconds * control_hz)));
    for (int k = 1; k <= n; ++k) {
      const double s = 0.5 - 0.5 * std::cos(M_PI * k / n);
      Action a{};
      for (int i = 0; i < kActionDim; ++i) a[i] = from[i] + s * (to[i] - from[i]);
      out.push_back(a);
    }
    from = to;
  }
  if (lead > 0 && !out.empty()) {
    const size_t n = out.size();
    for (size_t t = 0; t < n; ++t) out[t] = out[std::min(n - 1, t + static_cast<size_t>(lead))];
  }
  return out;
}

}  // namespace pg::robot
