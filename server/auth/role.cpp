#include "auth/role.hpp"

#include <array>
#include <utility>

namespace fayin::auth {
namespace {

constexpr std::array<std::pair<Role, std::string_view>, 4> kRoleNames = {{
    {Role::admin, "admin"},
    {Role::teacher, "teacher"},
    {Role::rater, "rater"},
    {Role::child, "child"},
}};

}  // namespace

std::optional<Role> parse_role(std::string_view text) {
  for (const auto& [role, name] : kRoleNames)
    if (name == text) return role;
  return std::nullopt;
}

std::string_view to_string(Role role) {
  for (const auto& [r, name] : kRoleNames)
    if (r == role) return name;
  return "unknown";
}

}  // namespace fayin::auth
