#include "render/camera.h"

#include <cmath>
#include <string>

#include "core/error.h"

namespace pg::render {

CameraSpec CameraSpec::From(const scene::Camera& c) {
  CameraSpec s;
  s.eye = c.eye;
  s.target = c.target;
  s.up = c.up;
  s.fovy_deg = c.fovy_deg;
  s.near_m = c.near_m;
  s.far_m = c.far_m;
  return s;
}

CameraSpec CameraSpec::FromModel(const scene::Model& model) { return From(model.camera); }

Eigen::Matrix4d ViewMatrix(const CameraSpec& cam) {
  const Eigen::Vector3d forward_raw = cam.target - cam.eye;
  if (!(forward_raw.norm() > 1e-9)) Fail("camera", "eye and target coincide");
  const Eigen::Vector3d f = forward_raw.normalized();
  const Eigen::Vector3d side_raw = f.cross(cam.up);
  if (!(side_raw.norm() > 1e-9)) Fail("camera", "up vector is parallel to the viewing direction");
  const Eigen::Vector3d s = side_raw.normalized();
  const Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(cam.eye);
  m(1, 3) = -u.dot(cam.eye);
  m(2, 3) = f.dot(cam.eye);
  return m;
}

Eigen::Matrix4d ProjectionMatrix(const CameraSpec& cam, int width, int height) {
  if (width <= 0 || height <= 0)
    Fail("camera", "image size must be positive, got " + std::to_string(width) + "x" + std::to_string(height));
  if (!(cam.fovy_deg > 0 && cam.fovy_deg < 180)) Fail("camera", "fovy_deg must be in (0, 180)");
  if (!(cam.near_m > 0 && cam.far_m > cam.near_m)) Fail("camera", "need 0 < near < far");
  const double kPi = 3.14159265358979323846;
  const double f = 1.0 / std::tan(cam.fovy_deg * kPi / 360.0);
  const double aspect = static_cast<double>(width) / height;
  const double n = cam.near_m, fa = cam.far_m;
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  p(0, 0) = f / aspect;
  p(1, 1) = f;
  p(2, 2) = (fa + n) / (n - fa);
  p(2, 3) = 2.0 * fa * n / (n - fa);
  p(3, 2) = -1.0;
  return p;
}

Projection ProjectToPixel(const CameraSpec& cam, int width, int height, const Eigen::Vector3d& p) {
  const Eigen::Vector4d eye = ViewMatrix(cam) * p.homogeneous();
  const Eigen::Vector4d clip = ProjectionMatrix(cam, width, height) * eye;
  Projection out;
  out.depth = -eye.z();
  out.in_front = out.depth > cam.near_m;
  if (clip.w() != 0) {
    const double ndc_x = clip.x() / clip.w();
    const double ndc_y = clip.y() / clip.w();
    // OpenGL's viewport maps NDC x = -1 to the left edge and y = -1 to the BOTTOM edge; the
    // renderer flips rows so that row 0 is the top, hence v = (1 - y) / 2 * height.
    out.pixel.x() = (ndc_x + 1.0) * 0.5 * width;
    out.pixel.y() = (1.0 - ndc_y) * 0.5 * height;
  }
  return out;
}

}  // namespace pg::render
