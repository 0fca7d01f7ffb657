#pragma once
// The failure of reading or building a head: one lower-case line naming the input and the problem
// ("mesh: tongue.obj:12: face index 40 out of range (30 vertices)").
#include <string>

namespace fayin::mesh {

struct MeshError {
  std::string message;
};

}  // namespace fayin::mesh
