#include "auth/child_code.hpp"

#include "auth/random.hpp"

namespace fayin::auth {

std::string new_child_code() {
  std::string code = random_string(kChildCodeAlphabet, kChildCodeLength);
  code.insert(kChildCodeLength / 2, 1, '-');
  return code;
}

std::optional<std::string> normalize_child_code(std::string_view typed) {
  std::string code;
  for (char c : typed) {
    if (c == '-' || c == ' ') continue;
    if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
    if (kChildCodeAlphabet.find(c) == std::string_view::npos) return std::nullopt;
    if (code.size() == kChildCodeLength) return std::nullopt;
    code.push_back(c);
  }
  if (code.size() != kChildCodeLength) return std::nullopt;
  return code;
}

}  // namespace fayin::auth
