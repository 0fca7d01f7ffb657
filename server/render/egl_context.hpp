#pragma once
// A headless OpenGL ES 3 context on Mesa's surfaceless EGL platform (DESIGN §6): no window, no X or Wayland,
// no GPU needed (llvmpipe draws on the CPU). It is current on the thread that created it, and only there;
// the renderer draws into its own framebuffer object, never into an EGL surface.
#include <expected>
#include <memory>
#include <string>

namespace fayin::render {

class EglContext {
 public:
  // Creates the context and makes it current on the calling thread. Errors say which step failed and EGL's
  // error code: "no EGL display (EGL_BAD_PARAMETER)", "no EGL config with EGL_PBUFFER_BIT and OpenGL ES 3".
  // FAYIN_RENDER=off (request.hpp) fails here too: "FAYIN_RENDER=off".
  static std::expected<std::unique_ptr<EglContext>, std::string> create();
  ~EglContext();

  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  // GL_RENDERER and GL_VERSION, e.g. "llvmpipe (LLVM 15.0.6, 256 bits), OpenGL ES 3.2 Mesa 22.3.6".
  const std::string& description() const { return description_; }

 private:
  EglContext() = default;
  void* display_ = nullptr;  // EGLDisplay
  void* context_ = nullptr;  // EGLContext
  std::string description_;
};

// True when FAYIN_RENDER is "off" (or "0", "false", "no") in the environment.
bool rendering_switched_off();

}  // namespace fayin::render
