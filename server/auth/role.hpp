#pragma once
// The four roles of docs/accounts.md: admin (users, audit log), teacher (their children's records and
// drills), rater (rates attempts, no records), child (its own drills; signs in with a code, no password).
#include <optional>
#include <string_view>

namespace fayin::auth {

enum class Role { admin, teacher, rater, child };

// "admin", "teacher", "rater", "child" (exactly, lower-case); nullopt for anything else.
std::optional<Role> parse_role(std::string_view text);
std::string_view to_string(Role role);

}  // namespace fayin::auth
