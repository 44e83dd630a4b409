// Tests of render/video.h: PNG round trip, frame directories, MP4 videos, atomic publication.
#include <unistd.h>

#include <filesystem>
#include <string>

#include <catch2/catch.hpp>
#include <opencv2/videoio.hpp>

#include "physics/world.h"
#include "render/video.h"
#include "core/error.h"

namespace fs = std::filesystem;

namespace pg::render {
namespace {

std::shared_ptr<const scene::Model> VideoModel() {
  static const std::shared_ptr<const scene::Model> model = scene::LoadModel(scene::DefaultScenePath());
  return model;
}

// A fresh scratch directory under the system temp dir, removed at scope exit.
struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / ("pg_render_test_" + std::to_string(getpid()) + "_" + std::to_string(counter()++));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  static int& counter() {
    static int c = 0;
    return c;
  }
};

Image Gradient(int w, int h) {
  Image img;
  img.width = w;
  img.height = h;
  img.rgb.resize(static_cast<size_t>(w) * h * 3);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      uint8_t* p = img.at(r, c);
      p[0] = static_cast<uint8_t>(c * 255 / std::max(1, w - 1));
      p[1] = static_cast<uint8_t>(r * 255 / std::max(1, h - 1));
      p[2] = static_cast<uint8_t>((r * 7 + c * 13) & 255);
    }
  return img;
}

int CountFiles(const fs::path& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.is_regular_file();
  return n;
}

}  // namespace

TEST_CASE("PNG round trip is exact and keeps row 0 at the top") {
  TempDir tmp;
  const Image img = Gradient(37, 21);
  const std::string path = (tmp.path / "sub" / "g.png").string();
  WritePng(path, img);
  CHECK(CountFiles(tmp.path / "sub") == 1);  // no temporary left behind
  const Image back = ReadPng(path);
  CHECK(back.width == 37);
  CHECK(back.height == 21);
  CHECK(back.rgb == img.rgb);
  CHECK(back.at(0, 0)[1] == 0);     // green encodes the row: 0 at the top
  CHECK(back.at(20, 0)[1] == 255);  // 255 at the bottom
  CHECK_THROWS_AS(ReadPng((tmp.path / "missing.png").string()), Error);
}

TEST_CASE("MP4 video: all frames readable, published only on Close") {
  TempDir tmp;
  const std::string path = (tmp.path / "v.mp4").string();
  {
    VideoWriter v(path, 64, 48, 30);
    for (int i = 0; i < 12; ++i) v.Write(Gradient(64, 48));
    CHECK_FALSE(fs::exists(path));  // still under its temporary name
    CHECK_THROWS_AS(v.Write(Gradient(32, 32)), Error);
    v.Close();
    CHECK(v.frames() == 12);
  }
  REQUIRE(fs::exists(path));
  CHECK(CountFiles(tmp.path) == 1);
  cv::VideoCapture cap(path);
  REQUIRE(cap.isOpened());
  int n = 0;
  cv::Mat frame;
  while (cap.read(frame)) {
    CHECK(frame.cols == 64);
    CHECK(frame.rows == 48);
    ++n;
  }
  CHECK(n == 12);

  // Destroyed without Close(): nothing is published, the temporary is gone.
  const std::string dropped = (tmp.path / "dropped.mp4").string();
  {
    VideoWriter v(dropped, 64, 48, 30);
    v.Write(Gradient(64, 48));
  }
  CHECK_FALSE(fs::exists(dropped));
  CHECK(CountFiles(tmp.path) == 1);

  // Odd sizes are padded to even ones.
  const std::string odd = (tmp.path / "odd.mp4").string();
  {
    VideoWriter v(odd, 33, 17, 30);
    v.Write(Gradient(33, 17));
    v.Close();
  }
  cv::VideoCapture cap2(odd);
  REQUIRE(cap2.isOpened());
  REQUIRE(cap2.read(frame));
  CHECK(frame.cols == 34);
  CHECK(frame.rows == 18);
}

TEST_CASE("Recorder writes the same frames to a video and a frame directory") {
  TempDir tmp;
  const auto model = VideoModel();
  const std::string video = (tmp.path / "rec.mp4").string();
  const std::string dir = (tmp.path / "frames").string();
  fs::create_directories(dir);
  WritePng((fs::path(dir) / FrameDirWriter::FrameName(7)).string(), Gradient(4, 4));  // stale frame
  physics::State s = physics::InitialState(*model);
  {
    Recorder rec(model, 64, video, dir);
    for (int i = 0; i < 5; ++i) {
      s.light_on[i % s.light_on.size()] ^= 1;
      rec.Add(s);
    }
    rec.Close();
    CHECK(rec.frames() == 5);
  }
  CHECK(fs::exists(video));
  CHECK(CountFiles(dir) == 5);  // the stale frame_000007.png was removed
  for (int i = 0; i < 5; ++i) CHECK(fs::exists(fs::path(dir) / FrameDirWriter::FrameName(i)));
  // The PNG frame is exactly what the renderer gives for that state.
  Renderer r(model, 64, 64);
  CHECK(ReadPng((fs::path(dir) / FrameDirWriter::FrameName(4)).string()).rgb == r.Render(s).rgb);
  cv::VideoCapture cap(video);
  REQUIRE(cap.isOpened());
  int n = 0;
  cv::Mat frame;
  while (cap.read(frame)) ++n;
  CHECK(n == 5);
}

}  // namespace pg::render
