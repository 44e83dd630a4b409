// tasks/coverage: quantization, distinct-cell counting, curves over datasets, the plot, pg-coverage.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <iterator>
#include <set>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "dataset/dataset.h"
#include "core/error.h"
#include "synthetic.h"
#include "dataset/coverage.h"
#include "test_util.h"

using namespace pg;
using dataset::CoverageBin;
namespace fs = std::filesystem;

namespace {

// An observation with every object dimension in the middle of bin 0 of its range.
std::array<double, 19> Obs() {
  std::array<double, 19> o{};
  for (int i = 0; i < 19; ++i) o[i] = 0.123 * i;  // robot columns: irrelevant
  for (const auto& d : dataset::CoverageDims()) o[d.column] = d.lo + 0.05 * (d.hi - d.lo);
  return o;
}

}  // namespace

TEST_CASE("coverage bins: edges, interior, clamping", "[dataset][coverage]") {
  CHECK(CoverageBin(0.0, 0, 1) == 0);
  CHECK(CoverageBin(0.0999, 0, 1) == 0);
  CHECK(CoverageBin(0.1, 0, 1) == 1);
  CHECK(CoverageBin(0.5, 0, 1) == 5);
  CHECK(CoverageBin(0.95, 0, 1) == 9);
  CHECK(CoverageBin(1.0, 0, 1) == 9);  // the top edge belongs to the last bin
  CHECK(CoverageBin(-0.2, 0, 1) == 0);
  CHECK(CoverageBin(7.0, 0, 1) == 9);
  CHECK(CoverageBin(-INFINITY, 0, 1) == 0);
  CHECK(CoverageBin(INFINITY, 0, 1) == 9);
  CHECK(CoverageBin(std::nan(""), 0, 1) == 0);
  // Block x over [-0.55, 0.55]: 0.11 m per bin.
  CHECK(CoverageBin(-0.55, -0.55, 0.55) == 0);
  CHECK(CoverageBin(-0.001, -0.55, 0.55) == 4);
  CHECK(CoverageBin(0.001, -0.55, 0.55) == 5);
  CHECK(CoverageBin(0.549, -0.55, 0.55) == 9);
  CHECK(CoverageBin(3.0, -0.55, 0.55) == 9);
  // Angles over [-pi, pi].
  CHECK(CoverageBin(-M_PI, -M_PI, M_PI) == 0);
  CHECK(CoverageBin(M_PI, -M_PI, M_PI) == 9);
  CHECK(CoverageBin(0.0, -M_PI, M_PI) == 5);
}

TEST_CASE("coverage dimensions are the 11 object columns with the documented ranges", "[dataset][coverage]") {
  const auto& d = dataset::CoverageDims();
  std::vector<int> cols;
  for (const auto& x : d) cols.push_back(x.column);
  CHECK(cols == std::vector<int>{8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18});
  CHECK(d[0].lo == -0.55);
  CHECK(d[0].hi == 0.55);
  CHECK(d[1].lo == -0.45);
  CHECK(d[1].hi == 0.35);
  CHECK(d[2].lo == 0.35);
  CHECK(d[2].hi == 1.0);
  for (int i = 3; i < 6; ++i) CHECK((d[i].lo == -M_PI && d[i].hi == M_PI));
  for (int i = 6; i < 11; ++i) CHECK((d[i].lo == 0.0 && d[i].hi == 1.0));
}

TEST_CASE("coverage cells: digits, and counting distinct cells", "[dataset][coverage]") {
  auto o = Obs();
  CHECK(dataset::CoverageCell(o.data()) == 0);
  o[8] = 0.549;    // block_x -> bin 9, the most significant digit
  o[18] = 0.35;    // button_blue -> bin 3, the least significant
  o[14] = 0.75;    // door -> bin 7
  const uint64_t cell = dataset::CoverageCell(o.data());
  CHECK(cell == 90000070003ull);
  const auto digits = dataset::CoverageDigits(cell);
  CHECK(digits == std::array<int, 11>{9, 0, 0, 0, 0, 0, 7, 0, 0, 0, 3});
  CHECK(dataset::CoverageCell(Obs().data()) != cell);
  // The largest cell fits: all nines.
  auto top = Obs();
  for (const auto& d : dataset::CoverageDims()) top[d.column] = d.hi;
  CHECK(dataset::CoverageCell(top.data()) == 99999999999ull);

  dataset::CoverageCounter c;
  auto a = Obs();
  CHECK(c.Add(a.data()));
  CHECK_FALSE(c.Add(a.data()));
  a[0] = 5;  // the end effector does not count
  a[6] = -1;
  CHECK_FALSE(c.Add(a.data()));
  a[15] = 0.09;  // drawer still in bin 0
  CHECK_FALSE(c.Add(a.data()));
  a[15] = 0.15;  // drawer -> bin 1
  CHECK(c.Add(a.data()));
  a[10] = 5.0;  // block far above the range: clamps into bin 9 ...
  CHECK(c.Add(a.data()));
  auto b = a;
  b[10] = 0.999;  // ... the same cell as just below the top edge
  CHECK_FALSE(c.Add(b.data()));
  b[10] = -3;  // below the range: bin 0, seen already
  CHECK_FALSE(c.Add(b.data()));
  a[13] = 100;  // yaw far out: bin 9
  CHECK(c.Add(a.data()));
  a[13] = M_PI;
  CHECK_FALSE(c.Add(a.data()));
  CHECK(c.cells() == 4);
}

TEST_CASE("coverage curves over a dataset, in collection order and truncated", "[dataset][coverage]") {
  test::TempDir dir;
  // Two episodes at 30 Hz: demo_0 of 60 s, demo_1 of 45 s. The door walks through its bins:
  // demo_0 visits a new cell every 10 s of samples (6 cells); demo_1 revisits door bins 0 and 1,
  // then moves the block (door bins 1 and 0 again: 2 new cells); its last next_obs adds one more.
  std::vector<dataset::Episode> eps{test::SyntheticEpisode("demo_0", 1800, 1), test::SyntheticEpisode("demo_1", 1350, 2)};
  for (auto& e : eps)
    for (int64_t t = 0; t < e.num_samples; ++t) {
      const auto o = Obs();
      std::copy(o.begin(), o.end(), e.obs_state.begin() + t * 19);
      std::copy(o.begin(), o.end(), e.next_obs_state.begin() + t * 19);
    }
  for (int64_t t = 0; t < 1800; ++t) eps[0].obs_state[t * 19 + 14] = 0.1 * (t / 300) + 0.05;
  for (int64_t t = 0; t < 1350; ++t) eps[1].obs_state[t * 19 + 14] = 0.1 * ((t / 300) % 2) + 0.05;
  for (int64_t t = 900; t < 1350; ++t) eps[1].obs_state[t * 19 + 8] = 0.5;
  eps[1].next_obs_state[1349 * 19 + 15] = 0.99;
  const std::string path = (dir.path / "cov.h5").string();
  // Written in reverse: collection order is by name.
  dataset::WriteDataset(path, test::SyntheticInfo("play"), {eps[1], eps[0]}, {});
  const dataset::DatasetReader reader(path);

  const dataset::CoverageCurve c = dataset::ComputeCoverage(reader, 30);
  CHECK(c.kind == "play");
  CHECK(c.label == "cov.h5");
  CHECK(c.samples == 3150);
  CHECK(c.minutes == Approx(1.75));
  CHECK(c.cells == 9);
  // Points: 0, 0.5, 1.0, 1.5 min, then the end at 1.75.
  REQUIRE(c.points.size() == 5);
  CHECK(c.points[0].cells == 0);
  CHECK(c.points[1].minutes == Approx(0.5));
  CHECK(c.points[1].cells == 3);  // 900 samples: door bins 0, 1, 2
  CHECK(c.points[2].cells == 6);  // all of demo_0
  CHECK(c.points[3].cells == 6);  // demo_1's first 900 samples revisit door bins 0 and 1
  CHECK(c.points[4].minutes == Approx(1.75));
  CHECK(c.points[4].cells == 9);
  CHECK(dataset::CellsAt(c, 1.2) == 6);

  const dataset::CoverageCurve t = dataset::ComputeCoverage(reader, 30, 0.75);
  CHECK(t.samples == 1350);
  CHECK(t.cells == 5);
  CHECK(t.points.back().minutes == Approx(0.75));

  // The plot: a PNG of the requested size with each curve's colour in it, byte-reproducible.
  dataset::CoverageCurve other = t;
  other.label = "other.h5";
  const std::vector<uint8_t> png = dataset::PlotCoveragePng({c, other});
  CHECK(png == dataset::PlotCoveragePng({c, other}));
  const cv::Mat img = cv::imdecode(png, cv::IMREAD_COLOR);
  REQUIRE(!img.empty());
  CHECK(img.cols == 960);
  CHECK(img.rows == 600);
  int blue = 0, orange = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      blue += p == cv::Vec3b(180, 119, 31);
      orange += p == cv::Vec3b(14, 127, 255);
    }
  CHECK(blue > 100);
  CHECK(orange > 100);
}

TEST_CASE("pg-coverage writes a CSV, a plot and a summary", "[dataset][coverage][app]") {
  test::TempDir dir;
  const std::string a = (dir.path / "play.h5").string(), b = (dir.path / "rand.h5").string();
  dataset::WriteDataset(a, test::SyntheticInfo("play"), {test::SyntheticEpisode("demo_0", 3600, 1)}, {});
  dataset::WriteDataset(b, test::SyntheticInfo("random"),
                         {test::SyntheticEpisode("demo_0", 1000, 2), test::SyntheticEpisode("demo_1", 800, 3)}, {});
  const std::string out = (dir.path / "out").string();
  const std::string exe = PG_COVERAGE_EXE;
  const test::ProcessResult r = test::Run(exe + " " + a + " " + b + " --out " + out);
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find("play.h5") != std::string::npos);
  CHECK(r.out.find("T = 1.00 min") != std::string::npos);
  std::ifstream csv(out + "/coverage.csv");
  std::string line;
  std::getline(csv, line);
  CHECK(line == "dataset,kind,minutes,cells");
  int rows = 0;
  std::set<std::string> kinds;
  while (std::getline(csv, line)) {
    ++rows;
    kinds.insert(line.substr(line.find(',') + 1, line.find(',', line.find(',') + 1) - line.find(',') - 1));
  }
  CHECK(rows == (1 + 4) + (1 + 2));  // 0 and every 30 s: 2 min of play, 1 min of random
  CHECK(kinds == std::set<std::string>{"play", "random"});
  CHECK(fs::file_size(out + "/coverage.png") > 5000);

  const test::ProcessResult m = test::Run(exe + " " + a + " --out " + out + " --minutes 0.5");
  CHECK(m.exit_code == 0);
  std::ifstream csv2(out + "/coverage.csv");
  int rows2 = 0;
  while (std::getline(csv2, line)) ++rows2;
  CHECK(rows2 == 1 + 2);

  const std::string bad = (dir.path / "bad.h5").string();
  std::ofstream(bad) << "nope";
  const test::ProcessResult e = test::Run(exe + " " + bad + " --out " + out);
  CHECK(e.exit_code == 2);
  CHECK(std::count(e.err.begin(), e.err.end(), '\n') == 1);
  CHECK(e.err.find("not a readable HDF5 file") != std::string::npos);
}
