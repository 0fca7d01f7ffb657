#pragma once
// The cache of DFFD weights in the SQLite store (table head_weights, schema/003_head_weights.sql): binding a
// 30k-vertex head takes seconds, so W is computed once per head and reused across restarts.
#include <cstdint>
#include <expected>
#include <optional>
#include <string>

#include "deform/control_layout.hpp"
#include "deform/sibson_weights.hpp"
#include "store/database.hpp"

namespace fayin::deform {

// The cache key of a part's weights: 16 hex digits of a 64-bit FNV-1a hash over the layout version, the
// part, its rest vertices and its control points (bit patterns), so any change to either is a miss.
std::string weights_key(const mesh::PartMesh& part, const PartControls& controls);

class WeightsCache {
 public:
  explicit WeightsCache(store::Database& db) : db_(&db) {}

  // The cached weights for key, nullopt on a miss; an error when the store fails or the row is malformed.
  std::expected<std::optional<SibsonWeights>, store::StoreError> load(const std::string& key, int rows, int cols);
  std::expected<void, store::StoreError> save(const std::string& key, mesh::Part part, const SibsonWeights& w);

 private:
  store::Database* db_;
};

}  // namespace fayin::deform
