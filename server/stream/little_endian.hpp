#pragma once
// Fixed-size values at a byte offset of the stream's binary formats (wire.hpp, frame_codec.hpp), which are
// little-endian, as this host is.
#include <bit>
#include <cstddef>
#include <cstring>
#include <string>
#include <string_view>

namespace fayin::stream {

static_assert(std::endian::native == std::endian::little, "the wire format is little-endian; so is this host");

// out must hold offset + sizeof(T) bytes.
template <class T>
void put_at(std::string& out, std::size_t offset, T value) {
  std::memcpy(out.data() + offset, &value, sizeof value);
}

// in must hold offset + sizeof(T) bytes.
template <class T>
T get_at(std::string_view in, std::size_t offset) {
  T value;
  std::memcpy(&value, in.data() + offset, sizeof value);
  return value;
}

}  // namespace fayin::stream
