#pragma once
// The synchronous renderer: one EGL context, one shader program and the framebuffers, used on the one thread
// that created it (the CLI's main thread, a benchmark, or RenderService's render thread). It draws a clip's
// frame as the browser does (posed_head.hpp, part_style.hpp, camera.hpp), or the midsagittal cutaway, into a
// 4x multisampled framebuffer object, reads it back and encodes PNG.
#include <expected>
#include <memory>
#include <span>
#include <string>

#include "render/camera.hpp"
#include "render/image.hpp"
#include "render/request.hpp"
#include "render/sheet.hpp"

namespace fayin::stream {
struct Clip;
}

namespace fayin::render {

// The camera that draws a single view (View::both draws two: front and side; front is returned for it).
Camera camera_of(View view);

class Renderer {
 public:
  // Creates the EGL context on the calling thread, compiles the shaders and opens the sheet labels' font
  // (label_font.hpp; a missing font is not an error: see labels_off_reason). The error says what is missing:
  // "no EGL display (EGL_BAD_PARAMETER)", "FAYIN_RENDER=off".
  static std::expected<std::unique_ptr<Renderer>, std::string> create();
  ~Renderer();

  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // GL_RENDERER and GL_VERSION of the context.
  const std::string& description() const;
  // "" when sheets are labelled; else why they are not: "no label font: /usr/share/...: cannot open resource
  // (FreeType error 0x01)". Sheets are drawn either way, with empty label strips without a font.
  const std::string& labels_off_reason() const;

  // The frame of the clip nearest t_s (check_frame_request first), width x height; View::both puts the front
  // view in the left width / 2 columns and the side view in the rest.
  std::expected<Image, RenderError> render_frame(const stream::Clip& clip, double t_s, View view, int width, int height);
  // The contact sheet with the given panels per segment (sheet.hpp; check_sheet_request first).
  std::expected<Image, RenderError> render_sheet(const stream::Clip& clip, std::span<const View> views = kDefaultSheetViews);

  // The same, encoded as PNG.
  RenderResult frame_png(const stream::Clip& clip, double t_s, View view, int width, int height);
  RenderResult sheet_png(const stream::Clip& clip, std::span<const View> views = kDefaultSheetViews);

 private:
  struct Gl;
  explicit Renderer(std::unique_ptr<Gl> gl);
  std::unique_ptr<Gl> gl_;
};

}  // namespace fayin::render
