#include "render/posed_head.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string_view>

#include "mesh/geometry.hpp"
#include "stream/basis.hpp"
#include "stream/frame_codec.hpp"
#include "stream/wire.hpp"

namespace fayin::render {
namespace {

std::vector<float> to_floats(const mesh::Vertices& v) {
  std::vector<float> out(static_cast<std::size_t>(v.rows()) * 3);
  for (Eigen::Index r = 0; r < v.rows(); ++r)
    for (int c = 0; c < 3; ++c) out[static_cast<std::size_t>(r) * 3 + static_cast<std::size_t>(c)] = static_cast<float>(v(r, c));
  return out;
}

// three.js BufferGeometry.computeVertexNormals: the sum of the (area-weighted) face normals around each vertex.
std::vector<float> area_weighted_normals(const std::vector<float>& p, const mesh::Triangles& triangles) {
  std::vector<float> n(p.size(), 0.0f);
  const auto at = [&](int v) {
    return Eigen::Vector3f(p[3 * static_cast<std::size_t>(v)], p[3 * static_cast<std::size_t>(v) + 1],
                           p[3 * static_cast<std::size_t>(v) + 2]);
  };
  for (Eigen::Index t = 0; t < triangles.rows(); ++t) {
    const int a = triangles(t, 0), b = triangles(t, 1), c = triangles(t, 2);
    const Eigen::Vector3f face = (at(b) - at(a)).cross(at(c) - at(a));
    for (int v : {a, b, c})
      for (int k = 0; k < 3; ++k) n[3 * static_cast<std::size_t>(v) + static_cast<std::size_t>(k)] += face[k];
  }
  for (std::size_t v = 0; v < n.size(); v += 3) {
    const float length = std::sqrt(n[v] * n[v] + n[v + 1] * n[v + 1] + n[v + 2] * n[v + 2]);
    if (length > 0.0f)
      for (std::size_t k = 0; k < 3; ++k) n[v + k] /= length;
  }
  return n;
}

bool is_rigid(const stream::StreamLayout& layout, mesh::Part part) {
  return std::ranges::find(layout.rigid_parts, part) != layout.rigid_parts.end();
}

}  // namespace

std::expected<DecodedFrame, std::string> decode_frame(const stream::Clip& clip, std::size_t frame) {
  if (frame >= clip.frames.size())
    return std::unexpected("frame " + std::to_string(frame) + ": the clip has " + std::to_string(clip.frames.size()) + " frames");
  if (frame >= clip.frames_made()) return std::unexpected("frame " + std::to_string(frame) + ": not made yet (Clip::wait_complete)");
  const std::uint32_t vertex_count = clip.head->layout.vertex_count;
  DecodedFrame out;
  std::vector<std::uint16_t> residual(std::size_t{vertex_count} * stream::kCodesPerVertex, 0);
  stream::Drivers drivers{};
  // Deltas chain: decode from the keyframe at or before the frame, as a viewer that seeks does.
  for (std::size_t f = clip.keyframe_before(frame); f <= frame; ++f) {
    const std::string where = "frame " + std::to_string(f) + ": ";
    auto parsed = stream::parse_frame_message(*clip.frames[f]);
    if (!parsed) return std::unexpected(where + parsed.error());
    if (parsed->header.vertex_count != vertex_count)
      return std::unexpected(where + std::to_string(parsed->header.vertex_count) + " vertices, the layout has " +
                             std::to_string(vertex_count));
    auto decoded = stream::decode_payload(parsed->payload, parsed->header.keyframe(), clip.head->layout, residual, drivers);
    if (!decoded) return std::unexpected(where + decoded.error());
    out.jaw_angle_rad = parsed->header.jaw_angle_rad;
    out.time_us = parsed->header.time_us;
  }
  stream::frame_positions(*clip.head->basis, clip.head->layout, residual, drivers, out.jaw_angle_rad, out.positions_mm);
  return out;
}

std::size_t frame_at(const stream::Clip& clip, double t_s) {
  if (clip.frames.empty()) return 0;
  const double f = std::round(std::max(0.0, t_s) * clip.request.fps);
  return std::min(static_cast<std::size_t>(f), clip.frames.size() - 1);
}

std::vector<PosedPart> pose_head(const stream::HeadModel& model, const DecodedFrame& frame) {
  const mesh::Head& head = model.head;
  const stream::StreamLayout& layout = model.layout;
  std::vector<PosedPart> out(head.parts.size());
  std::vector<bool> streamed(head.parts.size(), false);
  for (const stream::StreamPart& s : layout.parts) {
    PosedPart& p = out[s.head_index];
    p.positions_mm.resize(std::size_t{s.vertex_count} * 3);
    for (std::size_t k = 0; k < p.positions_mm.size(); ++k)
      p.positions_mm[k] = static_cast<float>(frame.positions_mm[std::size_t{s.first_vertex} * 3 + k]);
    p.normals = area_weighted_normals(p.positions_mm, head.parts[s.head_index].triangles);
    streamed[s.head_index] = true;
  }
  // The jaw and lower teeth: rest pose turned right-handed about the hinge axis (head_view.js setJawAngle).
  const Eigen::Matrix3d rotation = Eigen::AngleAxisd(frame.jaw_angle_rad, head.jaw_axis.normalized()).toRotationMatrix();
  for (std::size_t i = 0; i < head.parts.size(); ++i) {
    if (streamed[i]) continue;
    const mesh::PartMesh& m = head.parts[i];
    const mesh::Vertices normals = m.normals.rows() == m.vertices_mm.rows() ? m.normals : mesh::vertex_normals(m.vertices_mm, m.triangles);
    if (!is_rigid(layout, m.part)) {
      out[i] = {to_floats(m.vertices_mm), to_floats(normals)};
      continue;
    }
    mesh::Vertices moved = m.vertices_mm;
    for (Eigen::Index r = 0; r < moved.rows(); ++r)
      moved.row(r) = (rotation * (m.vertices_mm.row(r).transpose() - head.jaw_hinge_mm) + head.jaw_hinge_mm).transpose();
    const mesh::Vertices turned = (normals * rotation.transpose()).eval();
    out[i] = {to_floats(moved), to_floats(turned)};
  }
  return out;
}

}  // namespace fayin::render
