#pragma once
// A walk of a MAT v5 file's data elements (MathWorks, "MAT-File Format", ch. 1) before libmatio sees it.
//
// libmatio allocates (and zero-fills) whatever a variable's header declares before it reads the data: a 1.7 KB
// file made it malloc 3.5 GB (docs/reliability.md, Fuzzing). This walk reads every tag, array flags, dimensions,
// name, field names and data sub-element of every array, inflating miCOMPRESSED elements with a cap, and refuses
// a file in which an array's dimensions promise more elements than its data element holds, an element reaches
// past its parent or the file, or any size is over its cap, so that what matio then allocates is bounded by the
// bytes that are really there. It also refuses what an MVIEW file never holds and matio would allocate from a
// header alone: sparse arrays, function handles, opaque objects, and v7.3 files (HDF5).
#include <cstddef>
#include <cstdint>
#include <expected>
#include <span>
#include <string>

#include "ema/ema_error.hpp"

namespace fayin::ema {

struct MatLimits {
  // All miCOMPRESSED elements of a file together inflate to at most this many bytes.
  std::uint64_t max_inflated_bytes = std::uint64_t{512} << 20;
  // One array's elements times its class's size (what matio allocates for it).
  std::uint64_t max_array_bytes = std::uint64_t{256} << 20;
  // Elements of one array (the product of its dimensions), also for structs and cells.
  std::uint64_t max_elements = std::uint64_t{1} << 26;
  // Arrays inside arrays (struct fields, cells).
  int max_depth = 16;
};

// Whether bytes (the whole file at path) is a MAT v5 file within limits; the error names the file, the byte
// (within the inflated data of a compressed element, and which) and what is wrong:
// "ema: f.mat: byte 168: array 'SIGNAL': dimensions 100000 x 100000 promise 10000000000 elements, its data hold 12".
std::expected<void, EmaError> check_mat_file(std::span<const std::byte> bytes, const std::string& path, const MatLimits& limits = {});

}  // namespace fayin::ema
