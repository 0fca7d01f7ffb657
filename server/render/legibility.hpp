#pragma once
// How legible a confusable pair is (issue 19): both texts' clips at the key frame of the first phoneme in
// which they differ, measured as a child would see them. Per pair: the distinguishing articulator (the one
// whose point moves most between the two key frames: the tongue's apex for the tip, else a sensor's
// landmark), its displacement in mm and in pixels at 640x480 in each view, the share of the mouth region's
// pixels that differ between the two renders (any channel by more than kPixelTolerance), and the palate
// contacts (deform/palate_contact.hpp) at both key frames and how many electrodes differ.
#include <array>
#include <cstdint>
#include <expected>
#include <string>
#include <vector>

#include "render/renderer.hpp"

namespace fayin::stream {
struct Clip;
}

namespace fayin::render {

inline constexpr int kLegibilityWidth = kDefaultImageWidth;
inline constexpr int kLegibilityHeight = kDefaultImageHeight;
inline constexpr int kPixelTolerance = 8;

struct TextPair {
  std::string a, b;
};

// The paper's Table 2 (its ten pairs; "ē vs nē" read as lē vs nē), nǐ / lǐ, and rī / lī (issue 19's aims name
// r / l among the coronal pairs; Table 2 pairs r with ch).
const std::vector<TextPair>& legibility_pairs();

// The views in the order the table prints them.
inline constexpr std::array<View, 3> kLegibilityViews = {View::mid, View::side, View::front};

struct ViewLegibility {
  double articulator_px = 0.0;  // the articulator's displacement in the image
  double changed_share = 0.0;   // of the mouth region's pixels, [0, 1]
  int region_pixels = 0;
};

struct PairLegibility {
  std::string a, b;
  std::string phoneme_a, phoneme_b;  // the first phonemes that differ
  double key_a_s = 0.0, key_b_s = 0.0;
  std::string articulator;  // "tongue tip (apex)", "tongue body", "lower lip", "velum (uvula)", ...
  double articulator_mm = 0.0;
  // The apex's own displacement, in the head and in the mid view's image (the aims are the tip's, whichever
  // point moves most).
  double apex_mm = 0.0, apex_px_mid = 0.0;
  std::array<ViewLegibility, kLegibilityViews.size()> views;
  std::uint64_t contacts_a = 0, contacts_b = 0;
  int contacts_differing = 0;  // electrodes on in one and not the other
};

// Errors name the pair: "zī / zī: the texts' phonemes do not differ".
std::expected<PairLegibility, std::string> measure_legibility(Renderer& renderer, const stream::Clip& a, const stream::Clip& b);

}  // namespace fayin::render
