// Tests of render::Renderer and the camera model: projection against rendered pixels, lamps,
// determinism (in one process and across processes), and a working GL context.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "physics/free_body.h"
#include "physics/world.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "render/video.h"
#include "core/error.h"
#include "core/hash.h"

namespace pg::render {
namespace {

std::shared_ptr<const scene::Model> TheModel() {
  static const std::shared_ptr<const scene::Model> model = scene::LoadModel(scene::DefaultScenePath());
  return model;
}

// One renderer per size, shared by the test cases (a context costs ~100 ms).
Renderer& RendererOf(int w, int h) {
  static std::vector<std::unique_ptr<Renderer>> all;
  for (auto& r : all)
    if (r->width() == w && r->height() == h) return *r;
  all.push_back(std::make_unique<Renderer>(TheModel(), w, h));
  return *all.back();
}

// A second, fixed camera (front right, above): the tests must not depend on the scene's camera
// line alone.
CameraSpec SideCamera() {
  CameraSpec c;
  c.eye = {0.62, -0.95, 1.5};
  c.target = {0.02, 0.05, 0.65};
  return c;
}

// The block's orange, under any shading (white lights scale all channels alike): strong red,
// green between 0.3 and 0.75 of red, almost no blue. Nothing else in the scene has this hue.
bool IsBlockPixel(const uint8_t* p) {
  const int r = p[0], g = p[1], b = p[2];
  return r >= 50 && 5 * b < r && 10 * g >= 3 * r && 4 * g <= 3 * r;
}

struct Blob {
  int count = 0;
  Eigen::Vector2d centroid{0, 0};  // pixel-centre convention of render/camera.h
};

Blob FindBlock(const Image& img) {
  Blob b;
  for (int r = 0; r < img.height; ++r)
    for (int c = 0; c < img.width; ++c)
      if (IsBlockPixel(img.at(r, c))) {
        ++b.count;
        b.centroid += Eigen::Vector2d(c + 0.5, r + 0.5);
      }
  if (b.count > 0) b.centroid /= b.count;
  return b;
}

void PlaceBlock(const scene::Model& model, physics::State* s, const Eigen::Vector3d& pos, const Eigen::Matrix3d& rot) {
  Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
  x.linear() = rot;
  x.translation() = pos;
  physics::SetFreeBodyPose(model, s, model.FindBody("block"), x);
}

Eigen::Vector3d BlockCentre(const scene::Model& model, const physics::State& s) {
  const int b = model.FindBody("block");
  REQUIRE(b >= 0);
  const auto frames = physics::LinkFrames(model, s);
  return (frames[b][0] * model.bodies[b].links[0].visuals.at(0).origin).translation();
}

// World-space corners of a visual's bounding box (exact for boxes, conservative otherwise).
std::vector<Eigen::Vector3d> VisualCorners(const Eigen::Isometry3d& link_frame, const scene::Visual& v) {
  Eigen::Vector3d lo, hi;
  switch (v.shape.kind) {
    case scene::ShapeKind::kBox: hi = 0.5 * v.shape.box_size; lo = -hi; break;
    case scene::ShapeKind::kSphere: hi = Eigen::Vector3d::Constant(v.shape.radius); lo = -hi; break;
    case scene::ShapeKind::kCylinder:
      hi = Eigen::Vector3d(v.shape.radius, v.shape.radius, 0.5 * v.shape.length);
      lo = -hi;
      break;
    case scene::ShapeKind::kMesh:
      lo = Eigen::Vector3d::Constant(1e9);
      hi = -lo;
      for (const auto& p : v.shape.mesh->vertices) {
        lo = lo.cwiseMin(p.cast<double>());
        hi = hi.cwiseMax(p.cast<double>());
      }
      break;
  }
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d c((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z());
    out.push_back(link_frame * v.origin * c);
  }
  return out;
}

int CountBackground(const Image& img) {
  int n = 0;
  for (size_t i = 0; i < img.rgb.size(); i += 3)
    n += img.rgb[i] == kBackground[0] && img.rgb[i + 1] == kBackground[1] && img.rgb[i + 2] == kBackground[2];
  return n;
}

Eigen::Matrix3d Rot(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

}  // namespace

TEST_CASE("camera model: target at the image centre, right is +u, up is -v") {
  const CameraSpec cams[] = {CameraSpec::FromModel(*TheModel()), SideCamera()};
  for (const CameraSpec& cam : cams) {
    for (auto [w, h] : {std::pair{128, 128}, std::pair{299, 299}, std::pair{160, 90}}) {
      const Projection c = ProjectToPixel(cam, w, h, cam.target);
      CHECK(c.in_front);
      CHECK(c.pixel.x() == Approx(w / 2.0).margin(1e-9));
      CHECK(c.pixel.y() == Approx(h / 2.0).margin(1e-9));
      const Eigen::Vector3d f = (cam.target - cam.eye).normalized();
      const Eigen::Vector3d right = f.cross(cam.up).normalized();
      const Eigen::Vector3d up = right.cross(f);
      CHECK(ProjectToPixel(cam, w, h, cam.target + 0.05 * right).pixel.x() > w / 2.0 + 1);
      CHECK(ProjectToPixel(cam, w, h, cam.target + 0.05 * up).pixel.y() < h / 2.0 - 1);
      CHECK_FALSE(ProjectToPixel(cam, w, h, cam.eye - f).in_front);
    }
  }
  CameraSpec bad;
  bad.target = bad.eye;
  CHECK_THROWS_AS(ViewMatrix(bad), Error);
}

TEST_CASE("GL context works and the image is not just background") {
  Renderer& r = RendererOf(128, 128);
  INFO("GL_VERSION " << r.gl_version() << ", GL_RENDERER " << r.gl_renderer());
  CHECK(!r.gl_version().empty());
  CHECK(r.gl_version().find("Core Profile") != std::string::npos);
  if (r.gl_renderer().find("llvmpipe") == std::string::npos)
    WARN("not llvmpipe: images will differ from llvmpipe's bytes");
  CHECK(r.num_triangles() > 100);
  const Image img = r.Render(physics::InitialState(*TheModel()));
  REQUIRE(img.width == 128);
  REQUIRE(img.height == 128);
  REQUIRE(img.rgb.size() == 128u * 128u * 3u);
  const int bg = CountBackground(img);
  INFO("background pixels " << bg);
  CHECK(bg < 128 * 128 / 2);  // the desk, floor and robot fill most of the view
  // Background really is drawn where nothing is: a camera looking up into the sky.
  CameraSpec sky = CameraSpec::FromModel(*TheModel());
  sky.target = sky.eye + Eigen::Vector3d(0, 0.2, 1.0);
  sky.up = Eigen::Vector3d(0, 1, 0);
  CHECK(CountBackground(r.Render(physics::InitialState(*TheModel()), sky)) == 128 * 128);
}

TEST_CASE("block pixels are centred on the camera model's projection of the block centre") {
  const auto model = TheModel();
  constexpr int kSize = 128;
  Renderer& r = RendererOf(kSize, kSize);
  const double kDeg = 3.14159265358979323846 / 180;
  struct Pose {
    Eigen::Vector3d pos;
    Eigen::Matrix3d rot;
  };
  // On the desk (top at z = 0.60, block half height 0.025) and above it, turned and tilted.
  const std::vector<Pose> poses = {
      {{-0.22, -0.06, 0.625}, Rot(0, 0, 0)},          {{0.25, -0.12, 0.625}, Rot(0, 0, 0)},
      {{-0.18, 0.04, 0.625}, Rot(0, 0, 35 * kDeg)},   {{0.20, 0.02, 0.72}, Rot(0, 0, 90 * kDeg)},
      {{-0.22, -0.02, 0.70}, Rot(30 * kDeg, 0, 0)},   {{0.32, -0.05, 0.66}, Rot(20 * kDeg, 15 * kDeg, -50 * kDeg)},
  };
  const CameraSpec cams[] = {CameraSpec::FromModel(*model), SideCamera()};
  for (int ci = 0; ci < 2; ++ci) {
    for (size_t pi = 0; pi < poses.size(); ++pi) {
      physics::State s = physics::InitialState(*model);
      PlaceBlock(*model, &s, poses[pi].pos, poses[pi].rot);
      const Image img = r.Render(s, cams[ci]);
      const Blob blob = FindBlock(img);
      const Projection want = ProjectToPixel(cams[ci], kSize, kSize, BlockCentre(*model, s));
      INFO("camera " << ci << " pose " << pi << ": " << blob.count << " block pixels, centroid (" << blob.centroid.x()
                     << ", " << blob.centroid.y() << "), projection (" << want.pixel.x() << ", " << want.pixel.y()
                     << ")");
      REQUIRE(want.in_front);
      const bool ok = blob.count >= 20 && (blob.centroid - want.pixel).norm() <= 1.5;
      if (!ok && std::getenv("PG_RENDER_TEST_DUMP"))  // a directory to look at failing images in
        WritePng(std::string(std::getenv("PG_RENDER_TEST_DUMP")) + "/projection_cam" + std::to_string(ci) + "_pose" +
                     std::to_string(pi) + ".png",
                 img);
      CHECK(blob.count >= 20);
      CHECK((blob.centroid - want.pixel).norm() <= 1.5);
    }
  }
  // Negative control: with the block out of view no pixel has its colour.
  physics::State away = physics::InitialState(*model);
  PlaceBlock(*model, &away, {0, 0, -2}, Eigen::Matrix3d::Identity());
  CHECK(FindBlock(r.Render(away)).count == 0);
}

TEST_CASE("switching a lamp on changes its pixels and nothing else") {
  const auto model = TheModel();
  REQUIRE(!model->buttons.empty());
  constexpr int kSize = 128;
  Renderer& r = RendererOf(kSize, kSize);
  const CameraSpec cams[] = {CameraSpec::FromModel(*model), SideCamera()};
  for (int ci = 0; ci < 2; ++ci) {
    const physics::State off = physics::InitialState(*model);
    const Image base = r.Render(off, cams[ci]);
    const auto frames = physics::LinkFrames(*model, off);
    for (size_t i = 0; i < model->buttons.size(); ++i) {
      physics::State on = off;
      on.light_on[i] = 1;
      const Image lit = r.Render(on, cams[ci]);
      // Projected bounding box of the lamp's visuals, one pixel of slack for rasterisation.
      const scene::LinkRef lamp = model->buttons[i].lamp;
      double u0 = 1e9, v0 = 1e9, u1 = -1e9, v1 = -1e9;
      REQUIRE(!model->link(lamp).visuals.empty());
      for (const scene::Visual& v : model->link(lamp).visuals)
        for (const Eigen::Vector3d& p : VisualCorners(frames[lamp.body][lamp.link], v)) {
          const Eigen::Vector2d px = ProjectToPixel(cams[ci], kSize, kSize, p).pixel;
          u0 = std::min(u0, px.x()), v0 = std::min(v0, px.y());
          u1 = std::max(u1, px.x()), v1 = std::max(v1, px.y());
        }
      int changed = 0, outside = 0;
      long brightness_change = 0;
      for (int row = 0; row < kSize; ++row)
        for (int col = 0; col < kSize; ++col) {
          const uint8_t* a = base.at(row, col);
          const uint8_t* b = lit.at(row, col);
          if (a[0] == b[0] && a[1] == b[1] && a[2] == b[2]) continue;
          ++changed;
          brightness_change += (b[0] + b[1] + b[2]) - (a[0] + a[1] + a[2]);
          const double u = col + 0.5, v = row + 0.5;
          if (u < u0 - 1 || u > u1 + 1 || v < v0 - 1 || v > v1 + 1) ++outside;
        }
      INFO("camera " << ci << " button " << model->buttons[i].name << ": " << changed << " pixels changed, "
                     << outside << " outside the lamp's box [" << u0 << ", " << u1 << "] x [" << v0 << ", " << v1
                     << "]");
      CHECK(changed >= 2);
      CHECK(outside == 0);
      CHECK(brightness_change > 0);  // lit is brighter
      // Off again: exactly the original image.
      on.light_on[i] = 0;
      CHECK(r.Render(on, cams[ci]).rgb == base.rgb);
    }
  }
}

TEST_CASE("rendering is deterministic within a process") {
  const auto model = TheModel();
  Renderer& r = RendererOf(128, 128);
  physics::State s = physics::InitialState(*model);
  const Image a = r.Render(s);
  physics::State other = s;
  other.light_on.assign(other.light_on.size(), 1);
  PlaceBlock(*model, &other, {0.1, 0.0, 0.8}, Rot(0.3, 0.2, 0.1));
  const Image b = r.Render(other);
  CHECK(b.rgb != a.rgb);  // the second state really differs
  CHECK(r.Render(s).rgb == a.rgb);
  // A second renderer of the same size (its own context) gives the same bytes.
  Renderer fresh(model, 128, 128);
  CHECK(fresh.Render(s).rgb == a.rgb);
  CHECK(fresh.Render(other).rgb == b.rgb);
  // Interleaving two contexts does not disturb either.
  Renderer& small = RendererOf(64, 64);
  const Image s1 = small.Render(s);
  CHECK(r.Render(other).rgb == b.rgb);
  CHECK(small.Render(s).rgb == s1.rgb);
  CHECK(HashImage(a) != HashImage(b));
}

TEST_CASE("rendering is deterministic across processes") {
  const auto model = TheModel();
  physics::State s = physics::InitialState(*model);
  REQUIRE(s.light_on.size() == 3);
  s.light_on = {1, 0, 1};
  const std::string want = HexDigest(HashImage(RendererOf(128, 128).Render(s)));
  const std::string cmd = std::string(PG_RENDER_FRAME_EXE) + " --size 128 --lights 101 --print-hash";
  for (int run = 0; run < 2; ++run) {
    FILE* p = popen(cmd.c_str(), "r");
    REQUIRE(p != nullptr);
    std::string out;
    char buf[256];
    while (std::fgets(buf, sizeof buf, p)) out += buf;
    const int rc = pclose(p);
    INFO("run " << run << ": " << cmd << " -> rc " << rc << ", output: " << out);
    REQUIRE(rc == 0);
    CHECK(out.find("image-hash: " + want) != std::string::npos);
  }
}

TEST_CASE("any image size works, bad sizes and states are rejected") {
  const auto model = TheModel();
  const physics::State s = physics::InitialState(*model);
  for (auto [w, h] : {std::pair{64, 64}, std::pair{299, 299}, std::pair{160, 90}, std::pair{1, 1}}) {
    const Image img = RendererOf(w, h).Render(s);
    CHECK(img.width == w);
    CHECK(img.height == h);
    CHECK(img.rgb.size() == static_cast<size_t>(w) * h * 3);
  }
  // The same scene at two sizes agrees on where the block is (resolution-independent camera).
  const Blob big = FindBlock(RendererOf(299, 299).Render(s));
  const Blob small = FindBlock(RendererOf(128, 128).Render(s));
  REQUIRE(big.count > 0);
  REQUIRE(small.count > 0);
  CHECK((big.centroid * (128.0 / 299.0) - small.centroid).norm() < 1.0);

  CHECK_THROWS_AS(Renderer(model, 0, 64), Error);
  physics::State wrong = s;
  wrong.q.pop_back();
  CHECK_THROWS_AS(RendererOf(64, 64).Render(wrong), Error);
}

}  // namespace pg::render
