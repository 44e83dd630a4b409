#include "render/video.h"

#include <fcntl.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <system_error>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "core/error.h"
#include "core/files.h"

namespace fs = std::filesystem;

namespace pg::render {
namespace {

// A temporary name next to `path` that keeps its extension (OpenCV picks the container from it).
std::string TempWithExt(const std::string& path) { return pg::TempNameFor(path, fs::path(path).extension().string()); }

// " (No space left on device)" when the file system of `path` is full: OpenCV's FFMPEG writer
// reports no write errors, so a full disk shows only as an incomplete file.
std::string DiskFull(const std::string& path) {
  struct statvfs v;
  const fs::path dir = fs::path(path).parent_path().empty() ? fs::path(".") : fs::path(path).parent_path();
  if (::statvfs(dir.c_str(), &v) == 0 && v.f_bavail * v.f_frsize < (1u << 16)) return ": No space left on device";
  return "";
}

// Whether `path` is a complete MP4: top-level boxes that exactly cover the file, a 'moov' box (the
// index, written last) among them. A writer stopped by a full disk leaves no moov.
std::string Mp4Problem(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return "cannot read it back";
  f.seekg(0, std::ios::end);
  const uint64_t size = static_cast<uint64_t>(f.tellg());
  uint64_t pos = 0;
  bool moov = false;
  while (pos < size) {
    unsigned char h[16];
    f.seekg(static_cast<std::streamoff>(pos));
    if (!f.read(reinterpret_cast<char*>(h), 8)) return "truncated box header";
    uint64_t len = (uint64_t(h[0]) << 24) | (uint64_t(h[1]) << 16) | (uint64_t(h[2]) << 8) | h[3];
    if (len == 1) {
      if (!f.read(reinterpret_cast<char*>(h + 8), 8)) return "truncated box header";
      len = 0;
      for (int i = 8; i < 16; ++i) len = (len << 8) | h[i];
    } else if (len == 0) {
      len = size - pos;
    }
    if (len < 8 || len > size - pos) return "truncated";
    if (std::memcmp(h + 4, "moov", 4) == 0) moov = true;
    pos += len;
  }
  if (size == 0) return "empty";
  return moov ? "" : "no 'moov' index";
}

void SyncFile(const std::string& path, const std::string& where) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0 || ::fsync(fd) != 0) {
    const std::string why = std::strerror(errno);
    if (fd >= 0) ::close(fd);
    std::error_code ec;
    fs::remove(path, ec);
    Fail(where, "write failed: " + why);
  }
  ::close(fd);
}

void RenameInto(const std::string& from, const std::string& to) {
  std::error_code ec;
  fs::rename(from, to, ec);
  if (ec) {
    fs::remove(from, ec);
    Fail(to, "cannot rename the finished file into place: " + ec.message());
  }
}

void EnsureParent(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  if (parent.empty()) return;
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) Fail(path, "cannot create directory " + parent.string() + ": " + ec.message());
}

// BGR copy of an RGB image (OpenCV's channel order), optionally padded to pad_w x pad_h.
cv::Mat ToBgr(const Image& img, int pad_w = 0, int pad_h = 0) {
  cv::Mat rgb(img.height, img.width, CV_8UC3, const_cast<uint8_t*>(img.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  if (pad_w > img.width || pad_h > img.height) {
    cv::copyMakeBorder(bgr, bgr, 0, std::max(0, pad_h - img.height), 0, std::max(0, pad_w - img.width),
                       cv::BORDER_CONSTANT, cv::Scalar(kBackground[2], kBackground[1], kBackground[0]));
  }
  return bgr;
}

void WriteBytes(const std::string& path, const std::vector<uchar>& bytes) {
  pg::WriteFileAtomic(path, std::string(bytes.begin(), bytes.end()));  // every write, fsync, close checked
}

void CheckImage(const Image& img, const std::string& where) {
  if (img.width <= 0 || img.height <= 0 || img.rgb.size() != static_cast<size_t>(img.width) * img.height * 3)
    Fail(where, "malformed image (" + std::to_string(img.width) + "x" + std::to_string(img.height) + ", " +
                    std::to_string(img.rgb.size()) + " bytes)");
}

}  // namespace

void WritePng(const std::string& path, const Image& img) {
  CheckImage(img, path);
  EnsureParent(path);
  std::vector<uchar> png;
  if (!cv::imencode(".png", ToBgr(img), png)) Fail(path, "PNG encoding failed");
  WriteBytes(path, png);
}

Image ReadPng(const std::string& path) {
  const cv::Mat bgr = cv::imread(path, cv::IMREAD_COLOR);
  if (bgr.empty()) Fail(path, "cannot read as an image");
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  Image img;
  img.width = rgb.cols;
  img.height = rgb.rows;
  img.rgb.resize(static_cast<size_t>(img.width) * img.height * 3);
  for (int r = 0; r < img.height; ++r) std::memcpy(img.at(r, 0), rgb.ptr(r), static_cast<size_t>(img.width) * 3);
  return img;
}

VideoWriter::VideoWriter(const std::string& path, int width, int height, double fps)
    : path_(path), tmp_path_(TempWithExt(path)), width_(width), height_(height) {
  // OpenCV's own thread pool (colour conversion and encoding) off: our videos are written by the
  // rollout workers, one per core, and OpenCV's pool on top of them cost 36% more CPU on 2 cores
  // (pg-eval --video: 1.36x from 1 to 2 threads in the video phase, 1.76x without the pool). The
  // bytes are the same either way.
  static std::once_flag serial_opencv;
  std::call_once(serial_opencv, [] { cv::setNumThreads(1); });
  if (width <= 0 || height <= 0) Fail(path, "video size must be positive");
  if (!(fps > 0)) Fail(path, "video frame rate must be positive");
  EnsureParent(path);
  pg::RemoveStaleTemps(path);
  writer_ = std::make_unique<cv::VideoWriter>();
  const int pad_w = width + (width & 1), pad_h = height + (height & 1);
  if (!writer_->open(tmp_path_, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps,
                     cv::Size(pad_w, pad_h), true))
    Fail(path, "cannot open an mp4v video for writing (OpenCV FFMPEG backend; the name should end in .mp4)");
}

VideoWriter::~VideoWriter() {
  if (!writer_) return;
  writer_->release();
  std::error_code ec;
  fs::remove(tmp_path_, ec);
}

void VideoWriter::Write(const Image& img) {
  if (!writer_) Fail(path_, "video already closed");
  CheckImage(img, path_);
  if (img.width != width_ || img.height != height_)
    Fail(path_, "frame is " + std::to_string(img.width) + "x" + std::to_string(img.height) + ", the video is " +
                    std::to_string(width_) + "x" + std::to_string(height_));
  writer_->write(ToBgr(img, width_ + (width_ & 1), height_ + (height_ & 1)));
  ++frames_;
}

void VideoWriter::Close() {
  if (!writer_) return;
  writer_->release();
  writer_.reset();
  const std::string problem = Mp4Problem(tmp_path_);
  if (!problem.empty()) {
    const std::string full = DiskFull(tmp_path_);
    std::error_code ec;
    fs::remove(tmp_path_, ec);
    Fail(path_, "write failed: the finished MP4 is incomplete (" + problem + ")" + full);
  }
  SyncFile(tmp_path_, path_);
  RenameInto(tmp_path_, path_);
}

namespace {

bool IsFrameName(const fs::path& p) {
  const std::string n = p.filename().string();
  return n.size() == FrameDirWriter::FrameName(0).size() && n.rfind("frame_", 0) == 0 && p.extension() == ".png";
}

}  // namespace

FrameDirWriter::FrameDirWriter(const std::string& dir) : dir_(dir), stage_(pg::TempNameFor(dir)) {
  std::error_code ec;
  // The frames go to a staging directory next to DIR and replace DIR's frames in Close(): a run
  // that fails or is killed leaves DIR as it was (the next run removes the dead run's staging).
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) Fail(dir, "exists and is not a directory");
    for (const auto& e : fs::directory_iterator(dir, ec))
      if (!IsFrameName(e.path()))
        Fail(dir, "holds '" + Cite(e.path().filename().string()) +
                      "', not a frame: give a new or empty directory (its frames are replaced as a whole)");
  }
  const fs::path parent = fs::path(dir).parent_path();
  if (!parent.empty()) fs::create_directories(parent, ec);
  pg::RemoveStaleTemps(dir);
  fs::remove_all(stage_, ec);
  fs::create_directories(stage_, ec);
  if (ec || !fs::is_directory(stage_)) Fail(dir, "cannot create the frame directory" + (ec ? ": " + ec.message() : ""));
}

FrameDirWriter::~FrameDirWriter() {
  if (closed_) return;
  std::error_code ec;
  fs::remove_all(stage_, ec);
}

void FrameDirWriter::Close() {
  if (closed_) return;
  std::error_code ec;
  SyncFile(stage_, dir_);
  // DIR (frames of an earlier run only, checked when opened) is moved aside, the new frames take
  // its name in one rename, and the old ones are deleted.
  const std::string old = pg::TempNameFor(dir_, ".old");
  if (fs::exists(dir_, ec)) {
    fs::rename(dir_, old, ec);
    if (ec) Fail(dir_, "cannot replace the frame directory: " + ec.message());
  }
  fs::rename(stage_, dir_, ec);
  if (ec) {
    std::error_code ec2;
    fs::rename(old, dir_, ec2);
    Fail(dir_, "cannot move the frames into place: " + ec.message());
  }
  closed_ = true;
  fs::remove_all(old, ec);
}

std::string FrameDirWriter::FrameName(int index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "frame_%06d.png", index);
  return buf;
}

void FrameDirWriter::Write(const Image& img) {
  if (closed_) Fail(dir_, "frame directory already closed");
  WritePng((fs::path(stage_) / FrameName(frames_)).string(), img);
  ++frames_;
}

Recorder::Recorder(std::shared_ptr<const scene::Model> model, int size, const std::string& video_path,
                   const std::string& frames_dir)
    : renderer_(model, size, size), camera_(CameraSpec::FromModel(*model)) {
  if (!video_path.empty()) video_ = std::make_unique<VideoWriter>(video_path, size, size, model->control_hz);
  if (!frames_dir.empty()) dir_ = std::make_unique<FrameDirWriter>(frames_dir);
}

Recorder::~Recorder() = default;

void Recorder::Add(const physics::State& state) {
  renderer_.RenderInto(state, camera_, &image_);
  if (video_) video_->Write(image_);
  if (dir_) dir_->Write(image_);
  ++frames_;
}

void Recorder::Close() {
  // Both outputs complete, or neither appears: the frames move into place once the video is done.
  if (video_) video_->Close();
  if (dir_) dir_->Close();
}

}  // namespace pg::render
