#include "deform/weights_cache.hpp"

#include <sqlite3.h>

#include <fmt/format.h>
#include <bit>
#include <cmath>
#include <cstring>
#include <memory>
#include <span>
#include <vector>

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

struct StmtCloser {
  void operator()(sqlite3_stmt* s) const { sqlite3_finalize(s); }
};
using Stmt = std::unique_ptr<sqlite3_stmt, StmtCloser>;

store::StoreError sql_error(store::Database& db, std::string_view what) {
  return store::StoreError{fmt::format("store: {}: {}: {}", db.name(), what, sqlite3_errmsg(db.handle()))};
}

std::expected<Stmt, store::StoreError> prepare(store::Database& db, std::string_view sql) {
  sqlite3_stmt* raw = nullptr;
  if (sqlite3_prepare_v2(db.handle(), sql.data(), static_cast<int>(sql.size()), &raw, nullptr) != SQLITE_OK)
    return std::unexpected(sql_error(db, "head_weights"));
  return Stmt(raw);
}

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
  auto stmt = prepare(*db_, "SELECT rows, cols, sibson, barycentric, nearest, weights FROM head_weights WHERE key = ?1");
  if (!stmt) return std::unexpected(stmt.error());
  sqlite3_stmt* s = stmt->get();
  sqlite3_bind_text(s, 1, key.data(), static_cast<int>(key.size()), SQLITE_TRANSIENT);
  const int rc = sqlite3_step(s);
  if (rc == SQLITE_DONE) return std::nullopt;
  if (rc != SQLITE_ROW) return std::unexpected(sql_error(*db_, "head_weights"));
  if (sqlite3_column_int(s, 0) != rows || sqlite3_column_int(s, 1) != cols) return std::nullopt;  // a hash collision

  const auto* blob = static_cast<const unsigned char*>(sqlite3_column_blob(s, 5));
  const auto size = static_cast<std::size_t>(sqlite3_column_bytes(s, 5));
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
  w.sibson_count = static_cast<std::size_t>(sqlite3_column_int64(s, 2));
  w.barycentric_count = static_cast<std::size_t>(sqlite3_column_int64(s, 3));
  w.nearest_count = static_cast<std::size_t>(sqlite3_column_int64(s, 4));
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
  return db_->transaction([&]() -> std::expected<void, store::StoreError> {
    auto stmt = prepare(*db_,
                        "INSERT OR REPLACE INTO head_weights (key, part, rows, cols, sibson, barycentric, nearest, weights) "
                        "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)");
    if (!stmt) return std::unexpected(stmt.error());
    sqlite3_stmt* s = stmt->get();
    const std::string_view name = part_name(part);
    sqlite3_bind_text(s, 1, key.data(), static_cast<int>(key.size()), SQLITE_TRANSIENT);
    sqlite3_bind_text(s, 2, name.data(), static_cast<int>(name.size()), SQLITE_STATIC);
    sqlite3_bind_int64(s, 3, m.rows());
    sqlite3_bind_int64(s, 4, m.cols());
    sqlite3_bind_int64(s, 5, static_cast<sqlite3_int64>(w.sibson_count));
    sqlite3_bind_int64(s, 6, static_cast<sqlite3_int64>(w.barycentric_count));
    sqlite3_bind_int64(s, 7, static_cast<sqlite3_int64>(w.nearest_count));
    sqlite3_bind_blob64(s, 8, blob.data(), blob.size(), SQLITE_STATIC);
    if (sqlite3_step(s) != SQLITE_DONE) return std::unexpected(sql_error(*db_, "head_weights"));
    return {};
  });
}

}  // namespace fayin::deform
