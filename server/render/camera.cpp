#include "render/camera.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

namespace fayin::render {

const CameraSpec& camera_spec(Camera camera) {
  // web/js/head_view.js kViewSpecs, unchanged: the server's renders frame the head as the player does.
  static const CameraSpec front{{340.0f, 0.0f, 5.0f}, {0.0f, 0.0f, 5.0f}, {0.0f, 0.0f, 1.0f}};
  static const CameraSpec side{{-28.0f, 290.0f, 2.0f}, {-28.0f, 0.0f, 2.0f}, {0.0f, 0.0f, 1.0f}};
  // 187 mm from the cut plane, so that the 30° field spans 100 mm of it vertically: z from -52 (below the
  // pharynx's end) to +48 (the nasal cavity's roof), and x from the nose (+34) to behind the pharynx wall (-79)
  // at 4:3. The face looks left, as in the side view.
  static const CameraSpec mid{{-27.0f, 187.0f, -2.0f}, {-27.0f, 0.0f, -2.0f}, {0.0f, 0.0f, 1.0f}};
  switch (camera) {
    case Camera::front: return front;
    case Camera::side: return side;
    case Camera::mid: return mid;
  }
  return front;
}

Eigen::Matrix4f view_projection(Camera camera, int width, int height) {
  const CameraSpec& c = camera_spec(camera);
  const Eigen::Vector3f forward = (c.target_mm - c.eye_mm).normalized();
  const Eigen::Vector3f right = forward.cross(c.up).normalized();
  const Eigen::Vector3f up = right.cross(forward);
  Eigen::Matrix4f view = Eigen::Matrix4f::Identity();
  view.block<1, 3>(0, 0) = right.transpose();
  view.block<1, 3>(1, 0) = up.transpose();
  view.block<1, 3>(2, 0) = -forward.transpose();
  view(0, 3) = -right.dot(c.eye_mm);
  view(1, 3) = -up.dot(c.eye_mm);
  view(2, 3) = forward.dot(c.eye_mm);

  const float aspect = static_cast<float>(width) / static_cast<float>(height);
  const float f = 1.0f / std::tan(kFieldOfViewDeg * std::numbers::pi_v<float> / 360.0f);
  Eigen::Matrix4f projection = Eigen::Matrix4f::Zero();
  projection(0, 0) = f / aspect;
  projection(1, 1) = f;
  projection(2, 2) = (kFarMm + kNearMm) / (kNearMm - kFarMm);
  projection(2, 3) = 2.0f * kFarMm * kNearMm / (kNearMm - kFarMm);
  projection(3, 2) = -1.0f;
  return projection * view;
}

Eigen::Vector2f project(Camera camera, int width, int height, const Eigen::Vector3f& point_mm) {
  const Eigen::Vector4f clip = view_projection(camera, width, height) * point_mm.homogeneous();
  const float x = clip.x() / clip.w(), y = clip.y() / clip.w();
  return {(x + 1.0f) / 2.0f * static_cast<float>(width), (1.0f - y) / 2.0f * static_cast<float>(height)};
}

}  // namespace fayin::render
