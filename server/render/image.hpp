#pragma once
// An 8-bit RGBA image, rows top to bottom: what the renderer draws and the PNG encoder writes.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace fayin::render {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4 bytes

  std::size_t offset(int x, int y) const {
    return (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 4;
  }
};

// Copies src into dst with src's top-left corner at (x, y); src must fit inside dst.
void blit(const Image& src, Image& dst, int x, int y);

}  // namespace fayin::render
