#include "stream/head_model.hpp"

namespace fayin::stream {

StreamLayout stream_layout(const mesh::Head& head, const deform::HeadBinding& binding) {
  StreamLayout layout;
  layout.box = quantization_box(head);
  for (std::size_t i = 0; i < head.parts.size(); ++i) {
    const deform::Motion motion = binding.parts[i].motion;
    if (motion == deform::Motion::jaw) layout.rigid_parts.push_back(head.parts[i].part);
    if (motion != deform::Motion::dffd && motion != deform::Motion::velum) continue;
    const auto n = static_cast<std::uint32_t>(head.parts[i].vertices_mm.rows());
    layout.parts.push_back({head.parts[i].part, i, layout.vertex_count, n});
    layout.vertex_count += n;
  }
  return layout;
}

void quantize_frame(const deform::HeadFrame& frame, const StreamLayout& layout, std::vector<std::uint16_t>& codes) {
  codes.resize(std::size_t{layout.vertex_count} * 4);
  std::uint16_t* out = codes.data();
  for (const StreamPart& p : layout.parts) {
    const deform::Points& v = frame.parts[p.head_index];
    for (Eigen::Index r = 0; r < v.rows(); ++r) {
      for (int axis = 0; axis < 3; ++axis) *out++ = quantize(v(r, axis), layout.box, axis);
      *out++ = 0;
    }
  }
}

}  // namespace fayin::stream
