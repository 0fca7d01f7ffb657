#pragma once
// A head ready to stream: the procedural default head placed on one speaker's rest pose, bound for
// deformation once, with the layout of its streamed vertices and its rest .glb (fetched once by every
// browser). Heads are named by their speaker: GET /api/v1/heads/default.glb is the default speaker's head.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "deform/head_binding.hpp"
#include "deform/head_frame.hpp"
#include "mesh/mesh.hpp"
#include "stream/quantize.hpp"

namespace fayin::stream {

// A part whose vertices every frame carries (face, lips, tongue, velum: everything that moves and is not
// rigid). The jaw and lower teeth are rigid: a frame carries their angle, not their vertices.
struct StreamPart {
  mesh::Part part = mesh::Part::face;
  std::size_t head_index = 0;      // index into Head::parts
  std::uint32_t first_vertex = 0;  // of the part's vertices in the frame's vertex order
  std::uint32_t vertex_count = 0;
};

struct StreamLayout {
  std::vector<StreamPart> parts;        // in head part order
  std::vector<mesh::Part> rigid_parts;  // turned by the frame's jaw angle about the head's hinge
  std::uint32_t vertex_count = 0;       // of one frame
  QuantizationBox box;
};

StreamLayout stream_layout(const mesh::Head& head, const deform::HeadBinding& binding);

// The frame's streamed vertices as 16-bit codes, 4 per vertex (x, y, z, 0), in layout order.
void quantize_frame(const deform::HeadFrame& frame, const StreamLayout& layout, std::vector<std::uint16_t>& codes);

struct StreamBasis;  // basis.hpp

struct HeadModel {
  std::string id;               // the speaker's id
  std::uint64_t rest_hash = 0;  // of the speaker's rest pose, which shapes the head
  mesh::Head head;
  deform::HeadBinding binding;
  StreamLayout layout;
  std::shared_ptr<const std::string> glb;        // mesh::write_glb(head)
  std::shared_ptr<const StreamBasis> basis;      // what frames are rebuilt in (basis.hpp)
  std::shared_ptr<const std::string> basis_bin;  // basis_bytes(*basis), GET /api/v1/heads/{id}/basis.bin
  // 16 hex digits of a 64-bit FNV-1a hash of basis_bin: the basis link's ?v=, so that a browser's cached basis
  // (Cache-Control: max-age) of an older server's head is never combined with this server's frames.
  std::string basis_version;
};

}  // namespace fayin::stream
