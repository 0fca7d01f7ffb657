// Wavefront OBJ (mesh/obj.hpp) from a stream, then every group of a file that reads cut out as a part, as a head
// manifest does with each part's group.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "mesh/obj.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  auto obj = fayin::mesh::read_obj(in, "fuzz.obj");
  if (!obj) return 0;
  (void)fayin::mesh::obj_part(*obj, fayin::mesh::Part::tongue, "", "fuzz.obj");
  for (const std::string& group : obj->groups) (void)fayin::mesh::obj_part(*obj, fayin::mesh::Part::tongue, group, "fuzz.obj");
  return 0;
}
