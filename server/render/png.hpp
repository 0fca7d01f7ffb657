#pragma once
// PNG files of rendered images, through libpng's simplified API (no setjmp in our code): 8-bit RGBA, written
// with libpng's fast-compression flag, since a render is sent once and its encode time counts.
#include <expected>
#include <string>
#include <string_view>

#include "render/image.hpp"

namespace fayin::render {

// The PNG file of image. Errors carry libpng's message: "png: write: ...".
std::expected<std::string, std::string> encode_png(const Image& image);
// Reads any PNG into 8-bit RGBA (tests read renders back with it). Errors carry libpng's message.
std::expected<Image, std::string> decode_png(std::string_view bytes);

}  // namespace fayin::render
