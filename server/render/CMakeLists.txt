# Server-side rendering (DESIGN §1 render/, docs/render.md): a headless EGL context on Mesa's surfaceless
# platform, the browser's head drawn from a clip's wire frames into a framebuffer object, the midsagittal
# cutaway, PNG encoding, labelled contact sheets (FreeType) and the render thread's service. Only this library
# sees EGL, GL, libpng and FreeType headers, and only in .cpp files.
find_package(PNG REQUIRED)
find_package(Freetype REQUIRED)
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
  cut_contour.cpp
  airway.cpp
  label_font.cpp
  sheet_label.cpp
  sheet.cpp
  legibility.cpp
  renderer.cpp
  render_service.cpp)
target_include_directories(fayin_render PUBLIC "${PROJECT_SOURCE_DIR}/server")
target_link_libraries(fayin_render PUBLIC fayin_stream fayin_mesh Eigen3::Eigen
  PRIVATE fayin_text PkgConfig::EGL PkgConfig::GLESV2 PNG::PNG Freetype::Freetype Threads::Threads spdlog::spdlog fmt::fmt)
