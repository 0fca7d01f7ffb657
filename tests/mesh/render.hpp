#pragma once
// A tiny software rasterizer for looking at heads in tests: orthographic views, Lambert shading, the
// face blended over the opaque parts, written as PNG (stored deflate, no compression library).
#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "mesh/mesh.hpp"

namespace fayin::testing {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // row-major, top row first
  std::array<std::uint8_t, 3> at(int x, int y) const;
};

// view_dir: direction the camera looks along (e.g. -x looks at the face from the front); up: +z.
// Parts not in `only` (when non-empty) are skipped. mm_per_pixel sets the scale; centre_mm the image centre.
Image render(const mesh::Head& head, const Eigen::Vector3d& view_dir, const Eigen::Vector3d& centre_mm, double mm_per_pixel, int width,
             int height, const std::vector<mesh::Part>& only = {});

void write_png(const Image& image, const std::filesystem::path& path);

}  // namespace fayin::testing
