#pragma once
// Positions quantized to 16 bits per axis inside a box around the head (DESIGN §4): 4 µm steps on a 25 cm
// box, well below what a viewer can see and below the deformation's own error.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <span>

#include "mesh/mesh.hpp"

namespace fayin::stream {

struct QuantizationBox {
  Eigen::Vector3d min_mm = Eigen::Vector3d::Zero();
  Eigen::Vector3d step_mm = Eigen::Vector3d::Ones();  // (max - min) / 65535 per axis, > 0
};

// A deformed vertex may leave the rest pose's bounding box (the jaw opens, the lips protrude): the box is
// the rest box grown by this fraction of its size on every side.
inline constexpr double kBoxMargin = 0.15;

// The box of every part's rest vertices, grown by kBoxMargin (an empty head gives a 1 mm box at the origin).
QuantizationBox quantization_box(const mesh::Head& head);

// The 16-bit code of one coordinate on an axis; values outside the box are clamped to its edge.
std::uint16_t quantize(double value_mm, const QuantizationBox& box, int axis);
double dequantize(std::uint16_t code, const QuantizationBox& box, int axis);

}  // namespace fayin::stream
