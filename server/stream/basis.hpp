#pragma once
// The deformation basis a viewer rebuilds frames in (frame version 3, docs/streaming.md "The basis"). A DFFD
// part's frame is X0 + W·ΔP (deform/dffd.hpp), and ΔP follows from a few numbers per frame: the sensors'
// displacements, the tongue apex's and the jaw angle. So a viewer that holds X0, W and how each control moves
// (fetched once per head, basis_bytes) is sent those numbers (the frame's drivers) and, as quantized residuals,
// only what the deformation does beyond W·ΔP (the tongue's bracing, lifting and clamping; the velum's bend).
// Every number of the basis is rounded to float32 as it is sent, and the server predicts with the rounded ones,
// so both ends compute the same prediction (in double) and the residual corrects the rest.
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <expected>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "deform/head_binding.hpp"
#include "deform/head_frame.hpp"
#include "stream/head_model.hpp"

namespace fayin::stream {

// How a drive control moves (the byte basis_bytes writes); fixed anchors are not in the drive.
enum class BasisRig : std::uint8_t { sensor = 0, apex = 1, jaw = 2 };

// One streamed part, in layout order.
struct BasisPart {
  bool dffd = false;  // else the prediction is the rest pose (the velum)
  // The server's alone (not in basis_bytes): the part's deformation is its prediction, X0 + W·ΔP and nothing
  // after it (deform_head: every DFFD part but the tongue), so its residuals are zero and residuals_of skips it.
  bool predicted_exactly = false;
  std::vector<double> rest_mm;           // #V x 3, float32 values
  std::vector<BasisRig> rig;             // per drive control
  std::vector<std::uint8_t> sensor;      // per drive control: the synth::Sensor index for BasisRig::sensor, else 0
  std::vector<double> control_mm;        // per drive control x 3, its rest position (float32 values)
  std::vector<std::uint32_t> rows;       // per drive row: the part's vertex
  std::vector<std::uint32_t> row_start;  // #rows + 1: row k's weights are [row_start[k], row_start[k + 1])
  std::vector<std::uint16_t> column;     // per weight: the drive control
  std::vector<double> weight;            // float32 values
};

struct StreamBasis {
  std::vector<BasisPart> parts;                            // one per layout part
  Eigen::Vector3d jaw_hinge_mm = Eigen::Vector3d::Zero();  // float32 values
  Eigen::Vector3d jaw_axis = Eigen::Vector3d::UnitY();     // float32 values, unit up to float32 rounding
};

// The basis of a bound head's streamed parts.
StreamBasis stream_basis(const mesh::Head& head, const deform::HeadBinding& binding, const StreamLayout& layout);

// GET /api/v1/heads/{id}/basis.bin: the basis byte by byte as docs/streaming.md ("The basis") specifies.
std::string basis_bytes(const StreamBasis& basis);

// The basis read back from basis_bytes (a test client's, or a fuzzer's). Errors name what is wrong.
std::expected<StreamBasis, std::string> parse_basis(std::string_view bytes);

// A frame's drivers: every sensor's displacement (synth::Sensor order), then the tongue apex control's, in mm,
// float32, x y z each.
inline constexpr std::size_t kDriverCount = synth::kSensorCount + 1;
using Drivers = std::array<float, kDriverCount * 3>;
Drivers frame_drivers(const deform::HeadBinding& binding, const deform::FrameInput& input);

// The positions a viewer predicts for a part before the residuals: rest + W·ΔP for a DFFD part, rest otherwise.
// out_mm is #V x 3.
void predict_part(const BasisPart& part, const StreamBasis& basis, const Drivers& drivers, float jaw_angle_rad,
                  std::vector<double>& out_mm);

// The residuals of a frame: per streamed vertex (layout order, #V x 4: x, y, z, 0) the number of grid steps
// (layout.box.step_mm) from the prediction to the deformed position, rounded, as int16 stored in uint16.
// A residual beyond [kMinResidual, kMaxResidual] steps (655 mm at 0.02 mm) is clamped; no deformation moves a
// vertex that far from its prediction.
inline constexpr int kMinResidual = -32767;
inline constexpr int kMaxResidual = 32767;
void residuals_of(const StreamBasis& basis, const StreamLayout& layout, const deform::HeadFrame& frame, const Drivers& drivers,
                  float jaw_angle_rad, std::vector<std::uint16_t>& out);

// What a viewer draws: the prediction plus step x residual, per streamed vertex in layout order, #V x 3 mm.
// Within half a step (plus the float32 rounding of the drivers and the basis) of the deformed position.
void frame_positions(const StreamBasis& basis, const StreamLayout& layout, std::span<const std::uint16_t> residual, const Drivers& drivers,
                     float jaw_angle_rad, std::vector<double>& out_mm);

}  // namespace fayin::stream
