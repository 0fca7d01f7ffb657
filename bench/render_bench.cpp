// Server-side rendering (docs/render.md): renders per second of one clip frame at 640x480 in the front, side and
// both views (pose + draw + read back, no PNG), the PNG encode of such an image alone, a whole frame_png, and a
// contact sheet. The clip ("zhi1 zi1", table timing) is made once on an in-memory store (binding the head's
// weights first, about 1.5 s). Skips with the reason when the machine has no EGL. Times are wall-clock
// (UseRealTime): llvmpipe draws on its own threads, so the calling thread's CPU time says little.
// Run: build/release/bench/fayin_render_bench
#include <benchmark/benchmark.h>

#include <cstdio>
#include <memory>

#include "render/png.hpp"
#include "render/renderer.hpp"
#include "render/sheet.hpp"
#include "stream/clip_maker.hpp"

namespace {

using namespace fayin;

struct Fixture {
  std::unique_ptr<stream::ClipMaker> maker;
  std::shared_ptr<const stream::Clip> clip;
  std::unique_ptr<render::Renderer> renderer;
  std::string error;
};

// Made on the benchmark's thread (Google Benchmark runs every case on the main thread unless told otherwise),
// which then holds the EGL context.
Fixture& fixture() {
  static Fixture f = [] {
    Fixture x;
    auto renderer = render::Renderer::create();
    if (!renderer) {
      x.error = "no EGL: " + renderer.error();
      return x;
    }
    x.renderer = std::move(*renderer);
    std::fprintf(stderr, "renderer: %s\n", x.renderer->description().c_str());
    auto maker = stream::ClipMaker::open(":memory:");
    if (!maker) {
      x.error = maker.error();
      return x;
    }
    x.maker = std::move(*maker);
    stream::ClipRequest request;
    request.text = "zhi1 zi1";
    request.timing = pipeline::TimingSource::table;
    auto clip = x.maker->make(request);
    if (!clip) {
      x.error = clip.error().message;
      return x;
    }
    x.clip = *clip;
    return x;
  }();
  return f;
}

// The fixture, or null with the case skipped, saying why (no EGL, no clip).
Fixture* fixture_or_skip(benchmark::State& state) {
  Fixture& f = fixture();
  if (f.error.empty()) return &f;
  state.SkipWithError(f.error.c_str());
  return nullptr;
}

void render_view(benchmark::State& state, render::View view) {
  Fixture* ready = fixture_or_skip(state);
  if (ready == nullptr) return;
  Fixture& f = *ready;
  const double t = f.clip->timeline.phonemes.front().key_s;
  for (auto _ : state) {
    auto image = f.renderer->render_frame(*f.clip, t, view, 640, 480);
    if (!image) {
      state.SkipWithError(image.error().message.c_str());
      return;
    }
    benchmark::DoNotOptimize(image->rgba.data());
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_RenderFront640x480(benchmark::State& state) { render_view(state, render::View::front); }
void BM_RenderSide640x480(benchmark::State& state) { render_view(state, render::View::side); }
void BM_RenderBoth640x480(benchmark::State& state) { render_view(state, render::View::both); }
BENCHMARK(BM_RenderFront640x480)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
BENCHMARK(BM_RenderSide640x480)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
BENCHMARK(BM_RenderBoth640x480)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();

void BM_EncodePng640x480(benchmark::State& state) {
  Fixture* ready = fixture_or_skip(state);
  if (ready == nullptr) return;
  Fixture& f = *ready;
  auto image = f.renderer->render_frame(*f.clip, f.clip->timeline.phonemes.front().key_s, render::View::both, 640, 480);
  if (!image) {
    state.SkipWithError(image.error().message.c_str());
    return;
  }
  std::size_t bytes = 0;
  for (auto _ : state) {
    auto png = render::encode_png(*image);
    bytes = png ? png->size() : 0;
    benchmark::DoNotOptimize(bytes);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["png_bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_EncodePng640x480)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();

void BM_FramePngBoth640x480(benchmark::State& state) {
  Fixture* ready = fixture_or_skip(state);
  if (ready == nullptr) return;
  Fixture& f = *ready;
  const double t = f.clip->timeline.phonemes.front().key_s;
  for (auto _ : state) {
    auto png = f.renderer->frame_png(*f.clip, t, render::View::both, 640, 480);
    if (!png) {
      state.SkipWithError(png.error().message.c_str());
      return;
    }
    benchmark::DoNotOptimize(png->data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FramePngBoth640x480)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();

void BM_SheetPng(benchmark::State& state) {
  Fixture* ready = fixture_or_skip(state);
  if (ready == nullptr) return;
  Fixture& f = *ready;
  for (auto _ : state) {
    auto png = f.renderer->sheet_png(*f.clip);
    if (!png) {
      state.SkipWithError(png.error().message.c_str());
      return;
    }
    benchmark::DoNotOptimize(png->data());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["cells"] = static_cast<double>(render::sheet_layout(*f.clip).cells.size());
}
BENCHMARK(BM_SheetPng)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
