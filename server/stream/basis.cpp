#include "stream/basis.hpp"

#include "stream/frame_codec.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>

namespace fayin::stream {
namespace {

double f32(double v) { return static_cast<double>(static_cast<float>(v)); }

template <class T>
void put(std::string& out, T value) {
  const auto at = out.size();
  out.resize(at + sizeof value);
  std::memcpy(out.data() + at, &value, sizeof value);
}

// The rotation by angle about the unit axis (Rodrigues), as the viewer computes it.
Eigen::Matrix3d rotation(const Eigen::Vector3d& axis, double angle_rad) {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad), t = 1.0 - c;
  const double x = axis.x(), y = axis.y(), z = axis.z();
  Eigen::Matrix3d r;
  r << t * x * x + c, t * x * y - s * z, t * x * z + s * y,  //
      t * x * y + s * z, t * y * y + c, t * y * z - s * x,   //
      t * x * z - s * y, t * y * z + s * x, t * z * z + c;
  return r;
}

// Reads little-endian values from the front of a byte string; ok() turns false for good at the first read past its end.
struct Reader {
  std::string_view in;
  std::size_t at = 0;
  bool failed = false;
  template <class T>
  T get() {
    T value{};
    if (failed || in.size() - at < sizeof value) {
      failed = true;
      return value;
    }
    std::memcpy(&value, in.data() + at, sizeof value);
    at += sizeof value;
    return value;
  }
  bool ok() const { return !failed; }
};

// Limits of what parse_basis accepts: more than any head has (12,353 streamed vertices, 141 drive controls).
constexpr std::uint32_t kMaxBasisVertices = 1u << 20;
constexpr std::uint32_t kMaxBasisWeights = 1u << 24;

}  // namespace

StreamBasis stream_basis(const mesh::Head& head, const deform::HeadBinding& binding, const StreamLayout& layout) {
  StreamBasis basis;
  basis.jaw_hinge_mm = binding.jaw.hinge_mm.unaryExpr(&f32);
  basis.jaw_axis = binding.jaw.axis.unaryExpr(&f32);
  for (const StreamPart& s : layout.parts) {
    const mesh::PartMesh& mesh_part = head.parts[s.head_index];
    const deform::PartBinding& pb = binding.parts[s.head_index];
    BasisPart& part = basis.parts.emplace_back();
    for (Eigen::Index r = 0; r < mesh_part.vertices_mm.rows(); ++r)
      for (int a = 0; a < 3; ++a) part.rest_mm.push_back(f32(mesh_part.vertices_mm(r, a)));
    part.dffd = pb.motion == deform::Motion::dffd;
    part.predicted_exactly = part.dffd && s.part != mesh::Part::tongue;
    part.row_start.push_back(0);
    if (!part.dffd) continue;
    const deform::DriveWeights& drive = pb.drive;
    for (const int c : drive.controls) {
      const auto k = static_cast<std::size_t>(c);
      switch (pb.controls.rig[k]) {
        case deform::Rig::sensor: part.rig.push_back(BasisRig::sensor); break;
        case deform::Rig::apex: part.rig.push_back(BasisRig::apex); break;
        case deform::Rig::jaw: part.rig.push_back(BasisRig::jaw); break;
        case deform::Rig::fixed:
          assert(false && "a drive has no fixed control");
          part.rig.push_back(BasisRig::jaw);
          break;
      }
      part.sensor.push_back(pb.controls.rig[k] == deform::Rig::sensor ? static_cast<std::uint8_t>(pb.controls.sensor[k]) : 0);
      for (int a = 0; a < 3; ++a) part.control_mm.push_back(f32(pb.controls.rest_mm(c, a)));
    }
    for (Eigen::Index k = 0; k < drive.weights.outerSize(); ++k) {
      part.rows.push_back(static_cast<std::uint32_t>(drive.rows[static_cast<std::size_t>(k)]));
      for (deform::Weights::InnerIterator it(drive.weights, k); it; ++it) {
        part.column.push_back(static_cast<std::uint16_t>(it.col()));
        part.weight.push_back(f32(it.value()));
      }
      part.row_start.push_back(static_cast<std::uint32_t>(part.weight.size()));
    }
  }
  return basis;
}

std::string basis_bytes(const StreamBasis& basis) {
  std::string out("FYBS");
  put<std::uint8_t>(out, 1);  // basis version
  put<std::uint8_t>(out, static_cast<std::uint8_t>(kDriverCount));
  put<std::uint16_t>(out, static_cast<std::uint16_t>(basis.parts.size()));
  for (int a = 0; a < 3; ++a) put<float>(out, static_cast<float>(basis.jaw_hinge_mm[a]));
  for (int a = 0; a < 3; ++a) put<float>(out, static_cast<float>(basis.jaw_axis[a]));
  for (const BasisPart& p : basis.parts) {
    put<std::uint32_t>(out, static_cast<std::uint32_t>(p.rest_mm.size() / 3));
    put<std::uint8_t>(out, p.dffd ? 1 : 0);
    put<std::uint8_t>(out, 0);
    put<std::uint16_t>(out, static_cast<std::uint16_t>(p.rig.size()));
    put<std::uint32_t>(out, static_cast<std::uint32_t>(p.rows.size()));
    put<std::uint32_t>(out, static_cast<std::uint32_t>(p.weight.size()));
    for (double v : p.rest_mm) put<float>(out, static_cast<float>(v));
    for (std::size_t c = 0; c < p.rig.size(); ++c) {
      put<std::uint8_t>(out, static_cast<std::uint8_t>(p.rig[c]));
      put<std::uint8_t>(out, p.sensor[c]);
      put<std::uint16_t>(out, 0);
      for (int a = 0; a < 3; ++a) put<float>(out, static_cast<float>(p.control_mm[3 * c + static_cast<std::size_t>(a)]));
    }
    for (std::uint32_t r : p.rows) put<std::uint32_t>(out, r);
    for (std::uint32_t s : p.row_start) put<std::uint32_t>(out, s);
    for (std::uint16_t c : p.column) put<std::uint16_t>(out, c);
    if (p.column.size() % 2 != 0) put<std::uint16_t>(out, 0);  // the weights start 4-byte aligned
    for (double w : p.weight) put<float>(out, static_cast<float>(w));
  }
  return out;
}

std::expected<StreamBasis, std::string> parse_basis(std::string_view bytes) {
  Reader r{bytes};
  if (bytes.substr(0, 4) != "FYBS") return std::unexpected("basis: bad magic");
  r.at = 4;
  if (const auto version = r.get<std::uint8_t>(); version != 1) return std::unexpected("basis: version " + std::to_string(version));
  if (r.get<std::uint8_t>() != kDriverCount) return std::unexpected("basis: driver count is not " + std::to_string(kDriverCount));
  const auto parts = r.get<std::uint16_t>();
  StreamBasis basis;
  for (int a = 0; a < 3; ++a) basis.jaw_hinge_mm[a] = r.get<float>();
  for (int a = 0; a < 3; ++a) basis.jaw_axis[a] = r.get<float>();
  for (std::uint16_t k = 0; k < parts && r.ok(); ++k) {
    BasisPart& p = basis.parts.emplace_back();
    const auto vertices = r.get<std::uint32_t>();
    p.dffd = r.get<std::uint8_t>() == 1;
    r.get<std::uint8_t>();
    const auto controls = r.get<std::uint16_t>();
    const auto rows = r.get<std::uint32_t>();
    const auto weights = r.get<std::uint32_t>();
    if (vertices > kMaxBasisVertices || rows > vertices || weights > kMaxBasisWeights)
      return std::unexpected("basis: part " + std::to_string(k) + " is larger than any head");
    for (std::size_t i = 0; i < 3 * std::size_t{vertices} && r.ok(); ++i) p.rest_mm.push_back(r.get<float>());
    for (std::uint16_t c = 0; c < controls && r.ok(); ++c) {
      const auto rig = r.get<std::uint8_t>();
      if (rig > static_cast<std::uint8_t>(BasisRig::jaw)) return std::unexpected("basis: part " + std::to_string(k) + ": unknown rig");
      p.rig.push_back(static_cast<BasisRig>(rig));
      const auto sensor = r.get<std::uint8_t>();
      if (sensor >= synth::kSensorCount) return std::unexpected("basis: part " + std::to_string(k) + ": unknown sensor");
      p.sensor.push_back(sensor);
      r.get<std::uint16_t>();
      for (int a = 0; a < 3; ++a) p.control_mm.push_back(r.get<float>());
    }
    for (std::uint32_t i = 0; i < rows && r.ok(); ++i) {
      p.rows.push_back(r.get<std::uint32_t>());
      if (p.rows.back() >= vertices) return std::unexpected("basis: part " + std::to_string(k) + ": a row past its vertices");
    }
    for (std::uint32_t i = 0; i <= rows && r.ok(); ++i) {
      p.row_start.push_back(r.get<std::uint32_t>());
      if (p.row_start.back() > weights || (i > 0 && p.row_start.back() < p.row_start[i - 1]))
        return std::unexpected("basis: part " + std::to_string(k) + ": row starts out of order");
    }
    if (r.ok() && p.row_start.back() != weights)
      return std::unexpected("basis: part " + std::to_string(k) + ": row starts do not end at the weights");
    for (std::uint32_t i = 0; i < weights && r.ok(); ++i) {
      p.column.push_back(r.get<std::uint16_t>());
      if (p.column.back() >= controls) return std::unexpected("basis: part " + std::to_string(k) + ": a weight of no control");
    }
    if (weights % 2 != 0) r.get<std::uint16_t>();
    for (std::uint32_t i = 0; i < weights && r.ok(); ++i) p.weight.push_back(r.get<float>());
  }
  if (!r.ok()) return std::unexpected("basis: " + std::to_string(bytes.size()) + " bytes end inside the basis");
  if (r.at != bytes.size()) return std::unexpected("basis: " + std::to_string(bytes.size() - r.at) + " bytes after the last part");
  return basis;
}

Drivers frame_drivers(const deform::HeadBinding& binding, const deform::FrameInput& input) {
  Drivers d{};
  for (int s = 0; s < synth::kSensorCount; ++s)
    for (int a = 0; a < 3; ++a) d[static_cast<std::size_t>(3 * s + a)] = static_cast<float>(input.displacement_mm(s, a));
  for (const deform::PartBinding& pb : binding.parts) {
    if (pb.part != mesh::Part::tongue || pb.motion != deform::Motion::dffd) continue;
    const auto tip = static_cast<int>(synth::Sensor::tongue_tip), body = static_cast<int>(synth::Sensor::tongue_body);
    const Eigen::Vector3d apex = deform::tongue_apex_displacement(pb.controls, input.displacement_mm.row(tip).transpose(),
                                                                  input.displacement_mm.row(body).transpose());
    for (int a = 0; a < 3; ++a) d[3 * synth::kSensorCount + static_cast<std::size_t>(a)] = static_cast<float>(apex[a]);
  }
  return d;
}

void predict_part(const BasisPart& part, const StreamBasis& basis, const Drivers& drivers, float jaw_angle_rad,
                  std::vector<double>& out_mm) {
  out_mm = part.rest_mm;
  if (!part.dffd) return;
  const Eigen::Matrix3d delta = rotation(basis.jaw_axis, jaw_angle_rad) - Eigen::Matrix3d::Identity();
  std::vector<double> dp(part.rig.size() * 3);
  for (std::size_t c = 0; c < part.rig.size(); ++c) {
    double* out = &dp[3 * c];
    switch (part.rig[c]) {
      case BasisRig::sensor:
        for (std::size_t a = 0; a < 3; ++a) out[a] = drivers[3 * std::size_t{part.sensor[c]} + a];
        break;
      case BasisRig::apex:
        for (std::size_t a = 0; a < 3; ++a) out[a] = drivers[3 * synth::kSensorCount + a];
        break;
      case BasisRig::jaw: {
        const Eigen::Vector3d p(part.control_mm[3 * c] - basis.jaw_hinge_mm.x(), part.control_mm[3 * c + 1] - basis.jaw_hinge_mm.y(),
                                part.control_mm[3 * c + 2] - basis.jaw_hinge_mm.z());
        const Eigen::Vector3d moved = delta * p;
        for (int a = 0; a < 3; ++a) out[a] = moved[a];
        break;
      }
    }
  }
  for (std::size_t k = 0; k < part.rows.size(); ++k) {
    double sum[3] = {0.0, 0.0, 0.0};
    for (std::uint32_t j = part.row_start[k]; j < part.row_start[k + 1]; ++j)
      for (std::size_t a = 0; a < 3; ++a) sum[a] += part.weight[j] * dp[3 * std::size_t{part.column[j]} + a];
    for (std::size_t a = 0; a < 3; ++a) out_mm[3 * std::size_t{part.rows[k]} + a] += sum[a];
  }
}

void frame_positions(const StreamBasis& basis, const StreamLayout& layout, std::span<const std::uint16_t> residual, const Drivers& drivers,
                     float jaw_angle_rad, std::vector<double>& out_mm) {
  out_mm.resize(std::size_t{layout.vertex_count} * 3);
  std::vector<double> predicted;
  for (std::size_t k = 0; k < layout.parts.size(); ++k) {
    const StreamPart& s = layout.parts[k];
    predict_part(basis.parts[k], basis, drivers, jaw_angle_rad, predicted);
    for (std::size_t v = 0; v < s.vertex_count; ++v)
      for (std::size_t a = 0; a < 3; ++a) {
        const std::size_t i = std::size_t{s.first_vertex} + v;
        const auto r = static_cast<std::int16_t>(residual[i * kCodesPerVertex + a]);
        out_mm[3 * i + a] = predicted[3 * v + a] + layout.box.step_mm[static_cast<int>(a)] * r;
      }
  }
}

void residuals_of(const StreamBasis& basis, const StreamLayout& layout, const deform::HeadFrame& frame, const Drivers& drivers,
                  float jaw_angle_rad, std::vector<std::uint16_t>& out) {
  out.assign(std::size_t{layout.vertex_count} * kCodesPerVertex, 0);
  std::vector<double> predicted;
  for (std::size_t k = 0; k < layout.parts.size(); ++k) {
    const StreamPart& s = layout.parts[k];
    // Its prediction differs from the deformation only by the float32 rounding of what the viewer is sent (well under
    // a micrometre), so every residual would round to zero; tests/stream checks every decoded vertex of the parts.
    if (basis.parts[k].predicted_exactly) continue;
    predict_part(basis.parts[k], basis, drivers, jaw_angle_rad, predicted);
    const deform::Points& x = frame.parts[s.head_index];
    for (std::size_t v = 0; v < s.vertex_count; ++v)
      for (std::size_t a = 0; a < 3; ++a) {
        const double steps = std::round((x(static_cast<Eigen::Index>(v), static_cast<Eigen::Index>(a)) - predicted[3 * v + a]) /
                                        layout.box.step_mm[static_cast<int>(a)]);
        const double clamped = std::clamp(std::isfinite(steps) ? steps : 0.0, double{kMinResidual}, double{kMaxResidual});
        out[(std::size_t{s.first_vertex} + v) * kCodesPerVertex + a] = static_cast<std::uint16_t>(static_cast<std::int16_t>(clamped));
      }
  }
}

}  // namespace fayin::stream
