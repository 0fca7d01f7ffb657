#pragma once
// How an accounts operation fails. The HTTP layer maps kind to a status (400, 404, 409, 401, 429, 500) and
// the command line to an exit code (2 for the input's kinds, 1 for failure), each in one place.
#include <string>

namespace fayin::auth {

struct AuthError {
  enum class Kind {
    bad_input,        // malformed name, short password, wrong role for the operation
    not_found,        // no user (session, code) with that id or name
    conflict,         // the name is taken; the last enabled admin cannot be disabled
    bad_credentials,  // wrong name, password or child code (never says which)
    rate_limited,     // too many failures lately; retry_after_s says when to try again
    failure,          // the store or the machine failed
  };
  Kind kind = Kind::failure;
  std::string message;    // one lower-case line naming the input: "user 'ms.li' already exists"
  int retry_after_s = 0;  // rate_limited only: seconds until an attempt is counted again
};

}  // namespace fayin::auth
