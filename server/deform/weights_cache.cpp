#include "deform/weights_cache.hpp"

#include <fmt/format.h>
#include <bit>
#include <cmath>
#include <cstring>
#include <utility>
#include <vector>

#include "store/head_weights.hpp"

namespace fayin::deform {
namespace {

// How far a cached row's weights may sum from 1 (they are stored as computed, in double).
constexpr double kRowSumTolerance = 1e-9;

static_assert(std::endian::native == std::endian::little, "the weights blob is written little-endian");

struct Fnv1a {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  void bytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) {
      h ^= p[i];
      h *= 0x100000001b3ULL;
    }
  }
  template <typename T>
  void value(const T& v) {
    bytes(&v, sizeof v);
  }
};

template <typename T>
void append(std::vector<unsigned char>& out, const T* data, std::size_t n) {
  const auto* p = reinterpret_cast<const unsigned char*>(data);
  out.insert(out.end(), p, p + n * sizeof(T));
}

}  // namespace

std::string weights_key(const mesh::PartMesh& part, const PartControls& controls) {
  Fnv1a h;
  h.value(kLayoutVersion);
  h.value(static_cast<int>(part.part));
  h.value(part.vertices_mm.rows());
  h.bytes(part.vertices_mm.data(), static_cast<std::size_t>(part.vertices_mm.size()) * sizeof(double));
  h.value(controls.rest_mm.rows());
  h.bytes(controls.rest_mm.data(), static_cast<std::size_t>(controls.rest_mm.size()) * sizeof(double));
  return fmt::format("{:016x}", h.h);
}

std::expected<std::optional<SibsonWeights>, store::StoreError> WeightsCache::load(const std::string& key, int rows, int cols) {
  auto row = store::load_head_weights(*db_, key);
  if (!row) return std::unexpected(row.error());
  if (!*row) return std::nullopt;
  if ((*row)->rows != rows || (*row)->cols != cols) return std::nullopt;  // a hash collision

  const std::vector<unsigned char>& stored = (*row)->weights;
  const unsigned char* blob = stored.data();
  const std::size_t size = stored.size();
  std::int32_t header[3] = {};
  if (size < sizeof header || blob == nullptr) return std::nullopt;
  std::memcpy(header, blob, sizeof header);
  const auto nnz = static_cast<std::size_t>(header[2]);
  const std::size_t expected = sizeof header + (static_cast<std::size_t>(rows) + 1 + nnz) * sizeof(std::int32_t) + nnz * sizeof(double);
  if (header[0] != rows || header[1] != cols || header[2] < 0 || size != expected) return std::nullopt;

  SibsonWeights w;
  w.weights.resize(rows, cols);
  w.weights.resizeNonZeros(static_cast<Eigen::Index>(nnz));
  const unsigned char* p = blob + sizeof header;
  std::memcpy(w.weights.outerIndexPtr(), p, (static_cast<std::size_t>(rows) + 1) * sizeof(std::int32_t));
  p += (static_cast<std::size_t>(rows) + 1) * sizeof(std::int32_t);
  std::memcpy(w.weights.innerIndexPtr(), p, nnz * sizeof(std::int32_t));
  p += nnz * sizeof(std::int32_t);
  std::memcpy(w.weights.valuePtr(), p, nnz * sizeof(double));
  // Validate the structure before anyone walks it.
  const int* outer = w.weights.outerIndexPtr();
  const int* inner = w.weights.innerIndexPtr();
  for (int r = 0; r < rows; ++r)
    if (outer[r] > outer[r + 1]) return std::nullopt;
  if (outer[0] != 0 || static_cast<std::size_t>(outer[rows]) != nnz) return std::nullopt;
  for (std::size_t k = 0; k < nnz; ++k)
    if (inner[k] < 0 || inner[k] >= cols) return std::nullopt;
  // And its values: a row of W is a partition of unity (sibson_weights.hpp); anything else is not ours.
  const double* value = w.weights.valuePtr();
  for (int r = 0; r < rows; ++r) {
    double sum = 0;
    for (int k = outer[r]; k < outer[r + 1]; ++k) {
      if (!std::isfinite(value[k]) || value[k] < 0) return std::nullopt;
      sum += value[k];
    }
    if (!(std::abs(sum - 1.0) <= kRowSumTolerance)) return std::nullopt;
  }
  w.sibson_count = static_cast<std::size_t>((*row)->sibson);
  w.barycentric_count = static_cast<std::size_t>((*row)->barycentric);
  w.nearest_count = static_cast<std::size_t>((*row)->nearest);
  return w;
}

std::expected<void, store::StoreError> WeightsCache::save(const std::string& key, mesh::Part part, const SibsonWeights& w) {
  Weights m = w.weights;
  m.makeCompressed();
  const std::int32_t header[3] = {static_cast<std::int32_t>(m.rows()), static_cast<std::int32_t>(m.cols()),
                                  static_cast<std::int32_t>(m.nonZeros())};
  std::vector<unsigned char> blob;
  append(blob, header, 3);
  append(blob, m.outerIndexPtr(), static_cast<std::size_t>(m.rows()) + 1);
  append(blob, m.innerIndexPtr(), static_cast<std::size_t>(m.nonZeros()));
  append(blob, m.valuePtr(), static_cast<std::size_t>(m.nonZeros()));
  store::HeadWeights row{std::string(part_name(part)),
                         m.rows(),
                         m.cols(),
                         static_cast<std::int64_t>(w.sibson_count),
                         static_cast<std::int64_t>(w.barycentric_count),
                         static_cast<std::int64_t>(w.nearest_count),
                         std::move(blob)};
  return store::save_head_weights(*db_, key, row);
}

}  // namespace fayin::deform
