#pragma once
// A whole file's bytes, as the tests read back what a program wrote or a fixture they feed one.
#include <filesystem>
#include <string>

namespace fayin::testing {

// The file's bytes (binary, nothing translated); empty when it cannot be opened.
std::string read_file(const std::filesystem::path& path);

}  // namespace fayin::testing
