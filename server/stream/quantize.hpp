#pragma once
// Positions quantized to 16-bit codes per axis on a grid of the precision a viewer can see (DESIGN §4,
// docs/streaming.md "What a frame carries"): 0.02 mm steps, whose half step is a fifth of a pixel at the
// closest view at the largest image size. A code is a function of the deformed position alone, so a vertex that
// does not move keeps its code and its delta is zero.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <span>

#include "mesh/mesh.hpp"

namespace fayin::stream {

struct QuantizationBox {
  Eigen::Vector3d min_mm = Eigen::Vector3d::Zero();
  Eigen::Vector3d step_mm = Eigen::Vector3d::Ones();  // per axis, > 0: kViewerStep_mm unless the box is too big for it
};

// The step of the grid. The worst case on screen is the mid view (web/js/head_view.js kViewSpecs), 187 mm from
// the cut plane it looks at, with a 30° vertical field of view, drawn 2048 pixels high (render::kMaxImageSide):
// a pixel there is 2 × 187 mm × tan 15° / 2048 = 0.0489 mm, and rounding to this grid moves a coordinate by at
// most half a step, 0.01 mm = 0.20 pixel (docs/streaming.md has the arithmetic of the other views).
inline constexpr double kViewerStep_mm = 0.02;

// A deformed vertex may leave the rest pose's bounding box (the jaw opens, the lips protrude): the box is
// the rest box grown by this fraction of its size on every side.
inline constexpr double kBoxMargin = 0.15;

// The box of every part's rest vertices, grown by kBoxMargin, with kViewerStep_mm steps; an axis longer than
// 65,535 steps (1.3 m) gets the step that spans it in 16 bits instead. An empty head gives a 1 mm box at the origin.
QuantizationBox quantization_box(const mesh::Head& head);

// The 16-bit code of one coordinate on an axis; values outside the box are clamped to its edge.
std::uint16_t quantize(double value_mm, const QuantizationBox& box, int axis);
double dequantize(std::uint16_t code, const QuantizationBox& box, int axis);

}  // namespace fayin::stream
