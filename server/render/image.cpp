#include "render/image.hpp"

#include <cstring>

namespace fayin::render {

void blit(const Image& src, Image& dst, int x, int y) {
  const std::size_t row_bytes = static_cast<std::size_t>(src.width) * 4;
  for (int r = 0; r < src.height; ++r) std::memcpy(dst.rgba.data() + dst.offset(x, y + r), src.rgba.data() + src.offset(0, r), row_bytes);
}

}  // namespace fayin::render
