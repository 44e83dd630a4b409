// Episode datasets in HDF5, in robomimic's layout (robomimic docs/datasets/overview.md), plus the
// keyframe states that make every episode exactly replayable.
//
// This library knows nothing of Bullet, torch or the robot: observations, actions and physics
// states are plain numbers and bytes here. rollout/record.h fills Episodes from a simulation.
//
// File layout (N = num_samples of an episode, K = its number of keyframes):
//   /data                      attrs: total (i64, sum of num_samples), env_args (JSON str), kind
//                              (str: expert|play|random), seed (u64), control_hz, physics_hz (f64),
//                              model_hash (str, 16 hex digits), git (str), config (JSON str),
//                              obs_names (19 str), action_names (8 str)
//   /data/<episode>            attrs: num_samples (i64), seed (u64), task (str; expert files only)
//     actions                  N x 8  f64   the commanded action of step t, as given (not clipped)
//     labels (optional)        N x 8  f64   corrective play only: the operator's unperturbed target
//                                           of step t, where `actions` holds the perturbed one it
//                                           executed (the learner trains on labels when present)
//     obs/state                N x 19 f64   observation before action t (robot/control.h order)
//     obs/ee_pos, obs/ee_rpy   N x 3  f64   columns 0-2, 3-5 of obs/state
//     obs/gripper              N x 2  f64   columns 6-7
//     obs/block_pos, block_rpy N x 3  f64   columns 8-10, 11-13
//     obs/door, obs/drawer     N x 1  f64   columns 14, 15
//     obs/buttons              N x 3  f64   columns 16-18
//     obs/lights               N x 3  u8    red, green, blue lamp on (1) / off (0) before action t
//     obs/rgb (optional)       N x H x W x 3 u8  camera image before action t (HWC, row 0 = top),
//                                           one image per chunk (pg-render, pg-collect --obs rgb)
//     next_obs/state           N x 19 f64   observation after action t
//     rewards                  N      f64
//     dones                    N      u8    1 at the last step
//     states/keyframe_steps    K      i64   control steps whose state is stored: strictly
//                                           increasing, the first is 0, each <= N (N = the state
//                                           after the last action)
//     states/bytes             total  u8    the K serialized physics::States, concatenated
//     states/offsets           K+1    i64   state k is bytes[offsets[k], offsets[k+1])
//   /mask/<split>              vlen UTF-8 str[]  episode names of a split (train, val, test; only
//                                                the splits given)
// robomimic users read the low-dimensional observation under the key "state" (obs and next_obs).
// The first 512 bytes (an HDF5 user block) hold the seal: see Seal() below.
// Every dataset is chunked, shuffled and deflate-compressed; object times are not recorded, so the
// same inputs give byte-identical files. Strings are variable-length UTF-8 (h5py reads str). The
// file format is HDF5 1.10's (readers need HDF5 >= 1.10).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace pg::dataset {

constexpr int kActionCols = 8;
constexpr int kObsCols = 19;
constexpr int kLightCols = 3;

struct Episode {
  std::string name;  // "demo_0", "demo_1", ...
  int64_t num_samples = 0;
  std::vector<double> actions;         // N x 8, row-major
  std::vector<double> labels;          // empty, or N x 8: the intended actions (corrective play)
  std::vector<double> obs_state;       // N x 19: observation before action t
  std::vector<double> next_obs_state;  // N x 19: observation after action t
  std::vector<uint8_t> lights;         // N x 3: lamp on/off before action t
  std::vector<double> rewards;         // N
  std::vector<uint8_t> dones;          // N
  std::vector<int64_t> keyframe_steps;                // K, strictly increasing, first 0, each <= N
  std::vector<std::vector<uint8_t>> keyframe_states;  // K serialized physics::State
  std::string task;  // empty for play/random
  uint64_t seed = 0;
  // Optional camera images, stored as obs/rgb: N x H x W x 3 bytes, image t shows the scene BEFORE
  // action t (like obs_state), HWC, row 0 = top. Absent when rgb_height == rgb_width == 0 and rgb
  // is empty; otherwise both sizes must be >= 1 and rgb must hold N * H * W * 3 bytes.
  std::vector<uint8_t> rgb;
  int rgb_height = 0, rgb_width = 0;
  bool has_rgb() const { return rgb_height > 0 || rgb_width > 0 || !rgb.empty(); }
};

struct DatasetInfo {
  std::string kind;         // expert | play | random
  std::string env_json;     // JSON describing the environment (attr env_args)
  std::string config_json;  // fully resolved collection config (attr config)
  double control_hz = 0, physics_hz = 0;
  uint64_t model_hash = 0;
  uint64_t seed = 0;
  std::string git;
  std::vector<std::string> obs_names;     // 19
  std::vector<std::string> action_names;  // 8
};

// Split name -> episode names.
using Masks = std::map<std::string, std::vector<std::string>>;

struct Dataset {
  std::string path;
  DatasetInfo info;
  std::vector<Episode> episodes;  // in collection order (natural order of the names)
  Masks masks;
  int64_t total = 0;  // sum of num_samples
  // nullptr if absent.
  const Episode* Find(const std::string& name) const;
};

// Throws pg::Error("<where>: <what is wrong>") unless `e` is self-consistent (sizes, finite
// numbers, 0/1 flags, keyframe steps and states). `kind` = "expert" also requires a task.
void ValidateEpisode(const Episode& e, const std::string& where, const std::string& kind = "");
// The same for the dataset-wide fields.
void ValidateInfo(const DatasetInfo& info, const std::string& where);

// Writes episodes one at a time to TempNameFor(path) (core/files.h: path + ".tmp.<pid>") and
// renames it to `path` in Finish(): a process killed before that leaves nothing under `path`, and
// the next writer of `path` removes such leftovers of dead processes. Throws pg::Error naming the
// path and the episode on invalid input or an I/O failure (e.g. "No space left on device"); after
// an I/O failure the temporary is removed at once and the writer is unusable (HDF5 is never asked
// to close a file twice). The destructor removes an unfinished temporary.
class DatasetWriter {
 public:
  DatasetWriter(const std::string& path, const DatasetInfo& info);
  ~DatasetWriter();
  DatasetWriter(const DatasetWriter&) = delete;
  DatasetWriter& operator=(const DatasetWriter&) = delete;

  void Add(const Episode& episode);
  // Writes the masks (every name must have been added) and the totals, closes, syncs, renames.
  void Finish(const Masks& masks);

  const std::string& temp_path() const { return tmp_; }
  int64_t total() const { return total_; }

 private:
  struct Impl;
  std::string path_, tmp_;
  std::string kind_;
  std::unique_ptr<Impl> impl_;
  std::vector<std::string> names_;
  int64_t total_ = 0;
};

// A sealed file starts with a 512-byte HDF5 user block holding a hash of the rest, which the
// reader checks before HDF5 parses anything (HDF5 can crash on damaged bytes). The writer seals
// its files; Seal() re-seals one edited on purpose with other tools (e.g. masks added by h5py).
void Seal(const std::string& file, const std::string& where);

// All at once.
void WriteDataset(const std::string& path, const DatasetInfo& info, const std::vector<Episode>& episodes,
                  const Masks& masks);

// Opens a file, reads and validates the dataset attributes, the episode list and the masks;
// episodes are read (and validated) on demand. Every error is a one-line pg::Error
// "<file>: <HDF5 object>: <what is wrong>". This is the one reader of every app.
//
// HDF5 parses nothing before the seal (see Seal()) shows the file to be complete and unchanged:
// HDF5 1.10 crashes or loops forever on some damaged bytes. Unsealed files (other programs',
// or edited and not re-sealed) are refused; ImportForeign() is the explicit path for them. Inside
// a sealed file, external links, soft links, external raw-data files and virtual datasets are
// refused (they would read bytes the seal does not cover). HDF5's own error printing is off.
class DatasetReader {
 public:
  explicit DatasetReader(const std::string& path);
  ~DatasetReader();
  DatasetReader(const DatasetReader&) = delete;
  DatasetReader& operator=(const DatasetReader&) = delete;

  const std::string& path() const { return path_; }
  const DatasetInfo& info() const { return info_; }
  const std::vector<std::string>& episode_names() const { return names_; }  // collection order
  const Masks& masks() const { return masks_; }
  int64_t total() const { return total_; }
  bool Has(const std::string& name) const;

  // Throws pg::Error "<file>: /data/<name>: no such episode" if absent. Reads obs/rgb too when
  // the episode has it.
  Episode Read(const std::string& name) const;
  // num_samples of an episode without reading its data.
  int64_t NumSamples(const std::string& name) const;
  // Only obs/state and next_obs/state (and num_samples) are returned, for analyses such as
  // coverage; the episode is read and validated exactly as by Read() (a file every app accepts
  // or refuses alike), except that obs/rgb is checked but not read.
  Episode ReadObservations(const std::string& name) const;
  // Whether the episode has obs/rgb, with its image size, without reading the images. Throws
  // pg::Error "<file>: /data/<name>/obs/rgb: <what>" if it is not a uint8 N x H x W x 3 array
  // (N = num_samples, H, W >= 1).
  bool HasRgb(const std::string& name, int* height = nullptr, int* width = nullptr) const;
  // Images [first, first + count) of obs/rgb (count * H * W * 3 bytes, HWC): random access for
  // training without reading a whole episode. Throws pg::Error if absent or out of range.
  std::vector<uint8_t> ReadRgb(const std::string& name, int64_t first, int64_t count) const;

 private:
  friend void ImportForeign(const std::string&, const std::string&, double);
  DatasetReader(const std::string& path, bool unsealed_ok);  // ImportForeign's child only
  Episode Read(const std::string& name, bool images) const;
  struct Impl;
  std::string path_;
  std::unique_ptr<Impl> impl_;
  DatasetInfo info_;
  std::vector<std::string> names_;
  std::map<std::string, int64_t> num_samples_;
  Masks masks_;
  int64_t total_ = 0;
};

// The explicit path for an unsealed dataset (written by h5py or another program): a child process
// opens `in` with HDF5, reads and validates all of it as DatasetReader does, and writes a sealed
// copy to `out` (atomically). A crash inside HDF5 (SIGSEGV on damaged bytes) or a hang (killed
// after `timeout_s`) ends only the child; the caller gets a one-line pg::Error naming `in`.
// Call it before starting threads (it forks).
void ImportForeign(const std::string& in, const std::string& out, double timeout_s = 300);

// Reads and validates everything (3 hours of play at 30 Hz is ~130 MB in memory; obs/rgb, when
// present, is read too: 49 KB per step at 128 x 128).
Dataset ReadDataset(const std::string& path);

// Episode names in natural order ("demo_2" before "demo_10").
bool NaturalLess(const std::string& a, const std::string& b);

}  // namespace pg::dataset
