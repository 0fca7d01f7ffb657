# Streaming (DESIGN §4): quantization, the frame codec and wire messages, heads ready to stream, clips
# (synthesized, deformed and encoded once) and their cache. No Beast here: ws/ sends what this library encodes.
find_package(meshoptimizer REQUIRED)
add_library(fayin_stream STATIC
  quantize.cpp
  basis.cpp
  frame_codec.cpp
  wire.cpp
  head_model.cpp
  clip.cpp
  frame_maker.cpp
  clip_maker.cpp
  clip_cache.cpp)
target_include_directories(fayin_stream PUBLIC "${PROJECT_SOURCE_DIR}/server")
target_link_libraries(fayin_stream PUBLIC fayin_mesh fayin_deform fayin_pipeline fayin_store Eigen3::Eigen
  PRIVATE fayin_report fayin_audio meshoptimizer::meshoptimizer fmt::fmt nlohmann_json::nlohmann_json)
