// render::CameraSpec and the pinhole camera model shared by the renderer and by anything that
// needs to know where a world point lands in an image (tests, labelling, debugging overlays).
//
// Pixel convention (used everywhere in render/):
//   * an image is `width` x `height` pixels; row 0 is the TOP row, column 0 the LEFT column;
//   * continuous pixel coordinates (u, v): u grows to the right, v grows DOWNWARD; the top-left
//     corner of the image is (0, 0), the bottom-right corner is (width, height), and the centre of
//     the pixel in column c and row r is (c + 0.5, r + 0.5).
// The vertical field of view spans the image height; pixels are square (aspect = width / height).
#pragma once

#include <Eigen/Geometry>

#include "scene/model.h"

namespace pg::render {

struct CameraSpec {
  Eigen::Vector3d eye{0, -1, 1};
  Eigen::Vector3d target{0, 0, 0.7};
  Eigen::Vector3d up{0, 0, 1};
  double fovy_deg = 50;   // vertical, full angle
  double near_m = 0.05;
  double far_m = 4.0;

  // The Model's fixed camera (the scene file's `camera` line).
  static CameraSpec FromModel(const scene::Model& model);
  static CameraSpec From(const scene::Camera& c);
};

// World -> camera (OpenGL eye space: x right, y up, looking down -z). Throws pg::Error if the
// camera is degenerate (eye == target, up parallel to the view direction, bad fov/near/far).
Eigen::Matrix4d ViewMatrix(const CameraSpec& cam);
// Camera -> clip space, OpenGL convention (NDC in [-1, 1]^3), for an image of width x height.
Eigen::Matrix4d ProjectionMatrix(const CameraSpec& cam, int width, int height);

struct Projection {
  Eigen::Vector2d pixel{0, 0};  // (u, v) in the convention above
  double depth = 0;             // distance in front of the camera along the view axis (m)
  bool in_front = false;        // depth > near (the point can be drawn)
};

// Where the world point `p` lands in a width x height image rendered with `cam`. The same
// matrices drive the renderer, so a rendered point's pixel centre lies within half a pixel of this.
Projection ProjectToPixel(const CameraSpec& cam, int width, int height, const Eigen::Vector3d& p);

}  // namespace pg::render
