#include "learning/curve.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "core/files.h"

namespace pg::learning {

std::vector<CurvePoint> ReadMetricsCsv(const std::string& text) {
  std::vector<CurvePoint> pts;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    std::string x;
    while (std::getline(ls, x, ',')) f.push_back(x);
    if (f.size() < 5) continue;
    auto num = [](const std::string& s) { return s.empty() ? NAN : std::strtod(s.c_str(), nullptr); };
    pts.push_back({num(f[0]), num(f[1]), num(f[2]), num(f[3]), num(f[4]), f.size() > 7 ? num(f[7]) : NAN});
  }
  return pts;
}

void DrawCurve(const std::vector<CurvePoint>& pts, const std::string& title, const std::string& png) {
  const int W = 900, H = 520, L = 80, R = 20, T = 40, B = 60;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  double x1 = 1, y0 = INFINITY, y1 = -INFINITY;
  for (const auto& p : pts) {
    x1 = std::max(x1, p.step);
    for (double v : {p.loss, p.nll, p.val})
      if (std::isfinite(v)) y0 = std::min(y0, v), y1 = std::max(y1, v);
  }
  if (!std::isfinite(y0)) y0 = 0, y1 = 1;
  if (y1 - y0 < 1e-9) y1 = y0 + 1;
  const double pad = 0.05 * (y1 - y0);
  y0 -= pad;
  y1 += pad;
  auto X = [&](double s) { return L + static_cast<int>((W - L - R) * s / x1); };
  auto Y = [&](double v) { return H - B - static_cast<int>((H - T - B) * (v - y0) / (y1 - y0)); };
  const auto font = cv::FONT_HERSHEY_SIMPLEX;
  cv::rectangle(img, {L, T}, {W - R, H - B}, cv::Scalar(0, 0, 0), 1);
  char buf[64];
  for (int i = 0; i <= 5; ++i) {
    const double v = y0 + (y1 - y0) * i / 5;
    std::snprintf(buf, sizeof buf, "%.3g", v);
    cv::putText(img, buf, {5, Y(v) + 5}, font, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    cv::line(img, {L, Y(v)}, {W - R, Y(v)}, cv::Scalar(225, 225, 225), 1);
    const double s = x1 * i / 5;
    std::snprintf(buf, sizeof buf, "%.0f", s);
    cv::putText(img, buf, {X(s) - 15, H - B + 20}, font, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  cv::putText(img, "step", {W / 2 - 20, H - 15}, font, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::putText(img, title, {L, 25}, font, 0.55, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  struct S {
    const char* name;
    double CurvePoint::*f;
    cv::Scalar col;
  };
  const S series[] = {{"train loss", &CurvePoint::loss, {200, 80, 0}},
                      {"train action NLL", &CurvePoint::nll, {0, 160, 0}},
                      {"val loss", &CurvePoint::val, {0, 0, 220}}};
  int li = 0;
  for (const S& s : series) {
    cv::Point prev(-1, -1);
    for (const auto& p : pts) {
      const double v = p.*(s.f);
      if (!std::isfinite(v)) continue;
      cv::Point q(X(p.step), Y(v));
      if (prev.x >= 0) cv::line(img, prev, q, s.col, 2, cv::LINE_AA);
      if (pts.size() < 60) cv::circle(img, q, 3, s.col, cv::FILLED, cv::LINE_AA);
      prev = q;
    }
    cv::line(img, {W - R - 190, T + 18 + 20 * li}, {W - R - 160, T + 18 + 20 * li}, s.col, 2);
    cv::putText(img, s.name, {W - R - 150, T + 23 + 20 * li}, font, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    ++li;
  }
  // Closed-loop validation success on the right axis (0-100%).
  bool any = false;
  cv::Point prev(-1, -1);
  const cv::Scalar mag(200, 0, 200);
  for (const auto& p : pts) {
    if (!std::isfinite(p.success)) continue;
    any = true;
    cv::Point q(X(p.step), H - B - static_cast<int>((H - T - B) * p.success));
    if (prev.x >= 0) cv::line(img, prev, q, mag, 2, cv::LINE_AA);
    cv::circle(img, q, 4, mag, cv::FILLED, cv::LINE_AA);
    prev = q;
  }
  if (any) {
    for (int i = 0; i <= 4; ++i) {
      std::snprintf(buf, sizeof buf, "%d%%", 25 * i);
      cv::putText(img, buf, {W - R - 38, H - B - (H - T - B) * i / 4 - 3}, font, 0.4, mag, 1, cv::LINE_AA);
    }
    cv::line(img, {W - R - 190, T + 18 + 20 * li}, {W - R - 160, T + 18 + 20 * li}, mag, 2);
    cv::putText(img, "val success (right)", {W - R - 150, T + 23 + 20 * li}, font, 0.45, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
  }
  std::vector<uchar> enc;
  if (!cv::imencode(".png", img, enc)) Fail(png, "PNG encoding failed");
  WriteFileAtomic(png, std::string(enc.begin(), enc.end()));
}

}  // namespace pg::learning
