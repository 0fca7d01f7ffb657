// The MAT v5 walk before libmatio (ema/mat_check.hpp): files written byte by byte with the headers a hostile or
// corrupt file holds, each refused with the file, the byte and what is wrong; and what libmatio writes, accepted.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "ema/carstens_pos.hpp"  // read_file_bytes
#include "ema/mat_check.hpp"
#include "ema/mview.hpp"
#include "ema_fixture.hpp"
#include "support/paths.hpp"

namespace fayin::ema {
namespace {

using Bytes = std::vector<std::byte>;

constexpr std::uint32_t miINT8 = 1, miINT32 = 5, miUINT32 = 6, miDOUBLE = 9, miMATRIX = 14, miCOMPRESSED = 15;
constexpr std::uint32_t mxCELL = 1, mxSTRUCT = 2, mxSPARSE = 5, mxDOUBLE = 6, mxUINT8 = 9;

void put_u32(Bytes& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::byte>(v >> (8 * i)));  // little-endian, as "IM" says
}

Bytes cat(std::initializer_list<Bytes> parts) {
  Bytes out;
  for (const Bytes& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

// A data element: its tag (type, count) and the payload, padded to 8 bytes (but a compressed one).
Bytes element(std::uint32_t type, const Bytes& payload, std::uint32_t count = UINT32_MAX) {
  Bytes out;
  put_u32(out, type);
  put_u32(out, count == UINT32_MAX ? static_cast<std::uint32_t>(payload.size()) : count);
  out.insert(out.end(), payload.begin(), payload.end());
  if (type != miCOMPRESSED)
    while (out.size() % 8) out.push_back(std::byte{0});
  return out;
}

Bytes u32s(std::initializer_list<std::uint32_t> values) {
  Bytes out;
  for (std::uint32_t v : values) put_u32(out, v);
  return out;
}

Bytes text(const std::string& s) {
  Bytes out;
  for (char c : s) out.push_back(static_cast<std::byte>(c));
  return out;
}

Bytes doubles(std::size_t n) { return Bytes(8 * n, std::byte{0}); }

// A miMATRIX element: array flags, dimensions, name, then what its class holds.
Bytes matrix(std::uint32_t mx, std::initializer_list<std::uint32_t> dims, const std::string& name, const Bytes& rest) {
  Bytes dim_bytes;
  for (std::uint32_t d : dims) put_u32(dim_bytes, d);
  return element(miMATRIX, cat({element(miUINT32, u32s({mx, 0})), element(miINT32, dim_bytes), element(miINT8, text(name)), rest}));
}

// The 128-byte header of a little-endian version 5 file, then the elements.
Bytes mat_file(const Bytes& elements, std::uint16_t version = 0x0100) {
  Bytes out = text("MATLAB 5.0 MAT-file, written by fayin's tests");
  out.resize(116, std::byte{' '});
  out.resize(124, std::byte{0});  // subsystem data offset
  out.push_back(static_cast<std::byte>(version & 0xff));
  out.push_back(static_cast<std::byte>(version >> 8));
  out.push_back(std::byte{'I'});
  out.push_back(std::byte{'M'});
  return cat({out, elements});
}

Bytes deflate(const Bytes& in) {
  uLongf size = compressBound(static_cast<uLong>(in.size()));
  Bytes out(size);
  EXPECT_EQ(compress(reinterpret_cast<Bytef*>(out.data()), &size, reinterpret_cast<const Bytef*>(in.data()), static_cast<uLong>(in.size())),
            Z_OK);
  out.resize(size);
  return out;
}

std::string refusal(const Bytes& file, const MatLimits& limits = {}) {
  auto checked = check_mat_file(file, "/somewhere/bad.mat", limits);
  return checked ? "accepted" : checked.error().message;
}

TEST(MatCheck, AcceptsWhatLibmatioWritesPlainAndCompressed) {
  for (const char* name : {"mview-3records.mat", "mview-3records-zlib.mat"}) {
    auto bytes = read_file_bytes(::fayin::testing::source_dir() + "/fuzz/corpus/mview/" + name);
    ASSERT_TRUE(bytes) << bytes.error().message;
    auto checked = check_mat_file(*bytes, name);
    EXPECT_TRUE(checked) << checked.error().message;
  }
  const Bytes small = mat_file(matrix(mxDOUBLE, {2, 3}, "x", element(miDOUBLE, doubles(6))));
  EXPECT_EQ(refusal(small), "accepted");
  EXPECT_EQ(refusal(mat_file(element(miCOMPRESSED, deflate(matrix(mxDOUBLE, {2, 3}, "x", element(miDOUBLE, doubles(6))))))), "accepted");
  EXPECT_EQ(refusal(mat_file(matrix(mxDOUBLE, {0, 0}, "empty", {}))), "accepted") << "an empty array may end after its name";
}

TEST(MatCheck, AcceptsTheHaskinsRecording) {
  FAYIN_REQUIRE_SHARED_EMA();
  auto bytes = read_file_bytes((::fayin::testing::shared_ema() / "haskins-ieee" / "F01_B01_S01_R01_N.mat").string());
  ASSERT_TRUE(bytes) << bytes.error().message;
  auto checked = check_mat_file(*bytes, "F01_B01_S01_R01_N.mat");
  EXPECT_TRUE(checked) << checked.error().message;
}

TEST(MatCheck, RefusesDimensionsThatPromiseMoreThanTheDataHold) {
  // 1000 x 1000 doubles (8 MB for matio to allocate) with one double of data in a 200-byte file.
  EXPECT_EQ(refusal(mat_file(matrix(mxDOUBLE, {1000, 1000}, "SIGNAL", element(miDOUBLE, doubles(1))))),
            "ema: bad.mat: byte 128: array 'SIGNAL': dimensions 1000 x 1000 promise 1000000 elements, its real part holds 1");
  EXPECT_EQ(refusal(mat_file(matrix(mxDOUBLE, {100000, 100000}, "SIGNAL", element(miDOUBLE, doubles(1))))),
            "ema: bad.mat: byte 128: array 'SIGNAL': dimensions 100000 x 100000 make more than 67108864 elements");
  EXPECT_EQ(refusal(mat_file(matrix(mxUINT8, {4, 0xffffffffu}, "x", element(miDOUBLE, doubles(1))))),
            "ema: bad.mat: byte 152: dimension 2 is negative (-1)");
  MatLimits small;
  small.max_array_bytes = 1 << 10;
  EXPECT_EQ(refusal(mat_file(matrix(mxDOUBLE, {200, 1}, "x", element(miDOUBLE, doubles(200)))), small),
            "ema: bad.mat: byte 128: array 'x': dimensions 200 x 1 need 1600 bytes (at most 0 MiB)");
}

TEST(MatCheck, RefusesTruncatedElements) {
  Bytes whole = mat_file(matrix(mxDOUBLE, {2, 3}, "x", element(miDOUBLE, doubles(6))));
  Bytes cut(whole.begin(), whole.end() - 16);
  EXPECT_EQ(refusal(cut), "ema: bad.mat: byte 128: truncated element of type 14 (expected 104 bytes, 88 left)");
  // The matrix fits the file, its data element does not fit the matrix.
  EXPECT_EQ(refusal(mat_file(matrix(mxDOUBLE, {2, 3}, "x", element(miDOUBLE, doubles(1), 48)))),
            "ema: bad.mat: byte 184: truncated element of type 9 (expected 48 bytes, 8 left)");
  Bytes header_only = mat_file({});
  header_only.resize(100);
  EXPECT_EQ(refusal(header_only), "ema: bad.mat: byte 0: truncated header (expected 128 bytes, file has 100)");
  EXPECT_EQ(refusal(cat({mat_file({}), u32s({miMATRIX})})),
            "ema: bad.mat: byte 128: truncated element (expected a tag of 8 bytes, 4 left)");
}

TEST(MatCheck, WalksCompressedElementsWithACap) {
  const Bytes lying = matrix(mxDOUBLE, {1000, 1000}, "SIGNAL", element(miDOUBLE, doubles(1)));
  EXPECT_EQ(refusal(mat_file(element(miCOMPRESSED, deflate(lying)))),
            "ema: bad.mat: byte 0 of the data compressed at byte 128: array 'SIGNAL': dimensions 1000 x 1000 promise 1000000 elements, "
            "its real part holds 1");
  // 2 MiB of zeros deflate to about 2 KB.
  const Bytes big = matrix(mxUINT8, {2 << 20, 1}, "x", element(miINT8, Bytes(2 << 20, std::byte{0})));
  MatLimits limits;
  limits.max_inflated_bytes = 1 << 20;
  EXPECT_EQ(refusal(mat_file(element(miCOMPRESSED, deflate(big))), limits),
            "ema: bad.mat: byte 128: compressed data inflate to more than 1 MiB");
  EXPECT_EQ(refusal(mat_file(element(miCOMPRESSED, deflate(big)))), "accepted") << "within the default cap";
  Bytes cut = deflate(big);
  cut.resize(cut.size() / 2);
  EXPECT_EQ(refusal(mat_file(element(miCOMPRESSED, cut))), "ema: bad.mat: byte 128: compressed element: the zlib stream is truncated");
  EXPECT_EQ(refusal(mat_file(element(miCOMPRESSED, text("not zlib at all")))),
            "ema: bad.mat: byte 128: compressed element: zlib: incorrect header check");
}

TEST(MatCheck, RefusesStructsAndCellsWhoseElementsAreNotThere) {
  // A 1 x 100000 struct of two fields (200,000 arrays for matio to make room for) and no field at all.
  const Bytes fields = cat({element(miINT32, u32s({8})), element(miINT8, text("NAMEXXXXSRATEXXX"))});
  EXPECT_EQ(refusal(mat_file(matrix(mxSTRUCT, {1, 100000}, "s", fields))),
            "ema: bad.mat: byte 128: array 's': 100000 elements x 2 fields, the struct's 88 bytes hold at most 0 arrays");
  EXPECT_EQ(refusal(mat_file(matrix(mxCELL, {1, 3}, "c", matrix(mxDOUBLE, {1, 1}, "", element(miDOUBLE, doubles(1)))))),
            "ema: bad.mat: byte 248: truncated element (expected a tag of 8 bytes, 0 left)");
  // Cells in cells, deeper than any MVIEW file.
  Bytes nested = matrix(mxDOUBLE, {1, 1}, "", element(miDOUBLE, doubles(1)));
  for (int i = 0; i < 20; ++i) nested = matrix(mxCELL, {1, 1}, "", nested);
  EXPECT_NE(refusal(mat_file(nested)).find("arrays nested more than 16 deep"), std::string::npos) << refusal(mat_file(nested));
}

TEST(MatCheck, RefusesWhatAnMviewFileNeverHolds) {
  EXPECT_EQ(refusal(mat_file(matrix(mxSPARSE, {3, 3}, "sp", {}))),
            "ema: bad.mat: byte 128: array 'sp': sparse arrays are not read (an MVIEW file has none)");
  EXPECT_EQ(refusal(mat_file({}, 0x0200)),
            "ema: bad.mat: byte 124: MAT-file version 0x0200: only version 5 files are read (v7.3 files are HDF5: save with -v7)");
  EXPECT_EQ(refusal(mat_file(element(miDOUBLE, doubles(1)))),
            "ema: bad.mat: byte 128: element of type 9: expected a matrix (14) or a compressed element (15)");
}

// fuzz/open/ held this 1.7 KB file until the walk: libmatio zero-filled what its header declares for longer than the
// fuzzer's 10 s timeout. Now it is refused before libmatio opens it.
TEST(MviewReader, RefusesTheFileWhoseHeaderMadeLibmatioAllocateGigabytes) {
  auto raw = read_mview(::fayin::testing::source_dir() + "/tests/ema/data/mview-declared-size.mat");
  ASSERT_FALSE(raw);
  EXPECT_TRUE(raw.error().message.starts_with("ema: mview-declared-size.mat: byte ")) << raw.error().message;
}

}  // namespace
}  // namespace fayin::ema
