// The training-curve PNG (OpenCV drawing; no torch).
#pragma once

#include <string>
#include <vector>

namespace pg::learning {

struct CurvePoint {
  double step;
  double loss, nll, kl;
  double val;  // NaN = not measured at this step
};

// Draws loss, NLL, KL and validation loss against the step; written atomically.
void DrawCurve(const std::vector<CurvePoint>& points, const std::string& title, const std::string& png_path);
// Reads a metrics.csv written by the trainer.
std::vector<CurvePoint> ReadMetricsCsv(const std::string& text);

}  // namespace pg::learning
