#pragma once
// How each part is drawn, the same as the browser (web/js/head_view.js): the part's glTF colour
// (mesh::part_infos(), linear RGB) except the tongue, drawn a deeper red so that it stands apart from the palate;
// the face's own alpha (0.30) and the jaw at 0.3 opacity, both see-through; in the side view the teeth at 0.35
// of their opacity, since their crowns cover the height where the tongue tip tells zh from z. Translucent parts
// write no depth and are drawn after the opaque ones in render order (jaw, then the face over everything).
// From the front the jaw hides what lies behind it, see-through as it is drawn: it is drawn into the depth buffer
// first (occludes), as the mandible hides the tongue's underside, which otherwise showed through the chin as a
// peg below the lips; the tongue shows where it does in a face, through the mouth's opening.
// In the midsagittal cutaway every part is opaque and its cut face flat (section_style).
#include <array>
#include <cstdint>
#include <span>

#include "mesh/mesh.hpp"
#include "render/camera.hpp"

namespace fayin::render {

struct PartStyle {
  std::array<float, 3> rgb;  // linear
  float opacity = 1.0f;
  bool translucent = false;  // blended, no depth writes
  int render_order = 0;      // among translucent parts: lower first (three.js Object3D.renderOrder)
  bool occludes = false;     // drawn into depth (no colour) before every opaque part
};

// head_view.js kColorOverrides.tongue.
inline constexpr std::array<float, 3> kTongueRgb = {0.62f, 0.10f, 0.14f};
// head_view.js kBackground, sRGB.
inline constexpr std::array<unsigned char, 3> kBackgroundSrgb = {0xbf, 0xc9, 0xd4};

PartStyle part_style(mesh::Part part, Camera camera);

// A part's cut face in the midsagittal cutaway, as a textbook's section draws it: flat (unlit), opaque, in the
// part's colour (part_style's, sRGB-encoded: the face's is the flesh of the head's cut), outlined in the same
// colour darkened to kSectionOutlineShade.
struct SectionStyle {
  std::array<std::uint8_t, 3> cap_srgb;
  std::array<std::uint8_t, 3> outline_srgb;
};

inline constexpr float kSectionOutlineShade = 0.45f;

SectionStyle section_style(mesh::Part part);

// The tongue's kept half seen through the cut, drawn before the caps (so every cap covers it): its section's
// colour kTongueSideTint of the way to the background's, so that the braced sides (deform/tongue_sides.hpp)
// show paler above the section, where they rise to the palate's margins.
inline constexpr float kTongueSideTint = 0.45f;
std::array<std::uint8_t, 3> tongue_side_srgb();

// The order the cutaway draws the cut faces in, each over the ones before: the face's flesh, then bone and
// teeth, the palate and velum, the lips, and the tongue last, so that where the tongue touches (or, the
// deformation being approximate, enters) the palate or the teeth it is the tongue that shows.
std::span<const mesh::Part> section_order();

// The 8-bit sRGB encoding of a linear colour channel in [0, 1].
std::uint8_t srgb_byte(float linear);

}  // namespace fayin::render
