#include "deform/head_binding.hpp"

#include <cmath>

#include "deform/weights_cache.hpp"

namespace fayin::deform {

std::size_t HeadBinding::failed_coordinates() const {
  std::size_t n = 0;
  for (const PartBinding& p : parts) n += p.weights.barycentric_count + p.weights.nearest_count;
  return n;
}

std::size_t HeadBinding::cache_hits() const {
  std::size_t n = 0;
  for (const PartBinding& p : parts) n += p.from_cache ? 1 : 0;
  return n;
}

std::expected<HeadBinding, BindError> bind_head(const mesh::Head& head, const BindOptions& options) {
  HeadBinding binding;
  binding.jaw = jaw_rig(head);
  if (const mesh::PartMesh* velum = head.find(mesh::Part::velum)) binding.velum = velum_rig(*velum);
  binding.roof = roof_field(head);
  binding.lower_teeth = lower_teeth_floor(head);
  binding.epg = epg_layout(head, binding.roof);

  for (const mesh::PartMesh& part : head.parts) {
    PartBinding pb;
    pb.part = part.part;
    pb.motion = part_motion(part.part);
    if (part.vertices_mm.rows() > 0 && !part.vertices_mm.allFinite())
      return std::unexpected(BindError{"deform: " + std::string(part_name(part.part)) + ": a vertex is not finite"});
    if (pb.motion == Motion::dffd) {
      auto controls = part_controls(head, part);
      if (!controls) return std::unexpected(BindError{controls.error().message});
      pb.controls = std::move(*controls);
      pb.cache_key = weights_key(part, pb.controls);
      const auto rows = static_cast<int>(part.vertices_mm.rows());
      const auto cols = static_cast<int>(pb.controls.rest_mm.rows());
      if (options.cache != nullptr) {
        auto cached = options.cache->load(pb.cache_key, rows, cols);
        if (!cached) return std::unexpected(BindError{cached.error().message});
        if (*cached) {
          pb.weights = std::move(**cached);
          pb.from_cache = true;
        }
      }
      if (!pb.from_cache) {
        const std::string_view name = part_name(part.part);
        Progress progress;
        if (options.progress) progress = [&](std::size_t done, std::size_t total) { options.progress(name, done, total); };
        auto w = sibson_weights(pb.controls.rest_mm, part.vertices_mm, progress);
        if (!w) return std::unexpected(BindError{std::string(name) + ": " + w.error().message});
        pb.weights = std::move(*w);
        if (options.cache != nullptr)
          if (auto saved = options.cache->save(pb.cache_key, part.part, pb.weights); !saved)
            return std::unexpected(BindError{saved.error().message});
      }
    }
    if (pb.motion == Motion::dffd) pb.drive = drive_weights(pb.weights.weights, pb.controls);
    if (part.part == mesh::Part::tongue) {
      if (pb.motion == Motion::dffd) binding.tongue_sides = side_rig(head, binding.roof, binding.epg, pb.drive.rows);
      binding.tongue_roof_rest_limit_mm = roof_rest_limits(binding.roof, part.vertices_mm);
      for (double a : binding.tongue_roof_rest_limit_mm) binding.tongue_rest_overlaps += std::isfinite(a) ? 1 : 0;
      binding.tongue_lower_teeth_cap_mm = lower_teeth_lift_caps(binding.lower_teeth, part.vertices_mm);
      for (double c : binding.tongue_lower_teeth_cap_mm) binding.tongue_lower_teeth_rest_overlaps += std::isinf(c) && c < 0 ? 1 : 0;
    }
    binding.parts.push_back(std::move(pb));
  }
  return binding;
}

}  // namespace fayin::deform
