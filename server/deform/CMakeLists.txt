# Deformation of the talking head (DESIGN §3): Sibson weights (the only file that includes CGAL), the
# per-part control layout, DFFD frames, the jaw and velum rules, the roof clamp and lower-teeth lift of the tongue, the cache of
# weights in the store (its SQL is store/head_weights.cpp's: no SQLite here).
find_package(CGAL REQUIRED)
add_library(fayin_deform STATIC
  sibson_weights.cpp
  control_layout.cpp
  dffd.cpp
  jaw.cpp
  phoneme_rule.cpp
  velum.cpp
  lips.cpp
  tongue_sides.cpp
  surface_field.cpp
  roof.cpp
  lower_teeth.cpp
  palate_contact.cpp
  weights_cache.cpp
  head_binding.cpp
  head_frame.cpp)
target_include_directories(fayin_deform PUBLIC "${PROJECT_SOURCE_DIR}/server")
target_link_libraries(fayin_deform PUBLIC fayin_mesh fayin_synth fayin_store Eigen3::Eigen PRIVATE fmt::fmt)
# CGAL is included by sibson_weights.cpp alone; header-only in 5.5 (with GMP/MPFR for its exact kernels).
target_link_libraries(fayin_deform PRIVATE CGAL::CGAL)
