// A clip's frames, decoded as a viewer decodes them (the head's basis, each frame's drivers and residuals), against
// the deformation they were made from: every decoded vertex is within half a step of its deformed position, the
// parts the drivers predict exactly (face, lips) never send a residual, and the sizes are printed.

#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <vector>

#include "clip_inputs.hpp"
#include "deform/head_frame.hpp"
#include "pipeline/utterance.hpp"
#include "stream/basis.hpp"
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

TEST(StreamedClip, EveryDecodedVertexIsWithinHalfAStepOfTheDeformedOneAndTheFaceAndLipsSendNoResiduals) {
  auto maker = ClipMaker::open(std::filesystem::path(::fayin::testing::build_scratch_dir()) / "fayin_streamed_clip_test.db");
  ASSERT_TRUE(maker) << maker.error();
  ClipRequest request;
  request.text = "zhi1 shi4";
  request.timing = pipeline::TimingSource::table;  // no espeak-ng: the same frames on every machine
  auto made = (*maker)->make(request);
  ASSERT_TRUE(made) << made.error().message;
  const Clip& clip = **made;
  const HeadModel& model = *clip.head;
  // The viewer's basis is the one it fetches: basis.bin read back.
  auto basis = parse_basis(*model.basis_bin);
  ASSERT_TRUE(basis) << basis.error();

  // The clip's deformation again, as ClipMaker makes it (pipeline, then deform_head per frame).
  const std::vector<deform::FrameInput> inputs = clip_inputs(request);
  ASSERT_EQ(inputs.size(), clip.frame_count);

  const StreamLayout& layout = model.layout;
  std::vector<std::uint16_t> residual(std::size_t{layout.vertex_count} * kCodesPerVertex);
  Drivers drivers{};
  std::vector<double> decoded, previous;
  deform::HeadFrame frame;
  double worst_mm = 0.0;
  std::map<mesh::Part, double> worst_of;  // per part
  std::size_t keyframe_bytes = 0, delta_bytes = 0, deltas = 0;
  std::map<mesh::Part, std::size_t> blocks;  // frames that sent a block of the part
  for (std::size_t f = 0; f < clip.frame_count; ++f) {
    deform::deform_head(model.head, model.binding, inputs[f], frame);
    const std::vector<double> position = streamed_positions(frame, layout);
    auto parsed = parse_frame_message(*clip.frames[f]);
    ASSERT_TRUE(parsed) << parsed.error();
    const bool keyframe = parsed->header.keyframe();
    ASSERT_EQ(keyframe, clip.is_keyframe(f));
    (keyframe ? keyframe_bytes : delta_bytes) += clip.frames[f]->size();
    deltas += keyframe ? 0 : 1;
    const auto mask = static_cast<std::uint8_t>(parsed->payload.at(0));
    for (std::size_t k = 0; k < layout.parts.size(); ++k) {
      const StreamPart& p = layout.parts[k];
      if ((mask & (1u << k)) == 0) continue;
      ++blocks[p.part];
      // A delta sends a part only when it changed: one that did not move since the frame before sends nothing.
      if (!keyframe) {
        bool moved = false;
        for (std::size_t i = 3 * std::size_t{p.first_vertex}; i < 3 * std::size_t{p.first_vertex + p.vertex_count}; ++i)
          moved = moved || position[i] != previous[i];
        EXPECT_TRUE(moved) << "frame " << f << ": part " << deform::part_name(p.part) << " did not move yet sent residuals";
      }
    }
    auto ok = decode_payload(parsed->payload, keyframe, layout, residual, drivers);
    ASSERT_TRUE(ok) << ok.error();
    frame_positions(*basis, layout, residual, drivers, parsed->header.jaw_angle_rad, decoded);
    ASSERT_EQ(decoded.size(), position.size());
    for (const StreamPart& p : layout.parts)
      for (std::size_t i = 3 * std::size_t{p.first_vertex}; i < 3 * std::size_t{p.first_vertex + p.vertex_count}; ++i) {
        const double error = std::abs(decoded[i] - position[i]);
        worst_mm = std::max(worst_mm, error);
        worst_of[p.part] = std::max(worst_of[p.part], error);
        ASSERT_LE(error, 0.5 * kViewerStep_mm + 1e-9) << "frame " << f << " vertex " << i / 3 << " axis " << i % 3;
      }
    previous = position;
  }
  // X0 + W·ΔP is the whole deformation of the face and the lips: their residuals are zero in every frame.
  for (mesh::Part p : {mesh::Part::face, mesh::Part::upper_lip, mesh::Part::lower_lip})
    EXPECT_EQ(blocks[p], 0u) << deform::part_name(p) << " sent residuals";
  EXPECT_GT(blocks[mesh::Part::tongue], 0u) << "the tongue's bracing and clamping are beyond W·ΔP";
  // Without residuals they are off only by the float32 rounding of the basis and the drivers: under 0.1 µm.
  for (mesh::Part p : {mesh::Part::face, mesh::Part::upper_lip, mesh::Part::lower_lip})
    EXPECT_LT(worst_of[p], 1e-4) << deform::part_name(p) << " is not its prediction";
  const std::size_t keyframes = clip.frame_count - deltas;
  std::cout << clip.frame_count << " frames, worst decoded-vs-deformed error " << worst_mm << " mm (half a step: " << 0.5 * kViewerStep_mm
            << "); bytes per frame " << (keyframe_bytes + delta_bytes) / clip.frame_count << " (keyframes " << keyframe_bytes / keyframes
            << ", deltas " << delta_bytes / deltas << "); basis " << model.basis_bin->size() << " bytes; frames with a block:";
  for (const auto& [part, n] : blocks) std::cout << " " << deform::part_name(part) << " " << n;
  std::cout << "; worst error per part (mm):";
  for (const auto& [part, e] : worst_of) std::cout << " " << deform::part_name(part) << " " << e;
  std::cout << "\n";
}

// The basis a viewer fetches reads back to the one the server predicts with.
TEST(StreamedClip, TheBasisReadsBackAndMalformedBasesAreRefused) {
  auto maker = ClipMaker::open(std::filesystem::path(::fayin::testing::build_scratch_dir()) / "fayin_streamed_clip_test.db");
  ASSERT_TRUE(maker) << maker.error();
  auto model = (*maker)->head("default");
  ASSERT_TRUE(model) << model.error().message;
  const std::string& bytes = *(*model)->basis_bin;
  auto basis = parse_basis(bytes);
  ASSERT_TRUE(basis) << basis.error();
  const StreamBasis& sent = *(*model)->basis;
  ASSERT_EQ(basis->parts.size(), sent.parts.size());
  for (std::size_t k = 0; k < sent.parts.size(); ++k) {
    EXPECT_EQ(basis->parts[k].rest_mm, sent.parts[k].rest_mm) << "part " << k;
    EXPECT_EQ(basis->parts[k].weight, sent.parts[k].weight) << "part " << k;
    EXPECT_EQ(basis->parts[k].column, sent.parts[k].column) << "part " << k;
    EXPECT_EQ(basis->parts[k].rows, sent.parts[k].rows) << "part " << k;
    EXPECT_EQ(basis->parts[k].control_mm, sent.parts[k].control_mm) << "part " << k;
  }
  EXPECT_EQ(basis->jaw_axis, sent.jaw_axis);
  EXPECT_FALSE(parse_basis(bytes.substr(0, bytes.size() - 1)));
  EXPECT_FALSE(parse_basis(bytes + "x"));
  EXPECT_FALSE(parse_basis("FYBX" + bytes.substr(4)));
}

}  // namespace
}  // namespace fayin::stream
