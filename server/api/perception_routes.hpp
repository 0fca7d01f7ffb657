#pragma once
// Perception tests under /api/v1 (docs/perception.md): configured by a teacher or an admin (a teacher reaches
// only the tests they created; another's answers 404, like an id that does not exist), taken by their raters
// (each only their own trials; a user who is not a rater of the test gets 404), results as JSON and CSV. Creation,
// deletion and every answer are audited (ids only); a bad body answers 422 naming the field, with nothing
// stored. No Beast.
#include "api/auth_routes.hpp"
#include "http/router.hpp"

namespace fayin::api {

struct PerceptionServices {
  // Session checks, the tests and the audit log: statements on auth.db under auth.db_mutex.
  AuthServices auth;
};

void add_perception_routes(http::Router& router, PerceptionServices services);

}  // namespace fayin::api
