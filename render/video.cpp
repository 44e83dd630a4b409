#include "render/video.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "core/error.h"

namespace fs = std::filesystem;

namespace pg::render {
namespace {

// A temporary name next to `path` that keeps its extension (OpenCV picks the container from it).
std::string TempNameFor(const std::string& path) {
  const fs::path p(path);
  const std::string name = "." + p.filename().string() + "." + std::to_string(getpid()) + ".tmp" +
                           p.extension().string();
  return (p.parent_path() / name).string();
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
  const std::string tmp = TempNameFor(path);
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) Fail(path, "cannot open for writing");
    f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    f.close();
    if (!f) {
      std::error_code ec;
      fs::remove(tmp, ec);
      Fail(path, "write failed");
    }
  }
  RenameInto(tmp, path);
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
    : path_(path), tmp_path_(TempNameFor(path)), width_(width), height_(height) {
  if (width <= 0 || height <= 0) Fail(path, "video size must be positive");
  if (!(fps > 0)) Fail(path, "video frame rate must be positive");
  EnsureParent(path);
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
  RenameInto(tmp_path_, path_);
}

FrameDirWriter::FrameDirWriter(const std::string& dir) : dir_(dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) Fail(dir, "cannot create the frame directory" + (ec ? ": " + ec.message() : ""));
  // Stale frames of an earlier, longer run would otherwise be mistaken for part of this one.
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (e.is_regular_file() && n.size() == FrameName(0).size() && n.rfind("frame_", 0) == 0 &&
        e.path().extension() == ".png")
      fs::remove(e.path(), ec);
  }
}

std::string FrameDirWriter::FrameName(int index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "frame_%06d.png", index);
  return buf;
}

void FrameDirWriter::Write(const Image& img) {
  WritePng((fs::path(dir_) / FrameName(frames_)).string(), img);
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
  if (video_) video_->Close();
}

}  // namespace pg::render
