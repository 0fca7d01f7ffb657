#pragma once
// How each part is drawn, the same as the browser (web/js/head_view.js): the part's glTF colour
// (mesh::part_infos(), linear RGB) except the tongue, drawn a deeper red so that it stands apart from the palate;
// the face's own alpha (0.30) and the jaw at 0.3 opacity, both see-through; in the side view the teeth at 0.35
// of their opacity, since their crowns cover the height where the tongue tip tells zh from z. Translucent parts
// write no depth and are drawn after the opaque ones in render order (jaw, then the face over everything).
#include <array>

#include "mesh/mesh.hpp"
#include "render/camera.hpp"

namespace fayin::render {

struct PartStyle {
  std::array<float, 3> rgb;  // linear
  float opacity = 1.0f;
  bool translucent = false;  // blended, no depth writes
  int render_order = 0;      // among translucent parts: lower first (three.js Object3D.renderOrder)
};

// head_view.js kColorOverrides.tongue.
inline constexpr std::array<float, 3> kTongueRgb = {0.62f, 0.10f, 0.14f};
// head_view.js kBackground, sRGB.
inline constexpr std::array<unsigned char, 3> kBackgroundSrgb = {0xbf, 0xc9, 0xd4};

PartStyle part_style(mesh::Part part, Camera camera);

}  // namespace fayin::render
