#include "dataset/coverage.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "dataset/dataset.h"
#include "core/error.h"

namespace pg::dataset {

const std::array<CoverageDim, kCoverageDims>& CoverageDims() {
  static const std::array<CoverageDim, kCoverageDims> d{{
      {"block_x", 8, -0.55, 0.55},
      {"block_y", 9, -0.45, 0.35},
      {"block_z", 10, 0.35, 1.00},
      {"block_roll", 11, -M_PI, M_PI},
      {"block_pitch", 12, -M_PI, M_PI},
      {"block_yaw", 13, -M_PI, M_PI},
      {"door", 14, 0.0, 1.0},
      {"drawer", 15, 0.0, 1.0},
      {"button_red", 16, 0.0, 1.0},
      {"button_green", 17, 0.0, 1.0},
      {"button_blue", 18, 0.0, 1.0},
  }};
  return d;
}

int CoverageBin(double v, double lo, double hi, int bins) {
  if (!(v > lo)) return 0;  // also NaN
  if (v >= hi) return bins - 1;
  const int b = static_cast<int>(std::floor((v - lo) / (hi - lo) * bins));
  return std::clamp(b, 0, bins - 1);
}

uint64_t CoverageCell(const double* obs) {
  uint64_t cell = 0;
  for (const CoverageDim& d : CoverageDims()) cell = cell * kCoverageBins + CoverageBin(obs[d.column], d.lo, d.hi);
  return cell;
}

std::array<int, kCoverageDims> CoverageDigits(uint64_t cell) {
  std::array<int, kCoverageDims> out{};
  for (int i = kCoverageDims - 1; i >= 0; --i) {
    out[i] = static_cast<int>(cell % kCoverageBins);
    cell /= kCoverageBins;
  }
  return out;
}

CoverageCurve ComputeCoverage(const dataset::DatasetReader& reader, double every_s, double max_minutes) {
  if (!(every_s > 0)) Fail("coverage", "the reporting interval must be positive");
  const double hz = reader.info().control_hz;
  CoverageCurve c;
  c.path = reader.path();
  const size_t slash = c.path.find_last_of('/');
  c.label = slash == std::string::npos ? c.path : c.path.substr(slash + 1);
  c.kind = reader.info().kind;
  // Everything in whole samples, so that the marks do not drift with floating-point sums.
  const double max_samples_d = max_minutes * 60.0 * hz;
  const int64_t max_samples = std::isfinite(max_samples_d) ? static_cast<int64_t>(std::llround(max_samples_d))
                                                           : std::numeric_limits<int64_t>::max();
  auto mark = [&](int64_t m) { return static_cast<int64_t>(std::llround(m * every_s * hz)); };
  CoverageCounter counter;
  int64_t k = 0, next = 1;
  c.points.push_back({0.0, 0});
  for (const std::string& name : reader.episode_names()) {
    if (k >= max_samples) break;
    const dataset::Episode e = reader.ReadObservations(name);
    for (int64_t t = 0; t < e.num_samples && k < max_samples; ++t) {
      counter.Add(&e.obs_state[t * dataset::kObsCols]);
      ++k;
      if (t == e.num_samples - 1) counter.Add(&e.next_obs_state[t * dataset::kObsCols]);
      if (k >= mark(next)) {
        c.points.push_back({k / hz / 60.0, counter.cells()});
        while (k >= mark(next)) ++next;
      }
    }
  }
  c.samples = k;
  c.minutes = k / hz / 60.0;
  c.cells = counter.cells();
  if (c.points.back().minutes != c.minutes || c.points.back().cells != c.cells) c.points.push_back({c.minutes, c.cells});
  return c;
}

int64_t CellsAt(const CoverageCurve& curve, double minutes) {
  int64_t cells = 0;
  for (const CoveragePoint& p : curve.points) {
    if (p.minutes > minutes + 1e-9) break;
    cells = p.cells;
  }
  return cells;
}

namespace {

// A "nice" tick step (1, 2 or 5 times a power of ten) giving about `target` intervals over `range`.
double NiceStep(double range, int target) {
  if (!(range > 0)) return 1;
  const double raw = range / target;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (raw <= m * p * (1 + 1e-9)) return m * p;
  return 10 * p;
}

std::string TickLabel(double v, double step) {
  char buf[32];
  if (step >= 1 || v == 0) std::snprintf(buf, sizeof buf, "%.0f", v);
  else std::snprintf(buf, sizeof buf, "%.*f", static_cast<int>(std::ceil(-std::log10(step))), v);
  return buf;
}

const cv::Scalar kPalette[] = {{180, 119, 31}, {14, 127, 255}, {44, 160, 44},  {40, 39, 214},  {189, 103, 148},
                               {75, 86, 140},  {194, 119, 227}, {127, 127, 127}, {34, 189, 188}, {207, 190, 23}};

}  // namespace

std::vector<uint8_t> PlotCoveragePng(const std::vector<CoverageCurve>& curves, int width, int height) {
  const cv::Scalar black(0, 0, 0), grid(225, 225, 225), white(255, 255, 255);
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  const double fs = 0.45;
  cv::Mat img(height, width, CV_8UC3, white);
  const int left = 80, right = 24, top = 46, bottom = 62;
  const cv::Rect plot(left, top, width - left - right, height - top - bottom);

  double xmax = 0, ymax = 0;
  for (const auto& c : curves) {
    xmax = std::max(xmax, c.minutes);
    ymax = std::max(ymax, static_cast<double>(c.cells));
  }
  const double xstep = NiceStep(xmax > 0 ? xmax : 1, 10), ystep = NiceStep(ymax > 0 ? ymax : 1, 6);
  xmax = std::max(xstep, std::ceil(xmax / xstep - 1e-9) * xstep);
  ymax = std::max(ystep, std::ceil(ymax * 1.05 / ystep - 1e-9) * ystep);
  auto px = [&](double m, double cells) {
    return cv::Point(plot.x + static_cast<int>(std::lround(m / xmax * plot.width)),
                     plot.y + plot.height - static_cast<int>(std::lround(cells / ymax * plot.height)));
  };

  // Grid, ticks, tick labels.
  int baseline = 0;
  for (double x = 0; x <= xmax + 1e-9 * xmax; x += xstep) {
    const cv::Point p = px(x, 0);
    cv::line(img, cv::Point(p.x, plot.y), cv::Point(p.x, plot.y + plot.height), grid, 1);
    cv::line(img, p, cv::Point(p.x, p.y + 5), black, 1);
    const std::string s = TickLabel(x, xstep);
    const cv::Size ts = cv::getTextSize(s, font, fs, 1, &baseline);
    cv::putText(img, s, cv::Point(p.x - ts.width / 2, p.y + 8 + ts.height), font, fs, black, 1, cv::LINE_AA);
  }
  for (double y = 0; y <= ymax + 1e-9 * ymax; y += ystep) {
    const cv::Point p = px(0, y);
    cv::line(img, cv::Point(plot.x, p.y), cv::Point(plot.x + plot.width, p.y), grid, 1);
    cv::line(img, cv::Point(p.x - 5, p.y), p, black, 1);
    const std::string s = TickLabel(y, ystep);
    const cv::Size ts = cv::getTextSize(s, font, fs, 1, &baseline);
    cv::putText(img, s, cv::Point(p.x - 8 - ts.width, p.y + ts.height / 2), font, fs, black, 1, cv::LINE_AA);
  }
  cv::rectangle(img, plot, black, 1);

  // Axis labels and title.
  {
    const std::string xl = "collection time (minutes)";
    const cv::Size ts = cv::getTextSize(xl, font, 0.55, 1, &baseline);
    cv::putText(img, xl, cv::Point(plot.x + (plot.width - ts.width) / 2, height - 14), font, 0.55, black, 1, cv::LINE_AA);
    const std::string yl = "distinct interaction cells visited";
    const cv::Size ys = cv::getTextSize(yl, font, 0.55, 1, &baseline);
    cv::Mat label(ys.height + baseline + 4, ys.width + 4, CV_8UC3, white);
    cv::putText(label, yl, cv::Point(2, ys.height + 2), font, 0.55, black, 1, cv::LINE_AA);
    cv::Mat rotated;
    cv::rotate(label, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int y0 = std::max(0, plot.y + (plot.height - rotated.rows) / 2);
    if (y0 + rotated.rows <= height && rotated.cols + 8 <= width) rotated.copyTo(img(cv::Rect(8, y0, rotated.cols, rotated.rows)));
    const std::string title = "Interaction-space coverage (11 object dimensions x 10 bins)";
    const cv::Size tt = cv::getTextSize(title, font, 0.6, 1, &baseline);
    cv::putText(img, title, cv::Point((width - tt.width) / 2, 28), font, 0.6, black, 1, cv::LINE_AA);
  }

  // Curves.
  for (size_t i = 0; i < curves.size(); ++i) {
    std::vector<cv::Point> pts;
    for (const CoveragePoint& p : curves[i].points) pts.push_back(px(p.minutes, static_cast<double>(p.cells)));
    const cv::Scalar col = kPalette[i % (sizeof kPalette / sizeof kPalette[0])];
    if (pts.size() >= 2) cv::polylines(img, pts, false, col, 2, cv::LINE_AA);
    else if (pts.size() == 1) cv::circle(img, pts[0], 3, col, cv::FILLED, cv::LINE_AA);
  }

  // Legend (top left of the plot area).
  if (!curves.empty()) {
    std::vector<std::string> text;
    int w = 0, h = 0;
    for (const auto& c : curves) {
      char buf[64];
      std::snprintf(buf, sizeof buf, ": %lld cells in %.1f min", static_cast<long long>(c.cells), c.minutes);
      text.push_back(c.label + " (" + c.kind + ")" + buf);
      const cv::Size ts = cv::getTextSize(text.back(), font, fs, 1, &baseline);
      w = std::max(w, ts.width);
      h = std::max(h, ts.height);
    }
    const int row = h + 10;
    const cv::Rect box(plot.x + 10, plot.y + 10, std::min(w + 50, plot.width - 20), row * static_cast<int>(curves.size()) + 8);
    cv::rectangle(img, box, white, cv::FILLED);
    cv::rectangle(img, box, cv::Scalar(160, 160, 160), 1);
    for (size_t i = 0; i < curves.size(); ++i) {
      const int y = box.y + 6 + row * static_cast<int>(i) + row / 2;
      const cv::Scalar col = kPalette[i % (sizeof kPalette / sizeof kPalette[0])];
      cv::line(img, cv::Point(box.x + 8, y), cv::Point(box.x + 36, y), col, 2, cv::LINE_AA);
      cv::putText(img, text[i], cv::Point(box.x + 44, y + h / 2), font, fs, black, 1, cv::LINE_AA);
    }
  }

  std::vector<uint8_t> png;
  if (!cv::imencode(".png", img, png)) Fail("coverage plot", "PNG encoding failed");
  return png;
}

}  // namespace pg::dataset
