// Writing rendered images: PNG files, PNG frame directories and MP4 videos (OpenCV), and a
// Recorder that renders states straight into either.
//
// Files appear atomically: each is written under a temporary name in the same directory and
// renamed into place when complete, so a reader never sees a half-written PNG or MP4. A video
// whose writer is destroyed without Close() (an exception, an early return) is discarded. OpenCV
// reports no write errors, so Close() checks the finished MP4 (its boxes cover the file and the
// 'moov' index is there) before the rename: a full disk gives an error, never a truncated video.
#pragma once

#include <memory>
#include <string>

#include "physics/state.h"
#include "render/renderer.h"

namespace cv {
class VideoWriter;
}

namespace pg::render {

// Writes `img` as an 8-bit RGB PNG (atomic). Throws pg::Error naming the file on failure.
void WritePng(const std::string& path, const Image& img);
// Reads an 8-bit PNG as RGB. Throws pg::Error naming the file on failure.
Image ReadPng(const std::string& path);

// An MP4 video ('mp4v' codec, FFMPEG backend) of fixed size and frame rate.
class VideoWriter {
 public:
  // Throws pg::Error if the file cannot be opened for writing. Odd sizes are padded by one
  // row/column of background (MPEG-4 needs even dimensions).
  VideoWriter(const std::string& path, int width, int height, double fps);
  ~VideoWriter();  // without Close(): the partial file is deleted
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  void Write(const Image& img);  // throws pg::Error if the size differs
  void Close();                  // finishes the file and renames it into place
  int frames() const { return frames_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_, tmp_path_;
  int width_, height_;
  int frames_ = 0;
  std::unique_ptr<cv::VideoWriter> writer_;
};

// A directory of PNG frames DIR/frame_000000.png, frame_000001.png, ..., all or none: frames are
// written to a staging directory (TempNameFor(DIR)) and Close() puts them in place of DIR in one
// rename (the frames of an earlier run go). DIR must be new, empty or hold only frame_*.png
// files. Without Close() (an error, a kill) DIR is left as it was.
class FrameDirWriter {
 public:
  explicit FrameDirWriter(const std::string& dir);
  ~FrameDirWriter();
  FrameDirWriter(const FrameDirWriter&) = delete;
  FrameDirWriter& operator=(const FrameDirWriter&) = delete;
  void Write(const Image& img);
  void Close();
  int frames() const { return frames_; }
  static std::string FrameName(int index);  // "frame_000042.png"

 private:
  std::string dir_, stage_;
  int frames_ = 0;
  bool closed_ = false;
};

// Renders states from the model's camera at size x size and appends them to a video and/or a
// frame directory (either path may be empty).
class Recorder {
 public:
  Recorder(std::shared_ptr<const scene::Model> model, int size, const std::string& video_path,
           const std::string& frames_dir);
  ~Recorder();
  void Add(const physics::State& state);
  void Close();  // finishes the video, then moves the frames into place; without it, neither appears
  int frames() const { return frames_; }

 private:
  Renderer renderer_;
  CameraSpec camera_;
  Image image_;
  std::unique_ptr<VideoWriter> video_;
  std::unique_ptr<FrameDirWriter> dir_;
  int frames_ = 0;
};

}  // namespace pg::render
