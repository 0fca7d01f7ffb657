#pragma once
// The cache of DFFD weights in the SQLite store (table head_weights, schema/003_head_weights.sql, kept by
// store/head_weights.hpp; this file encodes W as its blob and checks what it loads): binding a 30k-vertex head
// takes seconds, so W is computed once per head and reused across restarts. Only whole-part
// weights of bind_head are cached; weights of other point sets (sibson_weights on arbitrary points, e.g. the
// tests' probes) are not.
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

  // The cached weights for key, nullopt on a miss; a row of other dimensions, a malformed blob or values that
  // are not weights (not finite, negative, a row not summing to 1 within 1e-9) are misses too, so the part is
  // bound again and the row replaced. An error only when the store fails.
  std::expected<std::optional<SibsonWeights>, store::StoreError> load(const std::string& key, int rows, int cols);
  std::expected<void, store::StoreError> save(const std::string& key, mesh::Part part, const SibsonWeights& w);

 private:
  store::Database* db_;
};

}  // namespace fayin::deform
