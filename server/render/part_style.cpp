#include "render/part_style.hpp"

namespace fayin::render {
namespace {

// head_view.js kJawRenderOrder, kFaceRenderOrder, kDefaultOpacity.jaw, kViewOpacityFactor.side.
constexpr int kJawRenderOrder = 7;
constexpr int kFaceRenderOrder = 10;
constexpr float kJawOpacity = 0.3f;
constexpr float kSideTeethOpacityFactor = 0.35f;

}  // namespace

PartStyle part_style(mesh::Part part, Camera camera) {
  const mesh::PartInfo& info = mesh::part_infos()[static_cast<std::size_t>(part)];
  PartStyle style{{info.rgba[0], info.rgba[1], info.rgba[2]}, info.rgba[3], info.rgba[3] < 1.0f, 0};
  switch (part) {
    case mesh::Part::face:
      style.translucent = true;
      style.render_order = kFaceRenderOrder;
      break;
    case mesh::Part::jaw:
      style.opacity = kJawOpacity;
      style.translucent = true;
      style.render_order = kJawRenderOrder;
      break;
    case mesh::Part::tongue: style.rgb = kTongueRgb; break;
    case mesh::Part::upper_teeth:
    case mesh::Part::lower_teeth:
      if (camera == Camera::side) {
        style.opacity *= kSideTeethOpacityFactor;
        style.translucent = true;
      }
      break;
    default: break;
  }
  return style;
}

}  // namespace fayin::render
