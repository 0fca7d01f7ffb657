// MAT v5 layout (MathWorks, "MAT-File Format", R2018 ch. 1): a 128-byte header (text, subsystem offset, version
// 0x0100, endian indicator "IM"), then data elements. A data element is an 8-byte tag (uint32 type, uint32 byte
// count) and its payload padded to 8 bytes, or a small data element (count <= 4 in the tag's upper 16 bits, payload
// in its last 4 bytes). miCOMPRESSED (15) holds one zlib stream of further elements and is not padded. miMATRIX
// (14) holds array flags (class, complex), dimensions, name, then by class: the real (and imaginary) data; for a
// cell one miMATRIX per element; for a struct the field name length, the names, then one miMATRIX per element and
// field.
#include "ema/mat_check.hpp"

#include <fmt/format.h>
#include <zlib.h>

#include <bit>
#include <cstring>
#include <filesystem>
#include <vector>

namespace fayin::ema {
namespace {

constexpr std::size_t kHeaderBytes = 128;
constexpr std::uint16_t kVersion5 = 0x0100;
constexpr std::uint64_t kMaxNameBytes = 4096;  // MATLAB names are at most 63 characters
constexpr std::uint64_t kMaxFieldNameLength = 4096;
constexpr std::uint64_t kMaxRank = 32;

enum : std::uint32_t {
  miINT8 = 1,
  miUINT8 = 2,
  miINT16 = 3,
  miUINT16 = 4,
  miINT32 = 5,
  miUINT32 = 6,
  miSINGLE = 7,
  miDOUBLE = 9,
  miINT64 = 12,
  miUINT64 = 13,
  miMATRIX = 14,
  miCOMPRESSED = 15,
  miUTF8 = 16,
  miUTF16 = 17,
  miUTF32 = 18,
};
enum : std::uint32_t {
  mxCELL = 1,
  mxSTRUCT = 2,
  mxOBJECT = 3,
  mxCHAR = 4,
  mxSPARSE = 5,
  mxDOUBLE = 6,
  mxSINGLE = 7,
  mxINT8 = 8,
  mxUINT8 = 9,
  mxINT16 = 10,
  mxUINT16 = 11,
  mxINT32 = 12,
  mxUINT32 = 13,
  mxINT64 = 14,
  mxUINT64 = 15,
  mxFUNCTION = 16,
  mxOPAQUE = 17,
};
constexpr std::uint32_t kComplexFlag = 0x0800;

// Bytes per value of a data type; 0 for a type that holds no numbers.
std::uint64_t type_size(std::uint32_t type) {
  switch (type) {
    case miINT8:
    case miUINT8:
    case miUTF8: return 1;
    case miINT16:
    case miUINT16:
    case miUTF16: return 2;
    case miINT32:
    case miUINT32:
    case miSINGLE:
    case miUTF32: return 4;
    case miDOUBLE:
    case miINT64:
    case miUINT64: return 8;
    default: return 0;
  }
}

// Bytes per element of a class as matio holds it in memory; 0 for the classes that hold other arrays.
std::uint64_t class_size(std::uint32_t mx) {
  switch (mx) {
    case mxINT8:
    case mxUINT8: return 1;
    case mxCHAR:
    case mxINT16:
    case mxUINT16: return 2;  // matio keeps UTF-8 text as it is, 16-bit as 16-bit
    case mxSINGLE:
    case mxINT32:
    case mxUINT32: return 4;
    case mxDOUBLE:
    case mxINT64:
    case mxUINT64: return 8;
    default: return 0;
  }
}

struct Tag {
  std::uint32_t type = 0;
  std::uint64_t count = 0;  // payload bytes
  std::uint64_t data = 0;   // offset of the payload
  std::uint64_t next = 0;   // offset of the element after this one
};

class Walker {
 public:
  Walker(const std::string& path, bool swap, const MatLimits& limits)
      : file_(std::filesystem::path(path).filename().string()), swap_(swap), limits_(limits) {}

  // The data elements of bytes[0, end): at top level (compressed_at < 0) each a matrix or a compressed element.
  std::expected<void, EmaError> elements(std::span<const std::byte> bytes, std::uint64_t at, std::int64_t compressed_at) {
    const Scope scope(*this, bytes, compressed_at);
    while (at < bytes.size()) {
      auto t = tag(at, bytes.size(), /*top=*/true);
      if (!t) return std::unexpected(t.error());
      if (t->type == miCOMPRESSED && compressed_at < 0) {
        if (auto ok = compressed(bytes.subspan(t->data, t->count), at); !ok) return ok;
      } else if (t->type == miMATRIX) {
        auto parts_end = matrix(*t, 0);
        if (!parts_end) return std::unexpected(parts_end.error());
        if (compressed_at_ >= 0) t->next = std::min<std::uint64_t>((*parts_end + 7) / 8 * 8, bytes.size());
      } else {
        return fail(at, fmt::format("element of type {}: expected a matrix (14){}", t->type,
                                    compressed_at < 0 ? " or a compressed element (15)" : ""));
      }
      at = t->next;
    }
    return {};
  }

 private:
  // Which bytes the offsets of messages refer to: the file, or the inflated data of the element at compressed_at.
  struct Scope {
    Scope(Walker& w, std::span<const std::byte> bytes, std::int64_t compressed_at)
        : w_(w), bytes_(w.bytes_), compressed_at_(w.compressed_at_) {
      w.bytes_ = bytes;
      w.compressed_at_ = compressed_at;
    }
    ~Scope() {
      w_.bytes_ = bytes_;
      w_.compressed_at_ = compressed_at_;
    }
    Walker& w_;
    std::span<const std::byte> bytes_;
    std::int64_t compressed_at_;
  };

  std::unexpected<EmaError> fail(std::uint64_t at, const std::string& what) const {
    if (compressed_at_ < 0) return std::unexpected(EmaError{fmt::format("ema: {}: byte {}: {}", file_, at, what)});
    return std::unexpected(
        EmaError{fmt::format("ema: {}: byte {} of the data compressed at byte {}: {}", file_, at, compressed_at_, what)});
  }

  std::uint32_t u32(std::uint64_t at) const {
    std::uint32_t u = 0;
    std::memcpy(&u, bytes_.data() + at, 4);
    return swap_ ? std::byteswap(u) : u;
  }

  // The element at `at`, which must end by `end` (its parent's end, or the data's).
  std::expected<Tag, EmaError> tag(std::uint64_t at, std::uint64_t end, bool top = false) const {
    if (end < at + 8) return fail(at, fmt::format("truncated element (expected a tag of 8 bytes, {} left)", end > at ? end - at : 0));
    const std::uint32_t word = u32(at);
    Tag t;
    if (word >> 16 != 0) {  // small data element
      t.type = word & 0xffff;
      t.count = word >> 16;
      t.data = at + 4;
      t.next = at + 8;
      if (t.count > 4) return fail(at, fmt::format("small element of {} bytes (at most 4)", t.count));
      return t;
    }
    t.type = word;
    t.count = u32(at + 4);
    t.data = at + 8;
    // libmatio's compressed writes count a char array's UTF-8 data as 2 bytes a character (a 5-character label's
    // matrix says 64 bytes and holds 56, fuzz/corpus/mview/mview-3records-zlib.mat) and it reads compressed arrays by
    // their parts: inside compressed data a matrix's parts are held to the inflated bytes, and the next array
    // starts where the parts end (matrix()).
    if (compressed_at_ >= 0 && t.type == miMATRIX && t.count > end - t.data) t.count = end - t.data;
    if (t.count > end - t.data)
      return fail(at, fmt::format("truncated element of type {} (expected {} bytes, {} left)", t.type, t.count, end - t.data));
    const std::uint64_t after = t.data + t.count;
    t.next = top && t.type == miCOMPRESSED ? after : std::min<std::uint64_t>((after + 7) / 8 * 8, end);
    return t;
  }

  // A sub-element of a matrix that must be of type `type` (any numeric type when 0).
  std::expected<Tag, EmaError> part(std::uint64_t at, std::uint64_t end, std::uint32_t type, std::string_view what) const {
    auto t = tag(at, end);
    if (!t) return t;
    if (type != 0 && t->type != type) return fail(at, fmt::format("{}: expected an element of type {}, got {}", what, type, t->type));
    return t;
  }

  std::expected<void, EmaError> compressed(std::span<const std::byte> deflated, std::uint64_t at) {
    constexpr std::size_t kChunk = 64 << 10;
    const std::uint64_t cap = limits_.max_inflated_bytes - inflated_;
    const auto too_big = [&] {
      return fail(at, fmt::format("compressed data inflate to more than {} MiB", limits_.max_inflated_bytes >> 20));
    };
    std::vector<std::byte> out;
    z_stream z{};
    if (inflateInit(&z) != Z_OK) return fail(at, "compressed element: zlib would not start");
    z.next_in = reinterpret_cast<Bytef*>(const_cast<std::byte*>(deflated.data()));
    z.avail_in = static_cast<uInt>(deflated.size());
    int rc = Z_OK;
    while (rc != Z_STREAM_END) {
      if (out.size() > cap) {
        inflateEnd(&z);
        return too_big();
      }
      const std::size_t had = out.size();
      out.resize(had + kChunk);
      z.next_out = reinterpret_cast<Bytef*>(out.data() + had);
      z.avail_out = static_cast<uInt>(kChunk);
      rc = inflate(&z, Z_NO_FLUSH);
      out.resize(had + kChunk - z.avail_out);
      if (rc != Z_OK && rc != Z_STREAM_END) {
        const std::string what =
            rc == Z_BUF_ERROR ? "the zlib stream is truncated" : std::string("zlib: ") + (z.msg ? z.msg : std::to_string(rc));
        inflateEnd(&z);
        return fail(at, "compressed element: " + what);
      }
    }
    inflateEnd(&z);
    if (out.size() > cap) return too_big();
    inflated_ += out.size();
    return elements(out, 0, static_cast<std::int64_t>(at));
  }

  // Where the array after t starts: its tag's end in a file, its parts' end in compressed data (tag()).
  std::uint64_t after(const Tag& t, std::uint64_t parts_end) const {
    return compressed_at_ < 0 ? t.next : std::min<std::uint64_t>((parts_end + 7) / 8 * 8, bytes_.size());
  }

  // The miMATRIX element t, depth arrays deep: the offset where its last part ends.
  std::expected<std::uint64_t, EmaError> matrix(const Tag& t, int depth) {
    if (t.count == 0) return t.data;  // an empty array, as a struct field or a cell may hold
    if (depth >= limits_.max_depth) return fail(t.data - 8, fmt::format("arrays nested more than {} deep", limits_.max_depth));
    const std::uint64_t end = compressed_at_ < 0 ? t.data + t.count : bytes_.size();
    auto flags = part(t.data, end, miUINT32, "array flags");
    if (!flags) return std::unexpected(flags.error());
    if (flags->count != 8) return fail(t.data, fmt::format("array flags of {} bytes (expected 8)", flags->count));
    const std::uint32_t word = u32(flags->data);
    const std::uint32_t mx = word & 0xff;
    const bool complex = (word & kComplexFlag) != 0;

    auto dims = part(flags->next, end, miINT32, "dimensions");
    if (!dims) return std::unexpected(dims.error());
    if (dims->count % 4 != 0 || dims->count < 8 || dims->count / 4 > kMaxRank)
      return fail(flags->next, fmt::format("dimensions of {} bytes (expected 2-{} int32 values)", dims->count, kMaxRank));
    std::uint64_t n = 1;
    std::string shape;
    bool over = false;
    for (std::uint64_t i = 0; i < dims->count / 4; ++i) {
      const auto d = static_cast<std::int32_t>(u32(dims->data + 4 * i));
      if (d < 0) return fail(flags->next, fmt::format("dimension {} is negative ({})", i + 1, d));
      shape += (i ? " x " : "") + std::to_string(d);
      over = over || __builtin_mul_overflow(n, static_cast<std::uint64_t>(d), &n);
    }
    auto name_tag = part(dims->next, end, 0, "array name");
    if (!name_tag) return std::unexpected(name_tag.error());
    if (name_tag->type != miINT8 && name_tag->type != miUTF8)
      return fail(dims->next, fmt::format("array name: expected an element of type 1, got {}", name_tag->type));
    if (name_tag->count > kMaxNameBytes)
      return fail(dims->next, fmt::format("array name of {} bytes (at most {})", name_tag->count, kMaxNameBytes));
    std::string name(reinterpret_cast<const char*>(bytes_.data() + name_tag->data), name_tag->count);
    for (char& c : name)
      if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) c = '?';
    const std::string array = name.empty() ? "array" : "array '" + name + "'";
    if (over || n > limits_.max_elements)
      return fail(t.data - 8, fmt::format("{}: dimensions {} make more than {} elements", array, shape, limits_.max_elements));

    std::uint64_t at = name_tag->next;
    switch (mx) {
      case mxCELL:
        for (std::uint64_t i = 0; i < n; ++i) {
          auto cell = part(at, end, miMATRIX, fmt::format("{}: cell {} of {}", array, i + 1, n));
          if (!cell) return std::unexpected(cell.error());
          auto parts_end = matrix(*cell, depth + 1);
          if (!parts_end) return parts_end;
          at = after(*cell, *parts_end);
        }
        return at;
      case mxOBJECT:
      case mxSTRUCT: {
        if (mx == mxOBJECT) {
          auto class_name = part(at, end, miINT8, array + ": class name");
          if (!class_name) return std::unexpected(class_name.error());
          at = class_name->next;
        }
        auto length = part(at, end, miINT32, array + ": field name length");
        if (!length) return std::unexpected(length.error());
        if (length->count != 4) return fail(at, fmt::format("{}: field name length of {} bytes (expected 4)", array, length->count));
        const std::uint64_t l = u32(length->data);
        if (l == 0 || l > kMaxFieldNameLength)
          return fail(at, fmt::format("{}: field name length {} (expected 1-{})", array, l, kMaxFieldNameLength));
        auto names = part(length->next, end, miINT8, array + ": field names");
        if (!names) return std::unexpected(names.error());
        if (names->count % l != 0)
          return fail(length->next,
                      fmt::format("{}: field names of {} bytes are not a multiple of their length {}", array, names->count, l));
        const std::uint64_t fields = names->count / l;
        at = names->next;
        // Every element's every field is a matrix of at least a tag: there must be room for them all.
        if (fields > 0 && n > (end - std::min(at, end)) / 8 / fields)
          return fail(t.data - 8, fmt::format("{}: {} elements x {} fields, the struct's {} bytes hold at most {} arrays", array, n, fields,
                                              t.count, (end - std::min(at, end)) / 8));
        for (std::uint64_t i = 0; i < n * fields; ++i) {
          auto field = part(at, end, miMATRIX, fmt::format("{}: element {} field {}", array, i / fields + 1, i % fields + 1));
          if (!field) return std::unexpected(field.error());
          auto parts_end = matrix(*field, depth + 1);
          if (!parts_end) return parts_end;
          at = after(*field, *parts_end);
        }
        return at;
      }
      case mxSPARSE: return fail(t.data - 8, array + ": sparse arrays are not read (an MVIEW file has none)");
      case mxFUNCTION: return fail(t.data - 8, array + ": function handles are not read");
      case mxOPAQUE: return fail(t.data - 8, array + ": opaque objects are not read");
      default: break;
    }
    const std::uint64_t width = class_size(mx);
    if (width == 0) return fail(flags->data, fmt::format("{}: unknown array class {}", array, mx));
    if (n * width > limits_.max_array_bytes)
      return fail(t.data - 8,
                  fmt::format("{}: dimensions {} need {} bytes (at most {} MiB)", array, shape, n * width, limits_.max_array_bytes >> 20));
    if (n == 0 && at >= end) return at;  // an empty array may stop after its name
    for (int k = 0; k < (complex ? 2 : 1); ++k) {
      const std::string which = k == 0 ? "real part" : "imaginary part";
      auto data = part(at, end, 0, array + ": " + which);
      if (!data) return std::unexpected(data.error());
      const std::uint64_t size = type_size(data->type);
      if (size == 0) return fail(at, fmt::format("{}: {} of type {}, expected numbers", array, which, data->type));
      // UTF-8 text takes 1-4 bytes a character; any other type exactly its size per element.
      const std::uint64_t held = data->count / size;
      if (held < n)
        return fail(t.data - 8, fmt::format("{}: dimensions {} promise {} elements, its {} holds {}", array, shape, n, which, held));
      at = data->next;
    }
    return at;
  }

  std::string file_;
  bool swap_;
  MatLimits limits_;
  std::span<const std::byte> bytes_;
  std::int64_t compressed_at_ = -1;
  std::uint64_t inflated_ = 0;
};

}  // namespace

std::expected<void, EmaError> check_mat_file(std::span<const std::byte> bytes, const std::string& path, const MatLimits& limits) {
  const std::string file = std::filesystem::path(path).filename().string();
  if (bytes.size() < kHeaderBytes)
    return std::unexpected(
        EmaError{fmt::format("ema: {}: byte 0: truncated header (expected {} bytes, file has {})", file, kHeaderBytes, bytes.size())});
  const char endian[2] = {static_cast<char>(bytes[126]), static_cast<char>(bytes[127])};
  // 'M' 'I' written as a uint16 in the writer's byte order: a little-endian writer's file reads "IM".
  const bool little = endian[0] == 'I' && endian[1] == 'M';
  if (!little && !(endian[0] == 'M' && endian[1] == 'I'))
    return std::unexpected(
        EmaError{fmt::format("ema: {}: byte 0: expected a MATLAB 5 MAT-file (byte 126 holds no endian indicator 'IM' or 'MI')", file)});
  const bool swap = little != (std::endian::native == std::endian::little);
  std::uint16_t version = 0;
  std::memcpy(&version, bytes.data() + 124, 2);
  if (swap) version = std::byteswap(version);
  if (version != kVersion5)
    return std::unexpected(EmaError{
        fmt::format("ema: {}: byte 124: MAT-file version 0x{:04x}: only version 5 files are read (v7.3 files are HDF5: save with -v7)",
                    file, version)});
  Walker walker(path, swap, limits);
  return walker.elements(bytes, kHeaderBytes, -1);
}

}  // namespace fayin::ema
