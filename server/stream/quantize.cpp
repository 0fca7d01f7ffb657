#include "stream/quantize.hpp"

#include <algorithm>
#include <cmath>

namespace fayin::stream {

QuantizationBox quantization_box(const mesh::Head& head) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY);
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-INFINITY);
  for (const mesh::PartMesh& p : head.parts) {
    if (p.vertices_mm.rows() == 0) continue;
    lo = lo.cwiseMin(p.vertices_mm.colwise().minCoeff().transpose());
    hi = hi.cwiseMax(p.vertices_mm.colwise().maxCoeff().transpose());
  }
  QuantizationBox box;
  if (!(lo.array() <= hi.array()).all()) return box;
  const Eigen::Vector3d size = (hi - lo).cwiseMax(1.0);
  box.min_mm = lo - kBoxMargin * size;
  box.step_mm = (size * (1.0 + 2.0 * kBoxMargin) / 65535.0).cwiseMax(kViewerStep_mm);
  return box;
}

std::uint16_t quantize(double value_mm, const QuantizationBox& box, int axis) {
  const double code = std::round((value_mm - box.min_mm[axis]) / box.step_mm[axis]);
  if (!(code > 0.0)) return 0;  // also NaN
  return static_cast<std::uint16_t>(std::min(code, 65535.0));
}

double dequantize(std::uint16_t code, const QuantizationBox& box, int axis) { return box.min_mm[axis] + box.step_mm[axis] * code; }

}  // namespace fayin::stream
