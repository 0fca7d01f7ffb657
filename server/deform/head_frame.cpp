#include "deform/head_frame.hpp"

#include "deform/dffd.hpp"
#include "deform/lips.hpp"

namespace fayin::deform {

void deform_head(const mesh::Head& head, const HeadBinding& binding, const FrameInput& input, HeadFrame& out) {
  const bool fresh = out.head != &head || out.head_vertices != head.vertex_count() || out.parts.size() != head.parts.size();
  if (fresh) {
    out.parts.clear();
    for (const mesh::PartMesh& p : head.parts) out.parts.push_back(p.vertices_mm);
    out.head = &head;
    out.head_vertices = head.vertex_count();
  }
  const auto lower_lip = static_cast<Eigen::Index>(synth::Sensor::lower_lip);
  out.jaw_angle_rad = jaw_angle_rad(binding.jaw, input.displacement_mm(lower_lip, 2), input.jaw_floor_mm);
  const Eigen::Matrix3d jaw = axis_rotation(binding.jaw.axis, out.jaw_angle_rad);
  out.clamped_vertices = 0;
  out.lifted_vertices = 0;
  out.braced_vertices = 0;
  out.palate_contacts = 0;

  thread_local Points control_dp;
  for (std::size_t i = 0; i < head.parts.size(); ++i) {
    const mesh::PartMesh& part = head.parts[i];
    const PartBinding& pb = binding.parts[i];
    Points& x = out.parts[i];
    switch (pb.motion) {
      case Motion::dffd:
        control_displacements(pb.controls, input.displacement_mm, jaw, binding.jaw.hinge_mm, control_dp);
        apply_drive(pb.drive, part.vertices_mm, control_dp, x);
        break;
      case Motion::fixed:
        if (fresh) x = part.vertices_mm;
        break;
      case Motion::jaw:
        x = part.vertices_mm;
        add_rotation(jaw, binding.jaw.hinge_mm, part.vertices_mm, x);
        break;
      case Motion::velum: bend_velum(binding.velum, part.vertices_mm, input.velum_elevation, x); break;
    }
    // Only moved vertices can enter the teeth or cross the roof (at rest none does beyond its rest overlap).
    if (part.part == mesh::Part::tongue && pb.motion == Motion::dffd) {
      out.braced_vertices = brace_sides(binding.tongue_sides, input.tongue_bracing, input.tongue_seal, x);
      out.lifted_vertices =
          lift_above_lower_teeth(binding.lower_teeth, binding.tongue_lower_teeth_cap_mm, pb.drive.rows, jaw, binding.jaw.hinge_mm, x);
      out.clamped_vertices = clamp_below_roof(binding.roof, binding.tongue_roof_rest_limit_mm, pb.drive.rows, x, input.tongue_groove);
      out.palate_contacts = palate_contacts(binding.epg, binding.roof, x);
    }
  }
}

std::vector<FrameInput> frame_inputs(const synth::Trajectories& trajectories, const synth::Timeline& timeline, JawFloor jaw_floor) {
  std::vector<FrameInput> inputs(trajectories.frame_count());
  for (std::size_t f = 0; f < inputs.size(); ++f) {
    inputs[f].displacement_mm = trajectories.displacement_mm[f];
    close_lips(inputs[f].displacement_mm, lip_closure(timeline, trajectories.time_s[f]));
    inputs[f].velum_elevation = velum_elevation(timeline, trajectories.time_s[f]);
    if (jaw_floor == JawFloor::vowels) inputs[f].jaw_floor_mm = jaw_floor_mm(timeline, trajectories.time_s[f]);
    inputs[f].tongue_bracing = tongue_bracing(timeline, trajectories.time_s[f]);
    inputs[f].tongue_seal = tongue_seal(timeline, trajectories.time_s[f]);
    inputs[f].tongue_groove = tongue_groove(timeline, trajectories.time_s[f]);
  }
  return inputs;
}

}  // namespace fayin::deform
