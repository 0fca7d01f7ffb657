#include "render/egl_context.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GLES3/gl3.h>

#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string_view>

#include "render/request.hpp"

namespace fayin::render {
namespace {

std::string egl_error_name(EGLint code) {
  switch (code) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE: return "EGL_BAD_SURFACE";
    default: return "EGL error " + std::to_string(code);
  }
}

std::string failed(std::string_view step) { return std::string(step) + " (" + egl_error_name(eglGetError()) + ")"; }

// Every EglContext of the process shares the one surfaceless display. It is initialized by the first context and
// never terminated: eglTerminate unloads Mesa's driver library, and with it the static data that points at what
// the driver allocated, which LeakSanitizer then reports as leaked from an unknown module (128 bytes, on Debian 12's
// Mesa 22.3.6; docs/reliability.md, "Sanitizers"). The display ends with the process; a later context reuses it.
std::mutex display_mutex;

}  // namespace

bool rendering_switched_off() {
  const char* value = std::getenv(kRenderSwitchVariable);
  if (value == nullptr) return false;
  const std::string_view v = value;
  return v == "off" || v == "0" || v == "false" || v == "no";
}

std::expected<std::unique_ptr<EglContext>, std::string> EglContext::create() {
  if (rendering_switched_off()) return std::unexpected(std::string(kRenderSwitchVariable) + "=" + std::getenv(kRenderSwitchVariable));
  const char* client_extensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (client_extensions == nullptr || std::strstr(client_extensions, "EGL_MESA_platform_surfaceless") == nullptr)
    return std::unexpected(std::string("no EGL display (the EGL library has no EGL_MESA_platform_surfaceless)"));
  auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (get_platform_display == nullptr) return std::unexpected(std::string("no EGL display (no eglGetPlatformDisplayEXT)"));
  EGLDisplay display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (display == EGL_NO_DISPLAY) return std::unexpected(failed("no EGL display"));
  {
    const std::lock_guard lock(display_mutex);
    EGLint major = 0, minor = 0;
    if (!eglInitialize(display, &major, &minor)) return std::unexpected(failed("no EGL display: eglInitialize failed"));
  }
  std::unique_ptr<EglContext> self(new EglContext());
  self->display_ = display;
  auto fail = [&](std::string_view step) {
    std::string message = failed(step);
    self.reset();
    return std::unexpected(std::move(message));
  };
  if (!eglBindAPI(EGL_OPENGL_ES_API)) return fail("eglBindAPI(EGL_OPENGL_ES_API) failed");
  // The default EGL_SURFACE_TYPE (EGL_WINDOW_BIT) matches no config on the surfaceless platform.
  const EGLint config_attributes[] = {EGL_SURFACE_TYPE,
                                      EGL_PBUFFER_BIT,
                                      EGL_RENDERABLE_TYPE,
                                      EGL_OPENGL_ES3_BIT,
                                      EGL_RED_SIZE,
                                      8,
                                      EGL_GREEN_SIZE,
                                      8,
                                      EGL_BLUE_SIZE,
                                      8,
                                      EGL_ALPHA_SIZE,
                                      8,
                                      EGL_NONE};
  EGLConfig config = nullptr;
  EGLint configs = 0;
  if (!eglChooseConfig(display, config_attributes, &config, 1, &configs) || configs < 1)
    return fail("no EGL config with EGL_PBUFFER_BIT and OpenGL ES 3");
  const EGLint context_attributes[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 0, EGL_NONE};
  EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, context_attributes);
  if (context == EGL_NO_CONTEXT) return fail("no OpenGL ES 3 context: eglCreateContext failed");
  self->context_ = context;
  // No surface at all (EGL_KHR_surfaceless_context): the renderer draws into framebuffer objects.
  if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) return fail("eglMakeCurrent without a surface failed");
  const auto gl_string = [](GLenum name) {
    const auto* s = reinterpret_cast<const char*>(glGetString(name));
    return std::string(s != nullptr ? s : "?");
  };
  self->description_ = gl_string(GL_RENDERER) + ", " + gl_string(GL_VERSION);
  return self;
}

EglContext::~EglContext() {
  if (display_ == nullptr) return;
  if (context_ != nullptr) {
    // Unbinds only this context: another one may be current on this thread (a test's renderer, say).
    if (eglGetCurrentContext() == context_) eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display_, context_);
  }
  // The thread's EGL state (its bound API, its last error) goes with its last context, not at thread exit.
  if (eglGetCurrentContext() == EGL_NO_CONTEXT) eglReleaseThread();
}

}  // namespace fayin::render
