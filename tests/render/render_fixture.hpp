#pragma once
// What the render tests share: one clip maker on a store in the temp directory (so a head's weights are
// bound once and cached across test processes), clips of short texts with table timing (no espeak variance),
// a renderer, and pixel counts. Tests skip, saying why, on a machine without EGL.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "render/image.hpp"
#include "render/part_style.hpp"
#include "render/renderer.hpp"
#include "stream/clip_maker.hpp"
#include "support/paths.hpp"

namespace fayin::render::testing {

inline std::string test_db_path() {
  return (std::filesystem::path(::fayin::testing::build_scratch_dir()) / "fayin_render_test.db").string();
}

inline stream::ClipMaker& clip_maker() {
  static std::unique_ptr<stream::ClipMaker> maker = [] {
    auto m = stream::ClipMaker::open(test_db_path());
    if (!m) {
      ADD_FAILURE() << "clip maker: " << m.error();
      std::abort();
    }
    return std::move(*m);
  }();
  return *maker;
}

inline std::shared_ptr<const stream::Clip> make_clip(const std::string& text) {
  stream::ClipRequest request;
  request.text = text;
  request.timing = pipeline::TimingSource::table;
  auto clip = clip_maker().make(request);
  if (!clip) {
    ADD_FAILURE() << text << ": " << clip.error().message;
    return nullptr;
  }
  return *clip;
}

// The renderer of this test process, created once on the main thread; null when EGL is absent.
inline Renderer* renderer(std::string* why = nullptr) {
  static std::string reason;
  static std::unique_ptr<Renderer> r = [] {
    auto created = Renderer::create();
    if (!created) {
      reason = created.error();
      return std::unique_ptr<Renderer>();
    }
    return std::move(*created);
  }();
  if (why != nullptr) *why = reason;
  return r.get();
}

#define FAYIN_REQUIRE_EGL()                                                                     \
  do {                                                                                          \
    std::string why_;                                                                           \
    if (::fayin::render::testing::renderer(&why_) == nullptr)                                   \
      GTEST_SKIP() << "no headless EGL on this machine (" << why_ << "): rendering not tested"; \
  } while (0)

// A pixel that differs from the background by more than tol in some channel.
inline bool is_background(const Image& image, int x, int y, int tol = 6) {
  const std::size_t o = image.offset(x, y);
  for (int c = 0; c < 3; ++c)
    if (std::abs(int(image.rgba[o + static_cast<std::size_t>(c)]) - int(kBackgroundSrgb[static_cast<std::size_t>(c)])) > tol) return false;
  return true;
}

inline int count_foreground(const Image& image, int x0, int y0, int x1, int y1) {
  int n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) n += is_background(image, x, y) ? 0 : 1;
  return n;
}

inline int count_foreground(const Image& image) { return count_foreground(image, 0, 0, image.width, image.height); }

// The key time of a clip's first phoneme (its initial's: z, zh).
inline double first_key_time(const stream::Clip& clip) { return clip.timeline.phonemes.front().key_s; }

// text's clip (make_clip) drawn at its first phoneme's key frame in view, 640 x 480; nullopt, with the test
// failed, when the clip or the drawing fails.
inline std::optional<Image> first_key_frame(const std::string& text, View view) {
  auto clip = make_clip(text);
  if (!clip) return std::nullopt;
  auto image = renderer()->render_frame(*clip, first_key_time(*clip), view, 640, 480);
  if (!image) {
    ADD_FAILURE() << text << ": " << image.error().message;
    return std::nullopt;
  }
  return std::move(*image);
}

}  // namespace fayin::render::testing
