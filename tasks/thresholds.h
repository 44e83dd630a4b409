// Success thresholds of the 18 tasks and the geometry they refer to, in one place (docs/tasks.md
// gives each one's reason). Geometry numbers mirror models/generate.py.
#pragma once

#include <cmath>

namespace pg::tasks {

// Scene geometry (metres).
constexpr double kDeskTopZ = 0.60;
constexpr double kDeskMinX = -0.50, kDeskMaxX = 0.50;
constexpr double kDeskMinY = -0.20, kDeskMaxY = 0.10;  // open surface in front of the cabinet
constexpr double kDrawerTravelM = 0.18;
constexpr double kDrawerMinX = 0.105, kDrawerMaxX = 0.415;   // interior
constexpr double kDrawerMinYClosed = -0.19, kDrawerMaxYClosed = 0.14;
constexpr double kDrawerBottomZ = 0.445, kDrawerTopZ = 0.56;
constexpr double kShelfZ = 0.80, kShelfTopZ = 0.92;
constexpr double kShelfMinX = -0.48, kShelfMaxX = 0.48, kShelfMinY = 0.10, kShelfMaxY = 0.28;
constexpr double kBlockHalfLong = 0.05, kBlockHalfShort = 0.025;

// Block pose classes.
constexpr double kUprightTiltRad = 20.0 * M_PI / 180;  // long axis within 20 deg of vertical
constexpr double kFlatTiltRad = 70.0 * M_PI / 180;     // long axis within 20 deg of horizontal
constexpr double kRestSlackM = 0.015;  // block centre at most this far above resting height
constexpr double kLiftedM = 0.05;      // held block's bottom this far above where it rested = lifted

// "Held": the block is between the fingers and the fingers are closed on it (tasks.h BlockHeld).
// Offsets of the block centre from the tool centre point in the gripper frame (x = the fingers'
// closing axis, y = along the pads, z = against the approach direction).
constexpr double kHeldFingerMinM = 0.015;   // finger opening each side: a 5 cm face gives 0.025,
constexpr double kHeldFingerMaxM = 0.034;   // empty-closed 0, open 0.038-0.045
constexpr double kHeldMaxCloseOffsetM = 0.015;  // centred between the pads (they close symmetrically)
constexpr double kHeldMaxAlongM = 0.05;         // the pads touch the block somewhere along its length
constexpr double kHeldMaxDepthM = 0.06;         // within the pads' 7 cm height

// Articulations (open amounts in [0, 1]).
constexpr double kOpenedAtLeast = 0.75;   // door / drawer "open"
constexpr double kClosedAtMost = 0.25;    // door / drawer "closed"
constexpr double kMovedAtLeast = 0.5;     // and it must have moved this much during the task

// Block goals.
constexpr double kGoalPosTolM = 0.05;     // grasp-and-lift: block within 5 cm of the goal position
constexpr double kSweepGoalTolM = 0.04;   // sweep left/right: within 4 cm of the goal x
constexpr double kSweepMinM = 0.05;       // ... after moving at least 5 cm the right way
constexpr double kSweepMaxLateralM = 0.05;
constexpr double kRotateMinRad = 60.0 * M_PI / 180;   // rotate: 60..120 deg about z
constexpr double kRotateMaxRad = 120.0 * M_PI / 180;
constexpr double kRotateMaxTravelM = 0.10;            // ... staying roughly in place
constexpr double kKnockedTiltRad = 60.0 * M_PI / 180; // knock: long axis > 60 deg from vertical

// The thresholds that keep opposite tasks apart, as values a test can change (Success() with a
// Thresholds argument): tests/tasks/opposite_test.cpp breaks them on purpose to show that its
// check fails when they no longer separate the pairs.
struct Thresholds {
  double opened_at_least = kOpenedAtLeast;
  double closed_at_most = kClosedAtMost;
  double moved_at_least = kMovedAtLeast;
  double rotate_min_rad = kRotateMinRad;
  double rotate_max_rad = kRotateMaxRad;
  double sweep_min_m = kSweepMinM;
};

}  // namespace pg::tasks
