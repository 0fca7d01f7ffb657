# Head model: part meshes, the procedural default head, OBJ and glTF binary io, file heads from a manifest.
# Needs the standard library, Eigen, the sensor types and nlohmann_json (manifests, glTF); no CGAL here.
add_library(fayin_mesh STATIC
  mesh.cpp
  geometry.cpp
  tube.cpp
  landmarks.cpp
  default_head.cpp
  obj.cpp
  json_parse.cpp
  gltf.cpp
  manifest.cpp)
target_include_directories(fayin_mesh PUBLIC "${PROJECT_SOURCE_DIR}/server")
target_link_libraries(fayin_mesh PUBLIC Eigen3::Eigen fayin_synth PRIVATE nlohmann_json::nlohmann_json)
