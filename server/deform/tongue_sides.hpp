#pragma once
// The tongue's sides have no sensor (the sensors are on its midline), so a rule moves them: lateral bracing.
// In speech the sides of the tongue are held against the palate's margins and the upper molars for nearly
// every sound (Gick, Allen, Roewer-Després & Stavness 2017, "Speaking tongues are actively braced", JSLHR
// 60(3)): electropalatography shows it as the horseshoe of lateral contacts of the alveolars, the sibilants
// and the high front vowels (Hardcastle, Gibbon & Jones 1991). The lateral /l/ is the exception: it lowers the
// sides so that the air passes them (Ladefoged & Maddieson 1996, "The Sounds of the World's Languages", ch. 6;
// Stone & Lundberg 1996, JASA 99(6), found /l/ the one English sound whose sides drop), and the open /a/
// drops the whole tongue away from the roof. Silence leaves the tongue relaxed.
//
// Bracing b(t) in [-1, 1] is blended from the timeline with the velum's dominance machinery
// (blend_phoneme_rule): target 1 for every phoneme but l (-1) and a (0), 0 in silence. Per frame, after the
// DFFD, a tongue vertex with side weight s (fixed at binding, below) rises by f · gap, f = smoothstep(0,
// kFullBrace, b · s) and gap its distance up to the roof less kBraceClearance_mm, so that from b · s =
// kFullBrace on it lies on the roof; and it moves out by f · kSideSpread of its distance to the line of the
// outer electrodes (palate_contact.hpp, inside the upper teeth), so that the braced sides reach the palate's
// margins and not only its vault. At b < 0 it drops by |b| · s · kLateralDrop_mm. The roof here is a smooth
// ceiling: the roof sampled on a 1 mm grid with |y| held inside the outer electrodes' line, bilinear between
// nodes, so that neighbouring vertices never rise to different surfaces (palate and teeth). The roof clamp
// and the lower-teeth lift run after it.
//
// The side weight s of a rest vertex is L · (U · X smoothed over the mesh: kSmoothingPasses rounds of
// averaging with the neighbours): L = smoothstep(kSideFrom, kSideTo, |y| / w(x)), w(x) the tongue's half
// width near x, so that the midline (and with it the sensors' path, the mid view's outline) never moves;
// U = smoothstep(kUpperFrom, kUpperTo, h), h the vertex's height within the tongue's extent in z near x, the
// upper part only; X rises from 0 at the back row of electrodes to 1 kPalateBackRamp_mm in front of it, so
// that the braced sides end smoothly where the roof ends, and from 0 at row kFrontRampFrom to 1 at row
// kFrontRampTo.
//
// A closure seals the tract. A coronal stop, affricate or nasal (d t n, z c, zh ch, j q) stops the air at the
// front only if the sides are held on the roof all the way to the closure, or the air would escape round them;
// electropalatography shows it as the horseshoe closed in front (Hardcastle, Gibbon & Jones 1991; Gibbon &
// Nicolaidis 1999, "Palatography", in Hardcastle & Hewlett, "Coarticulation", ch. 11). The dental fricative s
// seals its sides too, its air leaving through the groove alone (below); sh, x, the approximant r and the vowels
// keep the open front. The seal sigma(t) in [0, 1] is blended like the bracing (target 1 for those closures and
// s, 0 for every other phoneme and in silence), and moves the front ramp
// forward: a vertex's side weight is s + sigma · (s_seal - s), s_seal the same weight with the front ramp from
// row kSealRampFrom to kSealRampTo.
//
// The groove. A sibilant fricative (s sh x) lets the air through a narrow channel down the middle of the tongue,
// its sides on the roof: electropalatography shows /s/ as the horseshoe with a central gap in the front rows
// (Hardcastle, Gibbon & Jones 1991), and MRI shows the grooved tongue of /s/ and /ʃ/ in cross-section
// (Narayanan, Alwan & Haker 1995, "An articulatory study of fricative consonants using magnetic resonance
// imaging", JASA 98(3)). The sensors are on the midline and cannot show it; without it the tip pressed to the
// roof closes the middle as a stop does. The groove gamma(t) in [0, 1] is blended like the seal (target 1 for
// s sh x, 0 for every other phoneme and in silence) and deepens the roof's clearance along the midline
// (roof.hpp, kGrooveDepth_mm): the tip of s stays 1.5 mm short of the teeth in the mid view, an open channel,
// where z's closes.
#include <Eigen/Core>
#include <string_view>
#include <vector>

#include "deform/palate_contact.hpp"
#include "deform/roof.hpp"
#include "deform/sibson_weights.hpp"
#include "mesh/mesh.hpp"
#include "synth/dominance.hpp"
#include "synth/timeline.hpp"

namespace fayin::deform {

inline constexpr double kBraceClearance_mm = 0.5;  // braced sides stop this far below the roof (within EPG's 1 mm)
inline constexpr double kLateralDrop_mm = 3.0;
inline constexpr double kSideSpread = 0.8;
inline constexpr double kFullBrace = 0.6;                    // b · s at which a side vertex reaches the roof
inline constexpr double kSideFrom = 0.25, kSideTo = 0.7;     // of |y| / the tongue's half width at x
inline constexpr double kUpperFrom = 0.55, kUpperTo = 0.85;  // of the height within the tongue's column at x
inline constexpr int kSmoothingPasses = 4;
// In front of the alveolar ridge the roof is the incisors' lingual faces, a few mm from the tip wherever it is:
// the sides are braced from EPG row kFrontRampTo back, not at all at row kFrontRampFrom and in front of it, so
// that the tip's contacts there are the sensors' alone.
inline constexpr std::size_t kFrontRampFrom = 2, kFrontRampTo = 3;
inline constexpr std::size_t kSealRampFrom = 0, kSealRampTo = 1;
inline constexpr double kPalateBackRamp_mm = 8.0;

// The bracing target of a phoneme: 1, or -1 for l, 0 for a.
double brace_target(std::string_view phoneme);

// The tongue's bracing at t_s, in [-1, 1].
double tongue_bracing(const synth::Timeline& timeline, double t_s, const synth::CoarticulationParams& params = {});

// The seal target of a phoneme: 1 for a coronal stop, affricate or nasal and for s, 0 otherwise.
double seal_target(std::string_view phoneme);

// The tongue's seal at t_s, in [0, 1].
double tongue_seal(const synth::Timeline& timeline, double t_s, const synth::CoarticulationParams& params = {});

// The groove target of a phoneme: 1 for a sibilant fricative (s sh x), 0 otherwise.
double groove_target(std::string_view phoneme);

// The tongue's groove at t_s, in [0, 1].
double tongue_groove(const synth::Timeline& timeline, double t_s, const synth::CoarticulationParams& params = {});

struct SideRig {
  std::vector<int> rows;                                // the tongue vertices with a side weight > 0
  std::vector<double> weight;                           // their side weight s, in [0, 1]
  std::vector<double> seal_weight;                      // their side weight under a full seal, s_seal, in [0, 1]
  Eigen::Vector2d origin_mm = Eigen::Vector2d::Zero();  // the smooth ceiling's grid: (x, y) of node (0, 0)
  int nx = 0, ny = 0;
  std::vector<double> edge_mm;     // nx: per grid column, |y| of the outer electrodes' line
  std::vector<double> ceiling_mm;  // nx * ny nodes, row ix * ny + iy, 1 mm apart; +infinity where no palate
  bool empty() const { return rows.empty(); }
  // The smooth ceiling above (x, y): +infinity outside the grid or next to a node without a palate.
  double ceiling_at(double x_mm, double y_mm) const;
};

// The rig of a head's tongue over the vertices a frame moves (DFFD's drive rows): empty when the head has no
// tongue or no electrodes (no hard palate).
SideRig side_rig(const mesh::Head& head, const RoofField& roof, const EpgLayout& epg, const std::vector<int>& moving_rows);

// Moves the tongue's sides (#V by 3, mm, as deformed) by bracing b and seal sigma; returns how many vertices
// moved.
std::size_t brace_sides(const SideRig& rig, double bracing, double seal, Eigen::Ref<Points> tongue_mm);

}  // namespace fayin::deform
