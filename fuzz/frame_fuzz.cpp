// The binary frame message of the stream (stream/wire.hpp) and its meshopt payload (stream/frame_codec.hpp), as
// a viewer (or a test client) reads them: the header, then the payload decoded as a keyframe and applied as a delta
// for the header's vertex count. A payload that decodes is encoded again and must decode to the same codes.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "stream/frame_codec.hpp"
#include "stream/wire.hpp"

namespace {

// More vertices than any head streams (25,749 in the default head); bounds what one input allocates.
constexpr std::uint32_t kMaxFuzzVertices = 1 << 16;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace st = fayin::stream;
  const std::string_view message(reinterpret_cast<const char*>(data), size);
  auto frame = st::parse_frame_message(message);
  if (!frame || frame->header.vertex_count > kMaxFuzzVertices) return 0;
  std::vector<std::uint16_t> codes(std::size_t{frame->header.vertex_count} * st::kCodesPerVertex);
  if (st::decode_keyframe(frame->payload, codes)) {
    std::vector<std::uint16_t> again(codes.size());
    if (!st::decode_keyframe(st::encode_keyframe(codes), again) || again != codes) {
      std::fprintf(stderr, "frame_fuzz: a decoded keyframe does not survive encode + decode\n");
      std::abort();
    }
  }
  (void)st::apply_delta(frame->payload, codes);
  return 0;
}
