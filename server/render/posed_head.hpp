#pragma once
// A clip's frame as the browser draws it: the frame's wire message decoded (the keyframe at or before it and
// every delta up to it, stream/frame_codec.hpp), its drivers and residuals made into the streamed parts'
// positions (stream/basis.hpp frame_positions), the jaw and lower teeth turned by the frame's jaw angle about the hinge, every other part
// at rest; normals as three.js computes them (area-weighted from the triangles) for the parts that moved.
#include <cstddef>
#include <cstdint>
#include <expected>
#include <string>
#include <vector>

#include "stream/clip.hpp"

namespace fayin::render {

struct DecodedFrame {
  std::vector<double> positions_mm;  // layout.vertex_count x 3, the streamed vertices in layout order
  float jaw_angle_rad = 0.0f;
  std::uint32_t time_us = 0;
};

// Errors name the frame and the problem: "frame 12: payload holds 100 vertices, the layout 25000".
std::expected<DecodedFrame, std::string> decode_frame(const stream::Clip& clip, std::size_t frame);

// The nearest frame to t_s (seconds of clip time), clamped to the clip's frames.
std::size_t frame_at(const stream::Clip& clip, double t_s);

struct PosedPart {
  std::vector<float> positions_mm;  // #V x 3
  std::vector<float> normals;       // #V x 3, unit
};

// One PosedPart per head part, in head.parts order.
std::vector<PosedPart> pose_head(const stream::HeadModel& model, const DecodedFrame& frame);

}  // namespace fayin::render
