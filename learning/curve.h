// The training-curve PNG (OpenCV drawing; no torch).
#pragma once

#include <cmath>
#include <string>
#include <vector>

namespace pg::learning {

struct CurvePoint {
  double step;
  double loss, nll, kl;
  double val;  // NaN = not measured at this step
  double success = NAN;  // closed-loop validation success 0..1 (NaN = not measured)
};

// Draws loss, NLL, KL and validation loss against the step, and the closed-loop validation
// success on a 0-100% right axis; written atomically.
void DrawCurve(const std::vector<CurvePoint>& points, const std::string& title, const std::string& png_path);
// Reads a metrics.csv written by the trainer.
std::vector<CurvePoint> ReadMetricsCsv(const std::string& text);

}  // namespace pg::learning
