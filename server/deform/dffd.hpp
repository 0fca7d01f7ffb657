#pragma once
// Dirichlet free-form deformation (Moccozet & Magnenat-Thalmann 1997, "Dirichlet free-form deformations
// and their application to hand simulation"): with Sibson weights W fixed in the rest pose, a deformed
// part is X = X0 + W·ΔP, ΔP the displacements of its control points.
#include "deform/control_layout.hpp"
#include "deform/sibson_weights.hpp"
#include "synth/sensors.hpp"

#include <vector>

namespace fayin::deform {

// out = rest + W·ΔP. rest and out are #V by 3, control_displacement_mm is #C by 3 (W is #V by #C).
// Walks W once row by row: the frame's cost is the traffic of W, rest and out.
void apply_dffd(const Weights& weights, const Points& rest_mm, const Points& control_displacement_mm, Points& out_mm);

// W restricted to what can move in a frame (see PartBinding::drive).
struct DriveWeights {
  Weights weights;            // #rows.size() by #controls.size()
  std::vector<int> rows;      // the part's vertex of each row
  std::vector<int> controls;  // the part's control of each column
};

// The drive of W: the columns of controls whose rig is not fixed, the rows with any weight on them.
DriveWeights drive_weights(const Weights& weights, const PartControls& controls);

// out(rows[k]) = rest(rows[k]) + drive row k · ΔP(controls) for every drive row; other rows of out are left
// as they are (they equal rest once out has been initialized from it).
void apply_drive(const DriveWeights& drive, const Points& rest_mm, const Points& control_displacement_mm, Points& out_mm);

// ΔP of a part's controls in one frame: a sensor control moves by its sensor's displacement (a row of
// sensor_displacement_mm), a fixed anchor not at all, a jaw anchor by the jaw's rotation about the hinge.
void control_displacements(const PartControls& controls, const synth::Pose& sensor_displacement_mm, const Eigen::Matrix3d& jaw_rotation,
                           const Eigen::Vector3d& jaw_hinge_mm, Points& out_mm);

}  // namespace fayin::deform
