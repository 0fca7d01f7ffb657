#pragma once
// One frame of the talking head: every part's vertices for one pose of the sensors and one velum elevation.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "deform/head_binding.hpp"
#include "synth/sensors.hpp"
#include "synth/speaker.hpp"
#include "synth/synthesize.hpp"
#include "synth/timeline.hpp"

namespace fayin::deform {

struct FrameInput {
  synth::Pose displacement_mm = synth::Pose::Zero();  // sensor displacements from rest (Trajectories)
  double velum_elevation = 0.0;                       // [0, 1] (velum.hpp)
  double jaw_floor_mm = 0.0;                          // the vowels' jaw opening, >= 0 (jaw.hpp)
  double tongue_bracing = 0.0;                        // [-1, 1] (tongue_sides.hpp)
  double tongue_seal = 0.0;                           // [0, 1] (tongue_sides.hpp)
  double tongue_groove = 0.0;                         // [0, 1] (tongue_sides.hpp)
};

struct HeadFrame {
  std::vector<Points> parts;  // one per head.parts entry: #V by 3, mm
  double jaw_angle_rad = 0.0;
  const mesh::Head* head = nullptr;  // the head the buffers were sized for, and its vertex count
  std::size_t head_vertices = 0;
  std::size_t clamped_vertices = 0;   // tongue vertices projected below the roof in this frame
  std::size_t lifted_vertices = 0;    // tongue vertices lifted above the lower teeth in this frame
  std::size_t braced_vertices = 0;    // tongue side vertices moved by the bracing rule in this frame
  std::uint64_t palate_contacts = 0;  // the EPG electrodes the tongue touches (palate_contact.hpp)
};

// Writes the frame into out, reusing its buffers when out was last written for the same head (a first call
// sizes them; fixed parts are copied then only). Order: jaw angle from the lower lip and the vowels' floor; DFFD parts X0 + W·ΔP;
// jaw and lower teeth rotated; velum bent; tongue sides braced; tongue lifted above the lower teeth, then clamped below the roof
// (the roof wins where the two disagree); then the palate contacts.
void deform_head(const mesh::Head& head, const HeadBinding& binding, const FrameInput& input, HeadFrame& out);

// Whether the vowels' jaw floor (jaw.hpp) enters a clip's frames: for movement synthesized from estimated
// targets (the default speaker's, derived from JD3, whose vowels the floor is), not for a recording or the speaker
// imported from one, whose lower lip, and so its jaw, is measured.
enum class JawFloor { off, vowels };
inline JawFloor jaw_floor_for(synth::Provenance speaker) {
  return speaker == synth::Provenance::estimate ? JawFloor::vowels : JawFloor::off;
}

// The inputs of every frame of a clip: its trajectories' displacements (the lip sensors' closed for b p m by
// close_lips, lips.hpp), the jaw's floor when jaw_floor says so, and the velum and tongue rules over its timeline.
std::vector<FrameInput> frame_inputs(const synth::Trajectories& trajectories, const synth::Timeline& timeline, JawFloor jaw_floor);

}  // namespace fayin::deform
