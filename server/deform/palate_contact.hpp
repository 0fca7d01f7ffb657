#pragma once
// Where the tongue touches the roof of the mouth, as electropalatography (EPG) shows it: the 62 electrodes of
// the Reading EPG palate (Hardcastle, Gibbon & Jones 1991, "Visual display of tongue-palate contact:
// electropalatography in the assessment and remediation of speech disorders", Br. J. Disord. Commun. 26) in
// 8 rows, 6 in the front row and 8 in each of the others, from just behind the upper incisors to the junction
// of the hard and soft palate. fayin places them on a head's roof (the hard palate and upper teeth seen from
// below, roof.hpp): rows evenly spaced along the roof's midline from the palate's front (or the central incisors' lingual face,
// where the palate's mesh reaches past it, as the default head's gum does) to its back end,
// columns evenly across the palate's width at the row (the outer ones 1.5 mm inside its edge, or 1 mm inside the
// upper teeth's lingual side where that is nearer, so that none lies on a tooth's crown; the front row's
// six across the middle three quarters). An electrode is on in a frame when a tongue vertex within
// kElectrodeRadius_mm of it (across the roof) comes within kContactDistance_mm of the roof above it.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "deform/roof.hpp"
#include "deform/sibson_weights.hpp"
#include "mesh/mesh.hpp"

namespace fayin::deform {

inline constexpr int kEpgRows = 8;
inline constexpr int kEpgElectrodes = 62;
inline constexpr double kContactDistance_mm = 1.0;
inline constexpr double kElectrodeRadius_mm = 2.0;

struct Electrode {
  int row = 0;     // 0 = the front row (behind the incisors) ... 7 = the back (hard/soft palate junction)
  int column = 0;  // 0 = the speaker's right ... 5 (front row) or 7
  Eigen::Vector3d position_mm = Eigen::Vector3d::Zero();  // on the roof's lower surface
};

// The electrodes in bit order: row by row from the front, each row from the speaker's right (y < 0) to left.
struct EpgLayout {
  std::vector<Electrode> electrodes;  // kEpgElectrodes, or empty when the head has no hard palate
  bool empty() const { return electrodes.empty(); }
};

// Electrodes per row (6 in front, then 8).
int epg_row_size(int row);

EpgLayout epg_layout(const mesh::Head& head, const RoofField& roof);

// Bit i set when electrode i is touched by the tongue (#V by 3, mm, as deformed).
std::uint64_t palate_contacts(const EpgLayout& layout, const RoofField& roof, const Eigen::Ref<const Points>& tongue_mm);

inline int contact_count(std::uint64_t contacts) { return __builtin_popcountll(contacts); }

}  // namespace fayin::deform
