#pragma once
// A structural glTF 2.0 binary validator, written independently of mesh/gltf.cpp: returns the problems
// found (empty when the file is valid in the respects checked).
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace fayin::testing {

struct GlbReport {
  std::vector<std::string> problems;
  nlohmann::json json;
  std::string_view bin;
};

GlbReport validate_glb(std::string_view bytes);

}  // namespace fayin::testing
