#pragma once
// Binding a head for deformation: per DFFD part its control points and Sibson weight matrix W (from the
// cache when present), plus the jaw and velum rigs, the roof that keeps the tongue below the palate and
// upper teeth and the floor that keeps it above the lower teeth. Done once per head; every frame then only multiplies (head_frame.hpp).
#include <cstddef>
#include <expected>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "deform/control_layout.hpp"
#include "deform/dffd.hpp"
#include "deform/jaw.hpp"
#include "deform/lower_teeth.hpp"
#include "deform/palate_contact.hpp"
#include "deform/roof.hpp"
#include "deform/sibson_weights.hpp"
#include "deform/tongue_sides.hpp"
#include "deform/velum.hpp"
#include "mesh/mesh.hpp"

namespace fayin::deform {

class WeightsCache;

struct PartBinding {
  mesh::Part part = mesh::Part::face;
  Motion motion = Motion::fixed;
  PartControls controls;  // DFFD parts only
  SibsonWeights weights;  // DFFD parts only: #V by #controls
  std::string cache_key;  // DFFD parts only
  // What a frame multiplies: W without the columns of fixed anchors (their ΔP is always zero) and without
  // the rows that only they weigh (vertices that never move): #moving rows by #moving controls.
  DriveWeights drive;
  bool from_cache = false;
};

struct HeadBinding {
  std::vector<PartBinding> parts;  // one per head.parts entry, same order
  JawRig jaw;
  VelumRig velum;
  RoofField roof;
  LowerTeethFloor lower_teeth;
  SideRig tongue_sides;                              // the tongue sides' bracing (tongue_sides.hpp)
  EpgLayout epg;                                     // the electropalatograph's electrodes on the roof (palate_contact.hpp)
  std::vector<double> tongue_roof_rest_limit_mm;     // per tongue vertex (roof.hpp)
  std::vector<double> tongue_lower_teeth_cap_mm;     // per tongue vertex (lower_teeth.hpp)
  std::size_t tongue_rest_overlaps = 0;              // tongue vertices above the roof limit already at rest
  std::size_t tongue_lower_teeth_rest_overlaps = 0;  // tongue vertices within the lower teeth at rest

  std::size_t failed_coordinates() const;  // vertices that fell back from Sibson coordinates
  std::size_t cache_hits() const;
};

struct BindError {
  std::string message;
};

// Progress of computing weights: (part name, vertices done, in total).
using BindProgress = std::function<void(std::string_view part, std::size_t done, std::size_t total)>;

struct BindOptions {
  WeightsCache* cache = nullptr;  // read and written when set
  BindProgress progress;          // not called on a cache hit
};

std::expected<HeadBinding, BindError> bind_head(const mesh::Head& head, const BindOptions& options = {});

}  // namespace fayin::deform
