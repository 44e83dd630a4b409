// Coverage of the interaction space (the paper's appendix "Coverage Analysis of Interaction
// Space"): the 11 object dimensions of the observation are quantized into 10 bins each, and a
// dataset's coverage after T minutes of collection is the number of distinct 11-d cells its
// observations visited in its first T minutes (episodes in collection order).
//
// The dimensions and their ranges (values outside clamp into the edge bins):
//   block_x     obs column  8   [-0.55, 0.55] m   (the desk top and a little beyond)
//   block_y     obs column  9   [-0.45, 0.35] m
//   block_z     obs column 10   [ 0.35, 1.00] m   (the floor bin ... lifted high)
//   block_roll  obs column 11   [-pi, pi] rad
//   block_pitch obs column 12   [-pi, pi] rad
//   block_yaw   obs column 13   [-pi, pi] rad
//   door        obs column 14   [0, 1]   open amount
//   drawer      obs column 15   [0, 1]
//   button_red, button_green, button_blue   obs columns 16-18   [0, 1]   pressed amount
// Bins are half-open [lo + i w, lo + (i+1) w), w = (hi - lo) / 10, except that the top edge hi
// belongs to the last bin.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <unordered_set>
#include <vector>

namespace pg::dataset {
class DatasetReader;
}

namespace pg::dataset {

constexpr int kCoverageDims = 11;
constexpr int kCoverageBins = 10;

struct CoverageDim {
  const char* name;
  int column;  // in the 19-d observation
  double lo, hi;
};
// The 11 dimensions above, in cell-digit order.
const std::array<CoverageDim, kCoverageDims>& CoverageDims();

// Bin of `v` in [lo, hi] split into `bins` (clamped to [0, bins - 1]; NaN goes to bin 0).
int CoverageBin(double v, double lo, double hi, int bins = kCoverageBins);

// The cell of a 19-d observation: the 11 bins as the digits of a base-10 number (dimension 0 is
// the most significant digit).
uint64_t CoverageCell(const double* obs19);
// The 11 bins of a cell.
std::array<int, kCoverageDims> CoverageDigits(uint64_t cell);

// Distinct cells seen so far.
class CoverageCounter {
 public:
  // Returns true if the cell is new.
  bool Add(const double* obs19) { return cells_.insert(CoverageCell(obs19)).second; }
  int64_t cells() const { return static_cast<int64_t>(cells_.size()); }

 private:
  std::unordered_set<uint64_t> cells_;
};

struct CoveragePoint {
  double minutes = 0;  // collection time
  int64_t cells = 0;   // distinct cells visited within it
};

struct CoverageCurve {
  std::string label;  // dataset file name
  std::string path;
  std::string kind;   // expert | play | random
  double minutes = 0;  // collection time walked (all of it, or the --minutes limit)
  int64_t samples = 0;
  int64_t cells = 0;
  std::vector<CoveragePoint> points;  // (0, 0), then every `every_s` seconds, then the end
};

// Walks the episodes of a dataset in collection order. Sample t of an episode (its observation
// before action t) takes 1 / control_hz of collection time; the observation after the episode's
// last action is counted with its last sample. Stops after `max_minutes` of collection time.
CoverageCurve ComputeCoverage(const dataset::DatasetReader& reader, double every_s = 30,
                              double max_minutes = std::numeric_limits<double>::infinity());

// Cells of `curve` at `minutes` (the last point at or before it).
int64_t CellsAt(const CoverageCurve& curve, double minutes);

// A PNG (OpenCV drawing): cells against minutes, one coloured line per curve, axes, ticks,
// labels, a legend. Byte-reproducible for equal inputs.
std::vector<uint8_t> PlotCoveragePng(const std::vector<CoverageCurve>& curves, int width = 960, int height = 600);

}  // namespace pg::dataset
