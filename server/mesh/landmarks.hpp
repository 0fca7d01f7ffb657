#pragma once
// Gluing the sensors to a head: each landmark is a vertex that sits exactly at its sensor's rest position.
#include <Eigen/Core>
#include <vector>

#include "mesh/mesh.hpp"
#include "synth/sensors.hpp"

namespace fayin::mesh {

// The part the paper glues a sensor to: tongue sensors to the tongue, the lip sensors and both lip
// corners to the upper lip (the corners are where the upper lip ends).
Part default_part_of(synth::Sensor s);

// Moves vertex to target_mm and its neighbourhood with it, with a smooth compact falloff
// w = (1 - (d / radius)^2)^3 (exactly 0 beyond radius_mm), so the surface passes through target_mm
// without a spike. Normals are recomputed.
void pin_vertex(PartMesh& m, int vertex, const Eigen::Vector3d& target_mm, double radius_mm);
// Several vertices of one part at once: the displacement field sum_j w(|x - p_j|) c_j with the c_j
// solved so that every listed vertex lands exactly on its target, however close the vertices are.
void pin_vertices(PartMesh& m, const std::vector<int>& vertices, const std::vector<Eigen::Vector3d>& targets_mm, double radius_mm);

// For every sensor: the vertex of default_part_of(sensor) nearest its rest position, pinned there.
// Sensors whose part the head lacks get no landmark.
std::vector<Landmark> place_landmarks(Head& head, const synth::Pose& rest_mm, double radius_mm);

}  // namespace fayin::mesh
