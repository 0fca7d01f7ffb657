#include "render/png.hpp"

#include <png.h>

#include <fmt/format.h>
#include <cstdlib>
#include <cstring>

namespace fayin::render {
namespace {

constexpr png_uint_32 kMaxDecodedSide = 16384;

}  // namespace

std::expected<std::string, std::string> encode_png(const Image& image) {
  if (image.width <= 0 || image.height <= 0 || image.rgba.size() != image.offset(0, image.height))
    return std::unexpected("png: write: the image's buffer does not hold its width x height pixels");
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGBA;
  png.flags = PNG_IMAGE_FLAG_FAST;
  const png_int_32 stride = image.width * 4;
  // One pass into a buffer of libpng's bound on the file (a little over the raw pixels): asking for the size
  // first (memory = nullptr) would compress the image twice.
  png_alloc_size_t size = PNG_IMAGE_PNG_SIZE_MAX(png);
  std::string bytes(size, '\0');
  if (!png_image_write_to_memory(&png, bytes.data(), &size, 0, image.rgba.data(), stride, nullptr))
    return std::unexpected(std::string("png: write: ") + png.message);
  bytes.resize(size);
  return bytes;
}

std::expected<Image, std::string> decode_png(std::string_view bytes) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&png, bytes.data(), bytes.size())) return std::unexpected(std::string("png: read: ") + png.message);
  // Larger sides would overflow PNG_IMAGE_SIZE's 32-bit product; no render comes near it.
  if (png.width > kMaxDecodedSide || png.height > kMaxDecodedSide) {
    png_image_free(&png);
    return std::unexpected(fmt::format("png: read: {} x {} pixels, more than {} a side", png.width, png.height, kMaxDecodedSide));
  }
  png.format = PNG_FORMAT_RGBA;
  Image image;
  image.width = static_cast<int>(png.width);
  image.height = static_cast<int>(png.height);
  image.rgba.resize(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, image.rgba.data(), 0, nullptr)) {
    const std::string message = png.message;
    png_image_free(&png);
    return std::unexpected("png: read: " + message);
  }
  return image;
}

}  // namespace fayin::render
