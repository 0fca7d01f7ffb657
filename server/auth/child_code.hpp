#pragma once
// The short codes a child signs in with: 8 characters a teacher can read aloud and a child can type on a
// tablet, from an alphabet without the look-alikes 0 O 1 I L, shown in two groups of four ("K7QM-X2PD").
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace fayin::auth {

inline constexpr std::string_view kChildCodeAlphabet = "23456789ABCDEFGHJKMNPQRSTUVWXYZ";  // 31 characters
inline constexpr std::size_t kChildCodeLength = 8;                                         // 31^8 ~ 8.5e11 (39.6 bits)

// A random code in its display form "XXXX-XXXX".
std::string new_child_code();

// The 8 characters of a typed code (case, spaces and dashes ignored: "k7qm x2pd" -> "K7QMX2PD"), or nullopt
// when it cannot be a code (wrong length, a character outside the alphabet).
std::optional<std::string> normalize_child_code(std::string_view typed);

}  // namespace fayin::auth
