// fayin deform TEXT --out DIR: the frames of a text's clip on the talking head, as OBJ files (one per frame,
// every part an object) or one animated binary glTF (clip.glb: a morph target per frame and an animation that
// steps through them at the clip's fps, server/mesh/gltf.hpp), which glTF viewers play.
#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "cli/bind_progress.hpp"
#include "cli/command.hpp"
#include "cli/subcommand.hpp"
#include "cli/synthesized_text.hpp"
#include "cli/timing_option.hpp"
#include "deform/head_binding.hpp"
#include "deform/head_frame.hpp"
#include "deform/weights_cache.hpp"
#include "mesh/default_head.hpp"
#include "mesh/gltf.hpp"
#include "pipeline/utterance.hpp"
#include "store/default_speaker.hpp"
#include "store/speakers.hpp"

namespace fayin::cli {
namespace {

// A clip's frames are files: keep their number bounded (120 s at 120 fps at most).
constexpr double kMaxDeformFps = 120.0;

struct DeformArgs {
  std::string text;
  std::string out_dir;
  std::string format = "obj";
  double fps = 30.0;
  std::string speaker = std::string(store::kDefaultSpeakerId);
  std::string model = "cm";
  std::string timing = "espeak";
  std::string db = kDefaultDbPath;
};

// All parts of one frame as one OBJ file, one object per part (vertex indices offset across objects).
void write_frame_obj(std::ostream& out, const mesh::Head& head, const deform::HeadFrame& frame) {
  out << "# fayin deform frame: mm, EMA head frame (x anterior, y left, z up)\n";
  std::size_t base = 1;
  for (std::size_t i = 0; i < head.parts.size(); ++i) {
    out << "o " << deform::part_name(head.parts[i].part) << '\n';
    const deform::Points& v = frame.parts[i];
    for (Eigen::Index r = 0; r < v.rows(); ++r) out << fmt::format("v {:.4f} {:.4f} {:.4f}\n", v(r, 0), v(r, 1), v(r, 2));
    const mesh::Triangles& t = head.parts[i].triangles;
    for (Eigen::Index r = 0; r < t.rows(); ++r)
      out << fmt::format("f {} {} {}\n", base + static_cast<std::size_t>(t(r, 0)), base + static_cast<std::size_t>(t(r, 1)),
                         base + static_cast<std::size_t>(t(r, 2)));
    base += static_cast<std::size_t>(v.rows());
  }
}

CommandResult run_deform(const DeformArgs& a, std::ostream& out, std::ostream& err) {
  auto model = synth::parse_model(a.model);
  if (!model) return std::unexpected(CommandError{kExitBadInput, "--model: " + model.error()});
  if (a.format != "obj" && a.format != "glb")
    return std::unexpected(CommandError{kExitBadInput, "--format: '" + a.format + "' is not one of obj, glb"});
  if (!(a.fps > 0 && a.fps <= kMaxDeformFps))
    return std::unexpected(CommandError{kExitBadInput, fmt::format("--fps: {} is not in (0, {}]", a.fps, kMaxDeformFps)});
  const auto timing = parse_timing(a.timing);
  if (!timing) return std::unexpected(timing.error());

  pipeline::UtteranceRequest request;
  request.text = a.text;
  request.timing = *timing;
  request.synthesis.model = *model;
  request.synthesis.fps = a.fps;
  // A --out that is a file fails before any store is opened or any weights are bound.
  std::error_code ec;
  if (std::filesystem::exists(a.out_dir, ec) && !std::filesystem::is_directory(a.out_dir, ec))
    return std::unexpected(CommandError{kExitBadInput, "--out: " + a.out_dir + " is not a directory"});
  auto synthesized = synthesize_text(request, a.db, a.speaker, err);
  if (!synthesized) return std::unexpected(synthesized.error());
  std::filesystem::create_directories(a.out_dir, ec);
  if (ec) return std::unexpected(CommandError{kExitFailure, "--out: " + a.out_dir + ": " + ec.message()});
  const synth::Speaker& speaker = synthesized->speaker;
  const pipeline::Utterance& utterance = synthesized->utterance;

  const mesh::Head head = mesh::default_head(speaker.rest_mm);
  deform::WeightsCache cache(synthesized->db);
  deform::BindOptions options;
  options.cache = &cache;
  options.progress = bind_progress(err);
  auto binding = deform::bind_head(head, options);
  if (!binding) return std::unexpected(CommandError{kExitFailure, binding.error().message});

  const std::vector<deform::FrameInput> inputs =
      deform::frame_inputs(utterance.trajectories, utterance.timeline, deform::jaw_floor_for(speaker.provenance));
  deform::HeadFrame frame;
  std::size_t clamped_frames = 0;
  if (a.format == "glb") {
    if (inputs.size() > mesh::kMaxAnimatedFrames)
      return std::unexpected(CommandError{
          kExitBadInput, fmt::format("--format glb: {} frames, at most {} (lower --fps)", inputs.size(), mesh::kMaxAnimatedFrames)});
    mesh::ClipFrames clip;
    clip.fps = a.fps;
    for (const deform::FrameInput& input : inputs) {
      deform::deform_head(head, *binding, input, frame);
      clamped_frames += frame.clamped_vertices > 0 ? 1 : 0;
      std::vector<mesh::Vertices>& positions = clip.positions.emplace_back(head.parts.size());
      for (std::size_t i = 0; i < head.parts.size(); ++i)
        if (binding->parts[i].motion != deform::Motion::fixed) positions[i] = frame.parts[i];
    }
    auto bytes = mesh::write_animated_glb(head, clip);
    if (!bytes) return std::unexpected(CommandError{kExitFailure, bytes.error().message});
    const std::filesystem::path path = std::filesystem::path(a.out_dir) / "clip.glb";
    std::ofstream file(path, std::ios::binary | std::ios::trunc);
    file << *bytes;
    file.flush();
    if (!file) return std::unexpected(CommandError{kExitFailure, "--out: " + path.string() + ": write failed"});
  }
  for (std::size_t f = 0; f < inputs.size() && a.format == "obj"; ++f) {
    deform::deform_head(head, *binding, inputs[f], frame);
    clamped_frames += frame.clamped_vertices > 0 ? 1 : 0;
    const std::filesystem::path path = std::filesystem::path(a.out_dir) / fmt::format("frame_{:05}.obj", f);
    std::ofstream file(path, std::ios::binary | std::ios::trunc);
    if (!file) return std::unexpected(CommandError{kExitFailure, "--out: " + path.string() + ": cannot write"});
    write_frame_obj(file, head, frame);
    file.flush();
    if (!file) return std::unexpected(CommandError{kExitFailure, "--out: " + path.string() + ": write failed"});
  }
  std::size_t dffd_parts = 0;
  for (const deform::PartBinding& p : binding->parts) dffd_parts += p.motion == deform::Motion::dffd ? 1 : 0;
  out << fmt::format(
      "{}: {} frames at {} fps ({}), head '{}' {} vertices; weights of {} of {} deformed parts from the "
      "cache, {} vertices with fallback coordinates; tongue clamped below the roof in {} frames\n",
      a.out_dir, inputs.size(), a.fps, a.format, head.name, head.vertex_count(), binding->cache_hits(), dffd_parts,
      binding->failed_coordinates(), clamped_frames);
  if (speaker.provenance == synth::Provenance::estimate)
    out << "note: speaker '" << speaker.id << "' has estimated targets, not measurements\n";
  return {};
}

}  // namespace

void add_deform_command(CLI::App& app, Action& action) {
  auto [cmd, args] = add_subcommand<DeformArgs>(
      app, action, "deform", "Deform the talking head with a text's synthesized movements and write its frames", run_deform);
  add_text_argument(cmd, args->text);
  cmd->add_option("--out", args->out_dir, "Directory for the frames (frame_00000.obj ... or clip.glb); created when absent")->required();
  cmd->add_option("--format", args->format, "obj (one file per frame, an object per part) or glb (one animated binary glTF, clip.glb)")
      ->capture_default_str();
  cmd->add_option("--fps", args->fps, "Frames per second, (0, 120]")->capture_default_str();
  add_speaker_option(cmd, args->speaker);
  add_model_option(cmd, args->model);
  add_timing_option(cmd, args->timing);
  add_db_option(cmd, args->db, kHeadStoreHelp);
}

}  // namespace fayin::cli
