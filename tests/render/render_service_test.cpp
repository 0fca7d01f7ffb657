// The render service: its own thread and EGL context behind a bounded queue. A full queue answers busy at once,
// bad requests are answered at once, a service switched off (or without EGL) answers unavailable, stop() answers
// what waits, a callback that throws leaves the thread running, and every callback runs exactly once.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <future>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>
#include <vector>

#include "render/png.hpp"
#include "render/render_service.hpp"
#include "render/sheet.hpp"
#include "render_fixture.hpp"

namespace fayin::render {
namespace {

using testing::make_clip;

// Waits for a callback's result.
struct Answer {
  std::promise<RenderResult> promise;
  std::future<RenderResult> future = promise.get_future();
  std::function<void(RenderResult)> callback() {
    return [this](RenderResult r) { promise.set_value(std::move(r)); };
  }
};

TEST(RenderService, RendersAFrameAndASheetOnItsThread) {
  FAYIN_REQUIRE_EGL();
  auto clip = make_clip("zi1");
  ASSERT_TRUE(clip);
  RenderService service({});
  ASSERT_TRUE(service.available()) << service.unavailable_reason();
  EXPECT_EQ(service.unavailable_reason(), "");
  Answer frame, sheet;
  const auto caller = std::this_thread::get_id();
  std::thread::id frame_thread;
  service.frame_png(clip, 0.1, View::both, 300, 200, [&](RenderResult r) {
    frame_thread = std::this_thread::get_id();
    frame.promise.set_value(std::move(r));
  });
  service.sheet_png(clip, sheet.callback());
  auto png = frame.future.get();
  ASSERT_TRUE(png) << png.error().message;
  EXPECT_NE(frame_thread, caller) << "rendered on the service's thread";
  auto image = decode_png(*png);
  ASSERT_TRUE(image) << image.error();
  EXPECT_EQ(image->width, 300);
  EXPECT_EQ(image->height, 200);
  auto sheet_png = sheet.future.get();
  ASSERT_TRUE(sheet_png) << sheet_png.error().message;
  EXPECT_TRUE(decode_png(*sheet_png));
  // The mid view, and a sheet of other views than the default.
  Answer mid, front_sheet;
  service.frame_png(clip, 0.1, View::mid, 320, 240, mid.callback());
  service.sheet_png(clip, {View::front, View::mid}, front_sheet.callback());
  auto mid_png = mid.future.get();
  ASSERT_TRUE(mid_png) << mid_png.error().message;
  auto mid_image = decode_png(*mid_png);
  ASSERT_TRUE(mid_image) << mid_image.error();
  EXPECT_EQ(mid_image->width, 320);
  auto two = front_sheet.future.get();
  ASSERT_TRUE(two) << two.error().message;
  auto two_image = decode_png(*two);
  ASSERT_TRUE(two_image) << two_image.error();
  auto one_image = decode_png(*sheet_png);
  EXPECT_EQ(two_image->height - one_image->height, kSheetCellHeight + kSheetGutterPx) << "one more panel per column";
}

TEST(RenderService, AFullQueueAnswersBusyAtOnce) {
  FAYIN_REQUIRE_EGL();
  auto clip = make_clip("zi1");
  ASSERT_TRUE(clip);
  constexpr std::size_t kPending = 3;
  RenderService service({.enabled = true, .max_pending = kPending});
  ASSERT_TRUE(service.available()) << service.unavailable_reason();
  // The first job's callback holds the render thread until the queue has been filled behind it.
  std::promise<void> entered, release;
  std::shared_future<void> released = release.get_future().share();
  std::atomic<int> answered{0}, rendered{0};
  std::promise<void> all_answered;
  const auto count = [&](const RenderResult& r) {
    rendered += r ? 1 : 0;
    if (++answered == int(kPending) + 1) all_answered.set_value();
  };
  service.frame_png(clip, 0.0, View::front, 64, 64, [&](RenderResult r) {
    count(r);
    entered.set_value();
    released.wait();
  });
  entered.get_future().wait();
  for (std::size_t i = 0; i < kPending; ++i) service.frame_png(clip, 0.0, View::side, 64, 64, [&](RenderResult r) { count(r); });
  std::optional<RenderResult> refused;
  service.frame_png(clip, 0.0, View::side, 64, 64, [&](RenderResult r) { refused = std::move(r); });
  ASSERT_TRUE(refused.has_value()) << "a full queue answers before frame_png returns";
  ASSERT_FALSE(*refused);
  EXPECT_EQ(refused->error().kind, RenderError::Kind::busy);
  std::optional<RenderResult> sheet_refused;
  service.sheet_png(clip, [&](RenderResult r) { sheet_refused = std::move(r); });
  ASSERT_TRUE(sheet_refused.has_value() && !*sheet_refused);
  EXPECT_EQ(sheet_refused->error().kind, RenderError::Kind::busy);
  release.set_value();
  // Every queued job is rendered once the thread goes on; none is lost or answered twice (the destructor
  // joins the thread, so no answer can come after the count).
  all_answered.get_future().wait();
  service.stop();
  EXPECT_EQ(answered.load(), int(kPending) + 1);
  EXPECT_EQ(rendered.load(), int(kPending) + 1);
}

TEST(RenderService, BadRequestsAreAnsweredAtOnceNamingTheField) {
  FAYIN_REQUIRE_EGL();
  auto clip = make_clip("zi1");
  ASSERT_TRUE(clip);
  RenderService service({});
  ASSERT_TRUE(service.available());
  const double d = clip->timeline.duration_s;
  struct Case {
    double t;
    int w, h;
    std::string field;
  };
  for (const Case& c : {Case{d + 1.0, 64, 64, "t: "}, Case{-1.0, 64, 64, "t: "}, Case{0.0, 15, 64, "width: "},
                        Case{0.0, 64, kMaxImageSide + 1, "height: "}}) {
    std::optional<RenderResult> r;
    service.frame_png(clip, c.t, View::front, c.w, c.h, [&](RenderResult x) { r = std::move(x); });
    ASSERT_TRUE(r.has_value()) << c.field;
    ASSERT_FALSE(*r);
    EXPECT_EQ(r->error().kind, RenderError::Kind::bad_request);
    EXPECT_EQ(r->error().message.rfind(c.field, 0), 0u) << r->error().message;
  }
  std::optional<RenderResult> bad_views;
  service.sheet_png(clip, {View::both}, [&](RenderResult x) { bad_views = std::move(x); });
  ASSERT_TRUE(bad_views.has_value() && !*bad_views) << "a sheet of bad views is answered at once";
  EXPECT_EQ(bad_views->error().kind, RenderError::Kind::bad_request);
  EXPECT_EQ(bad_views->error().message.rfind("sheet views: ", 0), 0u) << bad_views->error().message;
  std::optional<RenderResult> none;
  service.frame_png(nullptr, 0.0, View::front, 64, 64, [&](RenderResult x) { none = std::move(x); });
  ASSERT_TRUE(none.has_value() && !*none);
  EXPECT_EQ(none->error().kind, RenderError::Kind::bad_request);
}

TEST(RenderService, SwitchedOffItAnswersUnavailableAndSaysWhy) {
  auto clip = make_clip("zi1");
  ASSERT_TRUE(clip);
  {
    RenderService off({.enabled = false});
    EXPECT_FALSE(off.available());
    EXPECT_EQ(off.unavailable_reason().rfind("rendering off: ", 0), 0u) << off.unavailable_reason();
    std::optional<RenderResult> r;
    off.frame_png(clip, 0.0, View::front, 64, 64, [&](RenderResult x) { r = std::move(x); });
    ASSERT_TRUE(r.has_value() && !*r);
    EXPECT_EQ(r->error().kind, RenderError::Kind::unavailable);
    EXPECT_EQ(r->error().message, off.unavailable_reason());
  }
  // FAYIN_RENDER=off: the EGL context is never made, as on a machine without EGL.
  ::setenv(kRenderSwitchVariable, "off", 1);
  RenderService env_off({});
  ::unsetenv(kRenderSwitchVariable);
  EXPECT_FALSE(env_off.available());
  EXPECT_EQ(env_off.unavailable_reason(), "rendering off: FAYIN_RENDER=off");
  std::optional<RenderResult> r;
  env_off.sheet_png(clip, [&](RenderResult x) { r = std::move(x); });
  ASSERT_TRUE(r.has_value() && !*r);
  EXPECT_EQ(r->error().kind, RenderError::Kind::unavailable);
}

TEST(RenderService, StoppingAnswersTheQueuedJobsUnavailable) {
  FAYIN_REQUIRE_EGL();
  auto clip = make_clip("zi1");
  ASSERT_TRUE(clip);
  std::vector<RenderError::Kind> kinds;
  int drawn = 0;  // the counts are written by the render thread and by stop() on this one, never at once
  std::promise<void> entered, release;
  std::shared_future<void> released = release.get_future().share();
  {
    RenderService service({.enabled = true, .max_pending = 8});
    ASSERT_TRUE(service.available());
    service.frame_png(clip, 0.0, View::front, 64, 64, [&](RenderResult r) {
      drawn += r ? 1 : 0;
      entered.set_value();
      released.wait();
    });
    entered.get_future().wait();
    for (int i = 0; i < 4; ++i)
      service.frame_png(clip, 0.0, View::front, 64, 64, [&](RenderResult r) {
        if (r)
          ++drawn;
        else
          kinds.push_back(r.error().kind);
      });
    // The render thread is held in the first callback: stop() answers the four queued jobs here and now.
    service.stop();
    ASSERT_EQ(kinds.size(), 4u);
    std::optional<RenderResult> late;
    service.sheet_png(clip, [&](RenderResult r) { late = std::move(r); });
    ASSERT_TRUE(late.has_value() && !*late) << "a request after stop() is answered at once";
    EXPECT_EQ(late->error().kind, RenderError::Kind::unavailable);
    EXPECT_NE(late->error().message.find("stopping"), std::string::npos) << late->error().message;
    release.set_value();
  }
  // The job being drawn finished; the queued ones were answered unavailable, every one exactly once.
  EXPECT_EQ(drawn, 1);
  for (RenderError::Kind k : kinds) EXPECT_EQ(k, RenderError::Kind::unavailable);
}

TEST(RenderService, ACallbackThatThrowsDoesNotStopTheThread) {
  FAYIN_REQUIRE_EGL();
  auto clip = make_clip("zi1");
  ASSERT_TRUE(clip);
  RenderService service({});
  ASSERT_TRUE(service.available());
  Answer after;
  service.frame_png(clip, 0.0, View::front, 32, 32, [](RenderResult) { throw std::runtime_error("a callback's bug"); });
  service.frame_png(clip, 0.0, View::front, 32, 32, after.callback());
  const RenderResult r = after.future.get();
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_TRUE(decode_png(*r));
}

}  // namespace
}  // namespace fayin::render
