// Robustness plots with OpenCV drawing: success against end-effector perturbation.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "eval/evaluate.h"

namespace pg::eval {
namespace {

const cv::Scalar kColours[] = {{200, 90, 30}, {160, 60, 150}, {40, 160, 230}, {60, 160, 60}, {60, 60, 200}, {120, 120, 120}};

struct Series {
  std::string label;
  std::vector<std::pair<double, double>> xy;  // perturbation m, success 0..1
};

// One panel: axes 0..max_x m and 0..100 %, ticks, lines with markers.
void Panel(cv::Mat& img, cv::Rect r, const std::vector<Series>& series, double max_x, const std::string& title,
           double font, bool axis_labels) {
  const int l = r.x + static_cast<int>(60 * font), b = r.y + r.height - static_cast<int>(40 * font);
  const int w = r.x + r.width - 12 - l, h = b - (r.y + static_cast<int>(34 * font));
  auto X = [&](double x) { return l + static_cast<int>(w * x / max_x); };
  auto Y = [&](double y) { return b - static_cast<int>(h * y); };
  cv::putText(img, title, {l, r.y + static_cast<int>(20 * font)}, cv::FONT_HERSHEY_SIMPLEX, 0.55 * font, {0, 0, 0}, 1, cv::LINE_AA);
  for (int i = 0; i <= 4; ++i) {
    const int y = Y(i / 4.0);
    cv::line(img, {l, y}, {l + w, y}, {225, 225, 225}, 1);
    char buf[16];
    std::snprintf(buf, sizeof buf, "%d", i * 25);
    cv::putText(img, buf, {l - static_cast<int>(34 * font), y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4 * font, {60, 60, 60}, 1, cv::LINE_AA);
  }
  for (int i = 0; i <= 4; ++i) {
    const double x = max_x * i / 4;
    char buf[16];
    std::snprintf(buf, sizeof buf, "%g", std::round(x * 1000) / 1000);
    cv::putText(img, buf, {X(x) - 10, b + static_cast<int>(16 * font)}, cv::FONT_HERSHEY_SIMPLEX, 0.4 * font, {60, 60, 60}, 1, cv::LINE_AA);
  }
  cv::rectangle(img, {l, Y(1)}, {l + w, b}, {0, 0, 0}, 1);
  if (axis_labels) {
    cv::putText(img, "perturbation (m)", {l + w / 2 - 60, b + static_cast<int>(34 * font)}, cv::FONT_HERSHEY_SIMPLEX,
                0.5 * font, {0, 0, 0}, 1, cv::LINE_AA);
  }
  for (size_t k = 0; k < series.size(); ++k) {
    const cv::Scalar c = kColours[k % 6];
    for (size_t i = 0; i < series[k].xy.size(); ++i) {
      const cv::Point p(X(series[k].xy[i].first), Y(series[k].xy[i].second));
      cv::circle(img, p, 3, c, cv::FILLED, cv::LINE_AA);
      if (i > 0)
        cv::line(img, {X(series[k].xy[i - 1].first), Y(series[k].xy[i - 1].second)}, p, c, 2, cv::LINE_AA);
    }
  }
}

std::vector<Series> MethodSeries(const std::vector<MethodSummary>& ss, const std::string& task, double* max_x) {
  std::vector<Series> out;
  *max_x = 0;
  for (const auto& s : ss) {
    auto it = std::find_if(out.begin(), out.end(), [&](const Series& x) { return x.label == s.label; });
    if (it == out.end()) {
      out.push_back({s.label, {}});
      it = out.end() - 1;
    }
    double v = s.mean;
    if (!task.empty()) {
      auto t = s.per_task.find(task);
      if (t == s.per_task.end()) continue;
      v = t->second;
    }
    it->xy.push_back({s.perturb_m, v});
    *max_x = std::max(*max_x, s.perturb_m);
  }
  for (auto& s : out) std::sort(s.xy.begin(), s.xy.end());
  if (*max_x <= 0) *max_x = 0.4;
  return out;
}

std::vector<uint8_t> Encode(const cv::Mat& img) {
  std::vector<uint8_t> png;
  if (!cv::imencode(".png", img, png)) Fail("plot", "PNG encoding failed");
  return png;
}

void Legend(cv::Mat& img, const std::vector<Series>& series, int x, int y) {
  for (size_t k = 0; k < series.size(); ++k) {
    const int yy = y + static_cast<int>(k) * 20;
    cv::line(img, {x, yy}, {x + 24, yy}, kColours[k % 6], 2, cv::LINE_AA);
    cv::putText(img, series[k].label, {x + 30, yy + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1, cv::LINE_AA);
  }
}

}  // namespace

std::vector<uint8_t> PlotRobustness(const std::vector<MethodSummary>& ss) {
  cv::Mat img(480, 780, CV_8UC3, cv::Scalar(255, 255, 255));
  double max_x;
  const auto series = MethodSeries(ss, "", &max_x);
  Panel(img, {0, 0, 540, 480}, series, max_x, "success % (mean of 18 tasks) against perturbation", 1.0, true);
  Legend(img, series, 550, 60);
  return Encode(img);
}

std::vector<uint8_t> PlotRobustnessPerTask(const std::vector<MethodSummary>& ss) {
  const int cols = 6, rows = 3, pw = 260, ph = 200;
  cv::Mat img(rows * ph + 40, cols * pw, CV_8UC3, cv::Scalar(255, 255, 255));
  int k = 0;
  std::vector<Series> any;
  for (tasks::Task t : tasks::AllTasks()) {
    double max_x;
    const auto series = MethodSeries(ss, tasks::Name(t), &max_x);
    if (any.empty()) any = series;
    Panel(img, {(k % cols) * pw, (k / cols) * ph, pw, ph}, series, max_x, tasks::Name(t), 0.8, false);
    ++k;
  }
  for (size_t i = 0; i < any.size(); ++i) {
    const int x = 20 + static_cast<int>(i) * 220, y = rows * ph + 22;
    cv::line(img, {x, y}, {x + 24, y}, kColours[i % 6], 2, cv::LINE_AA);
    cv::putText(img, any[i].label, {x + 30, y + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1, cv::LINE_AA);
  }
  return Encode(img);
}

}  // namespace pg::eval

namespace pg::eval {

std::vector<uint8_t> PlotLatent(const std::vector<std::array<double, 2>>& xy, const std::vector<std::string>& label) {
  const int W = 900, H = 700, plot = 640;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const auto& p : xy) x0 = std::min(x0, p[0]), x1 = std::max(x1, p[0]), y0 = std::min(y0, p[1]), y1 = std::max(y1, p[1]);
  const double sx = (x1 - x0) > 0 ? (plot - 40) / (x1 - x0) : 1, sy = (y1 - y0) > 0 ? (plot - 40) / (y1 - y0) : 1;
  auto P = [&](const std::array<double, 2>& p) {
    return cv::Point(30 + static_cast<int>((p[0] - x0) * sx), 40 + static_cast<int>((p[1] - y0) * sy));
  };
  std::vector<std::string> names;
  for (tasks::Task t : tasks::AllTasks()) names.push_back(tasks::Name(t));
  // Kelly's colours of maximum contrast (grey left out: it is the play windows'), as BGR; the
  // marker shape tells the task family apart as well: grasp and shelf (circle), door and drawer
  // (square), block pushes and turns (triangle), buttons (diamond).
  static const int kRgb[18] = {0xBE0032, 0xF38400, 0xF3C300, 0x0067A5, 0xA1CAF1, 0x008856, 0x8DB600, 0x875692, 0xE68FAC,
                               0xE25822, 0x2B3D26, 0x604E97, 0x882D17, 0xF99379, 0xB3446C, 0x654522, 0xDCD300, 0xC2B280};
  auto colour = [&](size_t k) {
    const int c = kRgb[k % 18];
    return cv::Scalar(c & 0xff, (c >> 8) & 0xff, (c >> 16) & 0xff);
  };
  auto family = [&](size_t k) {
    const std::string& n = names[k];
    if (n.rfind("grasp", 0) == 0 || n.find("shelf") != std::string::npos) return 0;
    if (n.find("sliding") != std::string::npos || n.find("drawer") != std::string::npos) return 1;
    if (n.rfind("push", 0) == 0) return 3;
    return 2;
  };
  auto marker = [&](const cv::Point& c, size_t k, int r) {
    const cv::Scalar col = colour(k);
    switch (family(k)) {
      case 0: cv::circle(img, c, r, col, cv::FILLED, cv::LINE_AA); break;
      case 1: cv::rectangle(img, c - cv::Point(r, r), c + cv::Point(r, r), col, cv::FILLED, cv::LINE_AA); break;
      case 2: {
        std::vector<cv::Point> t = {c + cv::Point(0, -r - 1), c + cv::Point(r + 1, r), c + cv::Point(-r - 1, r)};
        cv::fillConvexPoly(img, t, col, cv::LINE_AA);
        break;
      }
      default: {
        std::vector<cv::Point> d = {c + cv::Point(0, -r - 1), c + cv::Point(r + 1, 0), c + cv::Point(0, r + 1), c + cv::Point(-r - 1, 0)};
        cv::fillConvexPoly(img, d, col, cv::LINE_AA);
      }
    }
  };
  for (size_t i = 0; i < xy.size(); ++i)
    if (label[i] == "play") cv::circle(img, P(xy[i]), 2, {190, 190, 190}, cv::FILLED, cv::LINE_AA);
  for (size_t i = 0; i < xy.size(); ++i) {
    const auto it = std::find(names.begin(), names.end(), label[i]);
    if (it != names.end()) marker(P(xy[i]), static_cast<size_t>(it - names.begin()), 5);
  }
  cv::putText(img, "latent plans (t-SNE): play windows (grey), validation demos by task", {20, 24},
              cv::FONT_HERSHEY_SIMPLEX, 0.55, {0, 0, 0}, 1, cv::LINE_AA);
  for (size_t k = 0; k < names.size(); ++k) {
    const int y = 60 + static_cast<int>(k) * 30;
    marker({plot + 40, y}, k, 6);
    cv::putText(img, names[k], {plot + 55, y + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 0}, 1, cv::LINE_AA);
  }
  return Encode(img);
}

}  // namespace pg::eval

namespace pg::eval {

std::vector<uint8_t> PlotAblation(const std::map<std::string, std::vector<std::pair<double, double>>>& points,
                                  const std::map<std::string, double>& lines) {
  cv::Mat img(480, 780, CV_8UC3, cv::Scalar(255, 255, 255));
  std::vector<Series> series;
  double max_x = 0;
  for (const auto& [label, xy] : points) {
    Series s{label, xy};
    std::sort(s.xy.begin(), s.xy.end());
    for (const auto& p : s.xy) max_x = std::max(max_x, p.first);
    series.push_back(s);
  }
  if (max_x <= 0) max_x = 180;
  for (const auto& [label, v] : lines) series.push_back({label, {{0, v}, {max_x, v}}});
  Panel(img, {0, 0, 540, 480}, series, max_x, "success % (mean of 18 tasks) against minutes of play", 1.0, false);
  cv::putText(img, "minutes of play", {220, 474}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 0}, 1, cv::LINE_AA);
  Legend(img, series, 550, 60);
  return Encode(img);
}

}  // namespace pg::eval
