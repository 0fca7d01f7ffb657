// A clip's frames, decoded as a viewer decodes them, against the deformation they were made from: every code is
// the deformed position's on the viewer-precision grid (so a decoded vertex is within half a step of it), and a
// vertex that did not move since the frame before is sent a zero delta.

#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <vector>

#include "deform/head_frame.hpp"
#include "pipeline/utterance.hpp"
#include "store/default_speaker.hpp"
#include "stream/clip_maker.hpp"
#include "stream/frame_codec.hpp"
#include "stream/quantize.hpp"
#include "stream/wire.hpp"
#include "support/paths.hpp"

namespace fayin::stream {
namespace {

// The deformed positions of a frame's streamed vertices in layout order, #V by 3 (row-major).
std::vector<double> streamed_positions(const deform::HeadFrame& frame, const StreamLayout& layout) {
  std::vector<double> out;
  out.reserve(std::size_t{layout.vertex_count} * 3);
  for (const StreamPart& p : layout.parts) {
    const deform::Points& v = frame.parts[p.head_index];
    for (Eigen::Index r = 0; r < v.rows(); ++r)
      for (int axis = 0; axis < 3; ++axis) out.push_back(v(r, axis));
  }
  return out;
}

bool same_position(const std::vector<double>& a, const std::vector<double>& b, std::size_t vertex) {
  for (std::size_t k = 3 * vertex; k < 3 * vertex + 3; ++k)
    if (a[k] != b[k]) return false;
  return true;
}

TEST(StreamedClip, EveryCodeIsTheDeformedPositionsAndAStillVertexGetsAZeroDelta) {
  auto maker = ClipMaker::open(std::filesystem::path(::fayin::testing::build_scratch_dir()) / "fayin_still_vertices_test.db");
  ASSERT_TRUE(maker) << maker.error();
  ClipRequest request;
  request.text = "zhi1 shi4";
  request.timing = pipeline::TimingSource::table;  // no espeak-ng: the same frames on every machine
  auto made = (*maker)->make(request);
  ASSERT_TRUE(made) << made.error().message;
  const Clip& clip = **made;
  const HeadModel& model = *clip.head;

  // The clip's deformation again, as ClipMaker makes it (pipeline, then deform_head per frame).
  auto speaker = store::default_speaker();
  ASSERT_TRUE(speaker) << speaker.error().message;
  pipeline::UtteranceRequest u;
  u.text = request.text;
  u.timing = request.timing;
  u.synthesis.fps = request.fps;
  auto utterance = pipeline::synthesize_utterance(u, *speaker);
  ASSERT_TRUE(utterance) << utterance.error().message;
  const std::vector<deform::FrameInput> inputs = deform::frame_inputs(utterance->trajectories, utterance->timeline);
  ASSERT_EQ(inputs.size(), clip.frame_count);

  const StreamLayout& layout = model.layout;
  const std::size_t n = layout.vertex_count;
  const std::size_t face = layout.parts.at(0).vertex_count;
  ASSERT_EQ(layout.parts.at(0).part, mesh::Part::face);
  std::vector<std::uint16_t> codes(n * kCodesPerVertex), expected, raw(n * kCodesPerVertex);
  std::vector<double> previous;
  deform::HeadFrame frame;
  double worst_mm = 0.0;
  std::size_t keyframe_bytes = 0, delta_bytes = 0, deltas = 0, still_total = 0, zero_total = 0;
  for (std::size_t f = 0; f < clip.frame_count; ++f) {
    deform::deform_head(model.head, model.binding, inputs[f], frame);
    quantize_frame(frame, layout, expected);
    const std::vector<double> position = streamed_positions(frame, layout);
    auto parsed = parse_frame_message(*clip.frames[f]);
    ASSERT_TRUE(parsed) << parsed.error();
    const bool keyframe = parsed->header.keyframe();
    ASSERT_EQ(keyframe, clip.is_keyframe(f));
    (keyframe ? keyframe_bytes : delta_bytes) += clip.frames[f]->size();
    if (!keyframe) {
      ++deltas;
      // The delta's own values (biased) before they are applied: a still vertex's are kDeltaBias on every axis.
      ASSERT_TRUE(decode_keyframe(parsed->payload, raw));
      std::size_t still = 0, still_face = 0;
      for (std::size_t v = 0; v < n; ++v) {
        const auto* d = &raw[v * kCodesPerVertex];
        zero_total += d[0] == kDeltaBias && d[1] == kDeltaBias && d[2] == kDeltaBias ? 1 : 0;
        if (!same_position(position, previous, v)) continue;
        ++still;
        still_face += v < face ? 1 : 0;
        for (std::size_t a = 0; a < 3; ++a)
          ASSERT_EQ(raw[v * kCodesPerVertex + a], kDeltaBias) << "frame " << f << " vertex " << v << " did not move, axis " << a;
      }
      // The face away from the mouth does not move: 4,192 of its 5,377 vertices in no frame of this clip (the
      // rest follow the lips and the jaw).
      EXPECT_GE(2 * still_face, face) << "frame " << f << ": " << still_face << " of the face's " << face << " vertices still";
      still_total += still;
      if (f == 1) std::cout << "frame 1: " << still << " of " << n << " vertices still, " << still_face << " of them the face's\n";
    }
    auto ok = keyframe ? decode_keyframe(parsed->payload, codes) : apply_delta(parsed->payload, codes);
    ASSERT_TRUE(ok) << ok.error();
    ASSERT_EQ(codes, expected) << "frame " << f << ": the decoded codes are not the deformed positions' codes";
    for (std::size_t v = 0; v < n; ++v)
      for (std::size_t a = 0; a < 3; ++a) {
        const double error = std::abs(dequantize(codes[v * kCodesPerVertex + a], layout.box, static_cast<int>(a)) - position[3 * v + a]);
        worst_mm = std::max(worst_mm, error);
      }
    previous = position;
  }
  // Rounding to the grid: half a step (1e-9 mm for the arithmetic of min + step x code).
  EXPECT_LE(worst_mm, 0.5 * kViewerStep_mm + 1e-9);
  const std::size_t keyframes = clip.frame_count - deltas;
  std::cout << clip.frame_count << " frames, worst decoded-vs-deformed error " << worst_mm << " mm (half a step: " << 0.5 * kViewerStep_mm
            << "); bytes per frame " << (keyframe_bytes + delta_bytes) / clip.frame_count << " (keyframes " << keyframe_bytes / keyframes
            << ", deltas " << delta_bytes / deltas << "); of the deltas' vertices "
            << 100.0 * static_cast<double>(still_total) / static_cast<double>(deltas * n) << " % still, "
            << 100.0 * static_cast<double>(zero_total) / static_cast<double>(deltas * n) << " % a zero delta\n";
}

}  // namespace
}  // namespace fayin::stream
