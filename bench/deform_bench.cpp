// Deformation: binding time (Sibson weights) of the default head and of the MakeHuman set when ../shared is
// present, frame throughput in frames/s and in GB/s of memory traffic, and a STREAM-style triad measured in
// the same run, with the ratio of the two printed at the end.
// Run: build/release/bench/fayin_deform_bench  (the MakeHuman set is read from FAYIN_SHARED_DIR, ../shared)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <vector>

#include "deform/head_binding.hpp"
#include "deform/head_frame.hpp"
#include "mesh/default_head.hpp"
#include "mesh/manifest.hpp"
#include "pipeline/utterance.hpp"
#include "store/default_speaker.hpp"

namespace {

using namespace fayin;

// Triad arrays: 3 x 8 Mi doubles = 192 MiB, far beyond any last-level cache.
constexpr std::size_t kTriadElements = std::size_t{8} << 20;

double g_triad_bytes_per_s = 0;
double g_frame_bytes_per_s = 0;
double g_frames_per_s = 0;
std::size_t g_frame_bytes = 0;

const synth::Speaker& speaker() {
  static const synth::Speaker s = *store::default_speaker();
  return s;
}

const mesh::Head& default_head() {
  static const mesh::Head h = mesh::default_head(speaker().rest_mm);
  return h;
}

// Binds the head once per iteration and reports how many vertices DFFD covers and how many fell back.
void bind_repeatedly(benchmark::State& state, const mesh::Head& head) {
  std::size_t vertices = 0, failed = 0;
  for (auto _ : state) {
    auto b = deform::bind_head(head);
    if (!b) {
      state.SkipWithError(b.error().message.c_str());
      return;
    }
    vertices = 0;
    for (const auto& p : b->parts) vertices += static_cast<std::size_t>(p.weights.weights.rows());
    failed = b->failed_coordinates();
  }
  state.counters["dffd_vertices"] = static_cast<double>(vertices);
  state.counters["failed_coords"] = static_cast<double>(failed);
}

void BM_BindDefaultHead(benchmark::State& state) { bind_repeatedly(state, default_head()); }
BENCHMARK(BM_BindDefaultHead)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_BindMakeHuman(benchmark::State& state) {
  const std::filesystem::path assets = std::filesystem::path(FAYIN_SHARED_DIR) / "assets" / "makehuman";
  const std::filesystem::path manifest = std::filesystem::path(FAYIN_SOURCE_DIR) / "data" / "heads" / "makehuman.json";
  auto loaded = mesh::load_head_manifest(manifest, assets, speaker().rest_mm);
  if (!loaded) {
    state.SkipWithError(("makehuman not loadable: " + loaded.error().message).c_str());
    return;
  }
  bind_repeatedly(state, loaded->head);
}
BENCHMARK(BM_BindMakeHuman)->Unit(benchmark::kMillisecond)->Iterations(3);

// The bytes one frame reads and writes: per DFFD part its drive matrix (values, columns, row starts, row
// numbers) and X0 and X of the rows it moves, which the tongue's clamp then reads and writes once more; per
// rigid or bent part X0 and X. Fixed parts and vertices no moving control weighs are not touched.
std::size_t frame_bytes(const mesh::Head& head, const deform::HeadBinding& b) {
  std::size_t bytes = 0;
  for (std::size_t i = 0; i < head.parts.size(); ++i) {
    const auto v = static_cast<std::size_t>(head.parts[i].vertices_mm.rows());
    const auto& pb = b.parts[i];
    switch (pb.motion) {
      case deform::Motion::dffd: {
        const auto nnz = static_cast<std::size_t>(pb.drive.weights.nonZeros());
        const std::size_t rows = pb.drive.rows.size();
        bytes += nnz * (sizeof(double) + sizeof(int)) + (2 * rows + 1) * sizeof(int) + 2 * rows * 3 * sizeof(double);
        if (head.parts[i].part == mesh::Part::tongue) bytes += 2 * rows * 3 * sizeof(double);
        break;
      }
      case deform::Motion::jaw:
      case deform::Motion::velum: bytes += 2 * v * 3 * sizeof(double); break;
      case deform::Motion::fixed: break;
    }
  }
  return bytes;
}

// The text whose frames BM_DeformFrame and BM_PalateContacts time: the Table 1 sibilants, table timing, 60 fps.
std::expected<pipeline::Utterance, pipeline::PipelineError> frame_text() {
  pipeline::UtteranceRequest request;
  request.text = "zhī chī shī zī cī sī";
  request.timing = pipeline::TimingSource::table;
  request.synthesis.fps = 60;
  return pipeline::synthesize_utterance(request, speaker());
}

void BM_DeformFrame(benchmark::State& state) {
  const mesh::Head& head = default_head();
  auto binding = deform::bind_head(head);
  auto u = frame_text();
  if (!binding || !u) {
    state.SkipWithError("bind or synthesis failed");
    return;
  }
  const std::vector<deform::FrameInput> inputs = deform::frame_inputs(u->trajectories, u->timeline, deform::JawFloor::vowels);
  deform::HeadFrame frame;
  std::size_t f = 0;
  for (auto _ : state) {
    deform::deform_head(head, *binding, inputs[f], frame);
    benchmark::DoNotOptimize(frame.parts.data());
    benchmark::ClobberMemory();
    f = (f + 1) % inputs.size();
  }
  g_frame_bytes = frame_bytes(head, *binding);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * g_frame_bytes));
  state.counters["frame_MB"] = static_cast<double>(g_frame_bytes) / 1e6;
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DeformFrame)->Unit(benchmark::kMicrosecond)->UseRealTime();

// The default head bound, and its tongue in every frame of BM_DeformFrame's text (deformed once, before timing),
// for the benchmarks of one step of a frame.
struct TongueFrames {
  std::optional<deform::HeadBinding> binding;
  std::vector<deform::Points> tongues;
  std::vector<double> bracing;  // each frame's tongue_bracing
  std::vector<double> seal;     // and tongue_seal
  std::size_t touching = 0;     // frames whose tongue touches the palate
};

// braced: the tongues as deform_head leaves them; otherwise as the DFFD does, before the sides' bracing.
TongueFrames tongue_frames(bool braced) {
  TongueFrames t;
  const mesh::Head& head = default_head();
  auto binding = deform::bind_head(head);
  auto u = frame_text();
  if (!binding || !u) return t;
  t.binding = std::move(*binding);
  std::size_t tongue = 0;
  while (tongue < head.parts.size() && head.parts[tongue].part != mesh::Part::tongue) ++tongue;
  deform::HeadFrame frame;
  for (deform::FrameInput in : deform::frame_inputs(u->trajectories, u->timeline, deform::JawFloor::vowels)) {
    t.bracing.push_back(in.tongue_bracing);
    t.seal.push_back(in.tongue_seal);
    if (!braced) in.tongue_bracing = 0.0;
    deform::deform_head(head, *t.binding, in, frame);
    t.tongues.push_back(frame.parts[tongue]);
    t.touching += frame.palate_contacts != 0;
  }
  return t;
}

// The palate contacts alone (deform/palate_contact.hpp), on the tongue of every frame of the same text as
// BM_DeformFrame: their share of a frame is this over BM_DeformFrame's time.
void BM_PalateContacts(benchmark::State& state) {
  const TongueFrames t = tongue_frames(true);
  if (!t.binding) {
    state.SkipWithError("bind or synthesis failed");
    return;
  }
  std::size_t f = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(deform::palate_contacts(t.binding->epg, t.binding->roof, t.tongues[f]));
    f = (f + 1) % t.tongues.size();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["frames_touching"] = static_cast<double>(t.touching);
  state.counters["frames"] = static_cast<double>(t.tongues.size());
}
BENCHMARK(BM_PalateContacts)->Unit(benchmark::kMicrosecond)->UseRealTime();

// The tongue sides' bracing alone (deform/tongue_sides.hpp) on the tongue of every frame of the same text as the
// DFFD leaves it, at the frame's own bracing; each call starts from a copy of that tongue (2,234 vertices,
// 54 KB), which is timed too.
void BM_TongueSides(benchmark::State& state) {
  const TongueFrames t = tongue_frames(false);
  if (!t.binding) {
    state.SkipWithError("bind or synthesis failed");
    return;
  }
  deform::Points scratch;
  std::size_t f = 0, moved = 0;
  for (auto _ : state) {
    scratch = t.tongues[f];
    moved += deform::brace_sides(t.binding->tongue_sides, t.bracing[f], t.seal[f], scratch);
    benchmark::DoNotOptimize(scratch.data());
    f = (f + 1) % t.tongues.size();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["side_vertices"] = static_cast<double>(t.binding->tongue_sides.rows.size());
  state.counters["moved_per_frame"] = static_cast<double>(moved) / static_cast<double>(std::max<std::int64_t>(1, state.iterations()));
}
BENCHMARK(BM_TongueSides)->Unit(benchmark::kMicrosecond)->UseRealTime();

// STREAM's triad a = b + s c: 24 bytes per element counted (write-allocate not counted, as STREAM does).
void BM_Triad(benchmark::State& state) {
  std::vector<double> a(kTriadElements, 0.0), b(kTriadElements, 1.0), c(kTriadElements, 2.0);
  const double s = 3.0;
  for (auto _ : state) {
    double* __restrict pa = a.data();
    const double* __restrict pb = b.data();
    const double* __restrict pc = c.data();
    for (std::size_t i = 0; i < kTriadElements; ++i) pa[i] = pb[i] + s * pc[i];
    benchmark::DoNotOptimize(a.data());
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * kTriadElements * 3 * sizeof(double)));
}
BENCHMARK(BM_Triad)->Unit(benchmark::kMillisecond)->UseRealTime();

// Keeps the rates of the two runs that the ratio needs.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.error_occurred || r.real_accumulated_time <= 0) continue;
      const double per_s = static_cast<double>(r.iterations) / r.real_accumulated_time;
      if (r.benchmark_name() == "BM_Triad/real_time")
        g_triad_bytes_per_s = per_s * static_cast<double>(kTriadElements * 3 * sizeof(double));
      if (r.benchmark_name() == "BM_DeformFrame/real_time") {
        g_frames_per_s = per_s;
        g_frame_bytes_per_s = per_s * static_cast<double>(g_frame_bytes);
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  if (g_triad_bytes_per_s > 0 && g_frame_bytes_per_s > 0)
    std::printf("deform: %.0f frames/s, %.2f GB/s of frame traffic (%.2f MB per frame); triad %.2f GB/s; ratio %.0f %%\n", g_frames_per_s,
                g_frame_bytes_per_s / 1e9, static_cast<double>(g_frame_bytes) / 1e6, g_triad_bytes_per_s / 1e9,
                100.0 * g_frame_bytes_per_s / g_triad_bytes_per_s);
  return 0;
}
