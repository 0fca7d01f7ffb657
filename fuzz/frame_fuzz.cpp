// The binary frame message of the stream (stream/wire.hpp) and its payload (stream/frame_codec.hpp), as a viewer
// (or a test client) reads them: the header, then the payload decoded as a keyframe and applied as a delta on a
// layout of the header's vertex count in one part. A payload that decodes as a keyframe is encoded again and must
// decode to the same residuals and drivers. A bundle of frames (a viewer's frames ahead) is split and each frame
// read so.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "stream/frame_codec.hpp"
#include "stream/wire.hpp"

namespace {

// More vertices than any head streams (12,353 in the default head); bounds what one input allocates.
constexpr std::uint32_t kMaxFuzzVertices = 1 << 16;

void fuzz_frame(std::string_view message) {
  namespace st = fayin::stream;
  auto frame = st::parse_frame_message(message);
  if (!frame || frame->header.vertex_count > kMaxFuzzVertices) return;
  st::StreamLayout layout;
  layout.vertex_count = frame->header.vertex_count;
  layout.parts.push_back({fayin::mesh::Part::face, 0, 0, layout.vertex_count});
  std::vector<std::uint16_t> residual(std::size_t{layout.vertex_count} * st::kCodesPerVertex);
  st::Drivers drivers{};
  if (st::decode_payload(frame->payload, true, layout, residual, drivers)) {
    std::vector<std::uint16_t> again(residual.size());
    st::Drivers drivers_again{};
    if (!st::decode_payload(st::encode_payload(layout, drivers, residual, {}), true, layout, again, drivers_again) || again != residual ||
        std::memcmp(drivers.data(), drivers_again.data(), sizeof drivers) != 0) {
      std::fprintf(stderr, "frame_fuzz: a decoded keyframe does not survive encode + decode\n");
      std::abort();
    }
  }
  (void)st::decode_payload(frame->payload, false, layout, residual, drivers);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view message(reinterpret_cast<const char*>(data), size);
  if (!fayin::stream::is_bundle(message)) {
    fuzz_frame(message);
    return 0;
  }
  // A bundle: its frames lie within it, in order, and each is read as a frame message alone.
  const auto frames = fayin::stream::parse_bundle(message);
  if (!frames) return 0;
  std::size_t at = fayin::stream::kBundleHeaderBytes + fayin::stream::kBundleEntryBytes * frames->size();
  for (const auto& f : *frames) {
    if (f.message.data() != message.data() + at) {
      std::fprintf(stderr, "frame_fuzz: a bundled frame is not where its lengths put it\n");
      std::abort();
    }
    at += f.message.size();
    fuzz_frame(f.message);
  }
  return 0;
}
