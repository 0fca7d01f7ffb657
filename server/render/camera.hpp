#pragma once
// The cameras of the front and side views, the same as the browser's (web/js/head_view.js kViewSpecs): a
// 30° vertical field of view looking from an eye point at a target, in the EMA head frame in mm (x anterior,
// y to the speaker's left, z up). The front view frames nose to chin; the side view looks through the
// speaker's left cheek at the tongue, palate and velum. The midsagittal cutaway (web/js/head_view.js has the
// same camera) looks from the same side at the cut plane y = 0, closer, framing the vocal
// tract from the nasal cavity to the pharynx and from the lips to the posterior pharyngeal wall.
#include <Eigen/Core>

namespace fayin::render {

enum class Camera { front, side, mid };

struct CameraSpec {
  Eigen::Vector3f eye_mm;
  Eigen::Vector3f target_mm;
  Eigen::Vector3f up;
};

inline constexpr float kFieldOfViewDeg = 30.0f;
// The browser's near and far planes (0.01 m and 5 m), in mm.
inline constexpr float kNearMm = 10.0f;
inline constexpr float kFarMm = 5000.0f;

const CameraSpec& camera_spec(Camera camera);

// Clip-space matrix (projection x view) of the camera for an image of width x height pixels (column vectors).
Eigen::Matrix4f view_projection(Camera camera, int width, int height);

// Where a point lands in an image of width x height drawn by the camera: pixels from the top-left corner
// (x right, y down). Tests use it to find the mouth in a render.
Eigen::Vector2f project(Camera camera, int width, int height, const Eigen::Vector3f& point_mm);

}  // namespace fayin::render
