# Server-side rendering (DESIGN §1 render/, docs/render.md): a headless EGL context on Mesa's surfaceless
# platform, the browser's head drawn from a clip's wire frames into a framebuffer object, PNG encoding, contact
# sheets and the render thread's service. Only this library sees EGL, GL and libpng headers, and only in .cpp files.
find_package(PNG REQUIRED)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(GLESV2 REQUIRED IMPORTED_TARGET glesv2)
find_package(Threads REQUIRED)
add_library(fayin_render STATIC
  request.cpp
  image.cpp
  png.cpp
  egl_context.cpp
  camera.cpp
  part_style.cpp
  posed_head.cpp
  sheet.cpp
  renderer.cpp
  render_service.cpp)
target_include_directories(fayin_render PUBLIC "${PROJECT_SOURCE_DIR}/server")
target_link_libraries(fayin_render PUBLIC fayin_stream fayin_mesh Eigen3::Eigen
  PRIVATE PkgConfig::EGL PkgConfig::GLESV2 PNG::PNG Threads::Threads spdlog::spdlog fmt::fmt)
