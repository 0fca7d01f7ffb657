#pragma once
// PNG snapshots of a clip on the server (docs/render.md): one frame in the front, side, mid (the midsagittal
// cutaway) or both views, or the clip's contact sheet (every phoneme segment's key frame, labelled, by default
// in the mid view). Rendering is headless EGL on
// Mesa; the context belongs to one thread, so the service owns that thread and a bounded queue of jobs in
// front of it. A full queue answers busy at once rather than letting requests wait without bound; a machine
// without EGL answers unavailable, and everything else keeps working.
//
// No EGL or GL header here: callers (the CLI, the HTTP routes) see only PNG bytes and errors.
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "render/request.hpp"  // View, parse_view, view_name, RenderError, RenderResult, kMaxImageSide

namespace fayin::render {

// Jobs waiting for the render thread, beyond the one it is drawing.
inline constexpr std::size_t kMaxPendingRenders = 16;

class RenderService {
 public:
  struct Options {
    bool enabled = true;  // false: unavailable, no thread, no EGL
    std::size_t max_pending = kMaxPendingRenders;
  };

  // Starts the render thread, creates the EGL context on it and waits for the outcome.
  explicit RenderService(Options options);
  // stop(), then waits for the job being drawn and joins the thread. Callbacks must not outlive what they
  // answer to: the server destroys the service before its io_context.
  ~RenderService();

  // Answers the queued jobs unavailable ("the render service is stopping") and every later request too; the job
  // being drawn finishes. Returns at once, from any thread (the server calls it when shutdown begins).
  void stop();

  RenderService(const RenderService&) = delete;
  RenderService& operator=(const RenderService&) = delete;

  bool available() const;
  // "" when available; else why not, e.g. "rendering off: no EGL display (EGL_BAD_PARAMETER)".
  const std::string& unavailable_reason() const;

  // done is called exactly once: at once (busy, unavailable, bad_request) or later on the render thread. It must
  // not block for long; an exception it throws is logged and dropped (the render thread goes on).
  // t_s in [0, clip duration]; width and height in [kMinImageSide, kMaxImageSide]. For View::both the image is
  // the two views side by side, each width / 2 wide.
  void frame_png(std::shared_ptr<const stream::Clip> clip, double t_s, View view, int width, int height,
                 std::function<void(RenderResult)> done);
  // The contact sheet (sheet.hpp): one column per phoneme segment, its label above its key frame's mid view
  // (kDefaultSheetViews), or above a panel of each of views, top to bottom (a bad_request unless one to three of
  // front, side and mid, each once).
  void sheet_png(std::shared_ptr<const stream::Clip> clip, std::function<void(RenderResult)> done);
  void sheet_png(std::shared_ptr<const stream::Clip> clip, std::vector<View> views, std::function<void(RenderResult)> done);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace fayin::render
