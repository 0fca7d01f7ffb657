# Test helpers: a software rasterizer (to look at heads, and to test what a view shows) and an
# independent structural .glb validator.
add_library(fayin_mesh_testing STATIC render.cpp glb_validator.cpp)
target_include_directories(fayin_mesh_testing PUBLIC "${PROJECT_SOURCE_DIR}/tests")
target_link_libraries(fayin_mesh_testing PUBLIC fayin_mesh nlohmann_json::nlohmann_json)

fayin_add_test(mesh_tests
  SOURCES default_head_test.cpp obj_test.cpp gltf_test.cpp manifest_test.cpp
  LIBS fayin_mesh fayin_mesh_testing fayin_store)
fayin_add_test(head_export_tests
  SOURCES head_export_test.cpp
  LIBS fayin_mesh_testing)

# Looking at the head: mesh_preview DIR writes front, side and inner views as PNG (not a test).
add_executable(mesh_preview preview_main.cpp)
target_link_libraries(mesh_preview PRIVATE fayin_mesh_testing fayin_store)
