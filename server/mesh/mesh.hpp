#pragma once
// A talking head: named parts (paper §4), each its own triangle mesh in mm in the EMA head frame (x anterior,
// y to the speaker's left, z up), plus the landmark vertex each articulatory sensor is glued to.
// Deformation (server/deform) works per part; streaming concatenates the parts in Part order.
#include <Eigen/Core>
#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "synth/sensors.hpp"

namespace fayin::mesh {

enum class Part : int {
  face = 0,  // skin, drawn semi-transparent
  upper_lip,
  lower_lip,
  upper_teeth,
  lower_teeth,
  jaw,
  tongue,
  hard_palate,
  velum,      // with the uvula
  lower_gum,  // turns with the jaw
};
inline constexpr int kPartCount = 10;

struct PartInfo {
  std::string_view name;      // "upper_lip"
  std::array<float, 4> rgba;  // linear RGBA, 0..1; the face's alpha < 1
};

// The parts in enum order.
std::span<const PartInfo> part_infos();
std::optional<Part> find_part(std::string_view name);

// #V by 3 positions (mm) or unit normals; #F by 3 vertex indices (counter-clockwise seen from outside).
using Vertices = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using Triangles = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

struct PartMesh {
  Part part = Part::face;
  Vertices vertices_mm;
  Vertices normals;  // same rows as vertices_mm
  Triangles triangles;
};

// A sensor's landmark: the vertex of a part that the sensor is glued to.
struct Landmark {
  synth::Sensor sensor = synth::Sensor::tongue_tip;
  Part part = Part::tongue;
  int vertex = 0;
};

struct Head {
  std::string name;                                        // "default", "makehuman"
  std::vector<PartMesh> parts;                             // at most one per Part, in Part order
  std::vector<Landmark> landmarks;                         // one per articulatory sensor
  Eigen::Vector3d jaw_hinge_mm = Eigen::Vector3d::Zero();  // rotation centre of jaw and lower teeth
  Eigen::Vector3d jaw_axis = Eigen::Vector3d::UnitY();     // rotation axis (lateral)

  const PartMesh* find(Part p) const;
  std::size_t vertex_count() const;
};

}  // namespace fayin::mesh
