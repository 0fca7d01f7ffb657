#pragma once
// Heads for the deformation tests that do not depend on the procedural default head: every part a
// subdivided ellipsoid, box or height-field sheet placed around the default speaker's rest positions, each
// sensor's landmark vertex moved exactly onto its rest position.
#include "mesh/mesh.hpp"
#include "synth/sensors.hpp"

namespace fayin::deform::testing {

// A unit sphere subdivided `level` times from an octahedron (8 * 4^level triangles).
mesh::PartMesh ellipsoid(mesh::Part part, const Eigen::Vector3d& centre, const Eigen::Vector3d& radii, int level);

// The whole test head (all nine parts; the lower lip's landmark on the lower lip).
mesh::Head ellipsoid_head(const synth::Pose& rest_mm);

}  // namespace fayin::deform::testing
