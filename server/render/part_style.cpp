#include "render/part_style.hpp"

#include <algorithm>
#include <cmath>

namespace fayin::render {
namespace {

// head_view.js kJawRenderOrder, kFaceRenderOrder, kDefaultOpacity.jaw, kViewOpacityFactor.side.
constexpr int kJawRenderOrder = 7;
constexpr int kFaceRenderOrder = 10;
constexpr float kJawOpacity = 0.3f;
constexpr float kSideTeethOpacityFactor = 0.35f;

constexpr std::array<mesh::Part, mesh::kPartCount> kSectionOrder = {
    mesh::Part::face,        mesh::Part::jaw,   mesh::Part::upper_teeth, mesh::Part::lower_teeth, mesh::Part::lower_gum,
    mesh::Part::hard_palate, mesh::Part::velum, mesh::Part::upper_lip,   mesh::Part::lower_lip,   mesh::Part::tongue,
};

}  // namespace

PartStyle part_style(mesh::Part part, Camera camera) {
  const mesh::PartInfo& info = mesh::part_infos()[static_cast<std::size_t>(part)];
  PartStyle style{{info.rgba[0], info.rgba[1], info.rgba[2]}, info.rgba[3], info.rgba[3] < 1.0f, 0};
  if (camera == Camera::mid) {
    style.opacity = 1.0f;
    style.translucent = false;
    if (part == mesh::Part::tongue) style.rgb = kTongueRgb;
    return style;
  }
  switch (part) {
    case mesh::Part::face:
      style.translucent = true;
      style.render_order = kFaceRenderOrder;
      break;
    case mesh::Part::jaw:
      style.opacity = kJawOpacity;
      style.translucent = true;
      style.render_order = kJawRenderOrder;
      style.occludes = camera == Camera::front;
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

std::uint8_t srgb_byte(float linear) {
  const float c = std::clamp(linear, 0.0f, 1.0f);
  const float encoded = c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
  return static_cast<std::uint8_t>(std::lround(encoded * 255.0f));
}

SectionStyle section_style(mesh::Part part) {
  const PartStyle style = part_style(part, Camera::mid);
  SectionStyle out{};
  for (std::size_t c = 0; c < 3; ++c) {
    out.cap_srgb[c] = srgb_byte(style.rgb[c]);
    out.outline_srgb[c] = static_cast<std::uint8_t>(std::lround(kSectionOutlineShade * out.cap_srgb[c]));
  }
  return out;
}

std::array<std::uint8_t, 3> tongue_side_srgb() {
  const std::array<std::uint8_t, 3> cap = section_style(mesh::Part::tongue).cap_srgb;
  std::array<std::uint8_t, 3> out{};
  for (std::size_t c = 0; c < 3; ++c)
    out[c] = static_cast<std::uint8_t>(
        std::lround(static_cast<float>(cap[c]) + kTongueSideTint * static_cast<float>(kBackgroundSrgb[c] - cap[c])));
  return out;
}

std::span<const mesh::Part> section_order() { return kSectionOrder; }

}  // namespace fayin::render
