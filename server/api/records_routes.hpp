#pragma once
// Children, their error records and attempt audio, the paper's §2 analysis, drills, assignments and a child's
// plays under /api/v1 (docs/records.md; the handlers are api/records_handlers.hpp's): who may reach which child
// (a teacher asking for another teacher's child gets 404, like an id that does not exist), the audit entry of
// every read and change of a child's data (ids only), and the 422 naming the field of a bad body, with nothing
// stored. No Beast.
#include <cstddef>

#include "api/auth_routes.hpp"
#include "http/router.hpp"

namespace fayin::api {

struct RecordsServices {
  // Session checks (authorize), the records, child codes and the audit log: quick statements on auth.db
  // under auth.db_mutex. The analysis is computed after the lock is released.
  AuthServices auth;
};

void add_records_routes(http::Router& router, RecordsServices services);

// The proposed drill (GET /children/{id}/proposed-drill): the child's most confused pairs, then its most
// fallible texts that are in none of those pairs.
inline constexpr int kProposedPairs = 5;
inline constexpr int kProposedPairRepetitions = 3;
inline constexpr int kProposedTexts = 5;
inline constexpr int kProposedTextRepetitions = 2;
// Ids one GET /analysis?children= may name.
inline constexpr std::size_t kMaxAnalysisChildren = 1000;

}  // namespace fayin::api
