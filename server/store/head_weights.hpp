#pragma once
// The head_weights table (schema/003_head_weights.sql): one head part's cached DFFD weights by key, as a blob.
// The store keeps the blob as given; what it encodes, and whether a loaded one is still weights, is
// deform/weights_cache.cpp's to say.
#include <cstdint>
#include <expected>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "store/database.hpp"

namespace fayin::store {

struct HeadWeights {
  std::string part;  // the mesh part's name ("tongue")
  std::int64_t rows = 0;
  std::int64_t cols = 0;
  std::int64_t sibson = 0;       // vertices with CGAL's Sibson coordinates
  std::int64_t barycentric = 0;  // fell back to their tetrahedron's barycentric ones
  std::int64_t nearest = 0;      // fell back to the nearest control
  std::vector<unsigned char> weights;
};

// The row of key, nullopt when there is none; an error only when the store fails.
std::expected<std::optional<HeadWeights>, StoreError> load_head_weights(Database& db, std::string_view key);

// Stores row under key, replacing any row it had, in one transaction (a savepoint inside another).
std::expected<void, StoreError> save_head_weights(Database& db, std::string_view key, const HeadWeights& row);

}  // namespace fayin::store
