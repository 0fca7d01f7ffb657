#pragma once
// A viewer's decoding of streamed frames (docs/streaming.md, version 3) from what a browser gets: the clip's
// layout JSON, the head's basis.bin and the frame messages; each frame's streamed positions (#V x 3 mm, layout
// order), as the browser's frame decoder computes them.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "stream/basis.hpp"
#include "stream/frame_codec.hpp"
#include "stream/wire.hpp"

namespace fayin::testing {

inline stream::StreamLayout layout_of(const nlohmann::json& layout) {
  stream::StreamLayout out;
  out.vertex_count = layout["vertex_count"];
  for (const nlohmann::json& p : layout["parts"]) {
    stream::StreamPart s;
    s.first_vertex = p["first_vertex"];
    s.vertex_count = p["vertex_count"];
    out.parts.push_back(s);
  }
  for (int a = 0; a < 3; ++a) {
    out.box.min_mm[a] = layout["box"]["min_mm"][a];
    out.box.step_mm[a] = layout["box"]["step_mm"][a];
  }
  return out;
}

// Fails the test (and returns fewer frames) on a frame that does not decode.
inline std::vector<std::vector<double>> decoded_positions(const nlohmann::json& layout_json, const std::string& basis_bin,
                                                          const std::vector<std::string>& frames) {
  std::vector<std::vector<double>> out;
  auto basis = stream::parse_basis(basis_bin);
  EXPECT_TRUE(basis) << basis.error();
  if (!basis) return out;
  const stream::StreamLayout layout = layout_of(layout_json);
  std::vector<std::uint16_t> residual(std::size_t{layout.vertex_count} * stream::kCodesPerVertex);
  stream::Drivers drivers{};
  for (std::size_t f = 0; f < frames.size(); ++f) {
    auto parsed = stream::parse_frame_message(frames[f]);
    EXPECT_TRUE(parsed) << "frame " << f << ": " << parsed.error();
    if (!parsed) return out;
    auto ok = stream::decode_payload(parsed->payload, parsed->header.keyframe(), layout, residual, drivers);
    EXPECT_TRUE(ok) << "frame " << f << ": " << ok.error();
    if (!ok) return out;
    stream::frame_positions(*basis, layout, residual, drivers, parsed->header.jaw_angle_rad, out.emplace_back());
  }
  return out;
}

}  // namespace fayin::testing
