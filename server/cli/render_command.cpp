// fayin render TEXT --t SECONDS --view front|side|mid|both --out F.png: one frame of a text's clip drawn as the
// browser draws it, or as the midsagittal cutaway, on this machine's headless EGL (docs/render.md); --sheet writes
// the clip's contact sheet instead (every phoneme segment's key frame under its label, in the --sheet-views,
// mid by default). No EGL is a failure of the machine (exit 1); no label font is a warning.
#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>

#include "cli/bind_progress.hpp"
#include "cli/command.hpp"
#include "cli/subcommand.hpp"
#include "cli/timing_option.hpp"
#include "render/posed_head.hpp"
#include "render/renderer.hpp"
#include "render/sheet.hpp"
#include "store/default_speaker.hpp"
#include "stream/clip_maker.hpp"

namespace fayin::cli {
namespace {

struct RenderArgs {
  std::string text;
  std::optional<double> t_s;
  std::string view = "both";
  std::string out;
  int width = render::kDefaultImageWidth;
  int height = render::kDefaultImageHeight;
  bool sheet = false;
  std::string sheet_views = "mid";
  std::string speaker = std::string(store::kDefaultSpeakerId);
  std::string model = "cm";
  std::string timing = "espeak";
  std::string db = kDefaultDbPath;
};

CommandError bad(std::string message) { return {kExitBadInput, std::move(message)}; }

// --out must name a file in an existing directory; checked before anything is synthesized or drawn.
std::optional<CommandError> check_out(const std::string& out) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path path(out);
  if (fs::is_directory(path, ec)) return bad("--out: " + out + " is a directory");
  const fs::path parent = path.has_parent_path() ? path.parent_path() : fs::path(".");
  if (!fs::is_directory(parent, ec)) return bad("--out: " + out + ": directory " + parent.string() + " does not exist");
  return std::nullopt;
}

CommandResult run_render(const RenderArgs& a, std::ostream& out, std::ostream& err) {
  const std::optional<render::View> view = render::parse_view(a.view);
  if (!view) return std::unexpected(bad("--view: '" + a.view + "' is not one of front, side, mid, both"));
  auto sheet_views = render::parse_sheet_views(a.sheet_views);
  if (!sheet_views) return std::unexpected(bad("--sheet-views: " + sheet_views.error()));
  auto model = synth::parse_model(a.model);
  if (!model) return std::unexpected(bad("--model: " + model.error()));
  const auto timing = parse_timing(a.timing);
  if (!timing) return std::unexpected(timing.error());
  if (!a.sheet && !a.t_s) return std::unexpected(bad("--t: required (the clip time in seconds) unless --sheet"));
  // Checked before the clip is made; whether t is inside the clip is known only once it is.
  if (a.t_s && !(std::isfinite(*a.t_s) && *a.t_s >= 0.0))
    return std::unexpected(bad(fmt::format("--t: {} is not a time in seconds (a number >= 0)", *a.t_s)));
  for (const auto& [field, side] : {std::pair{"--width", a.width}, std::pair{"--height", a.height}})
    if (side < render::kMinImageSide || side > render::kMaxImageSide)
      return std::unexpected(
          bad(fmt::format("{}: {} pixels is not in [{}, {}]", field, side, render::kMinImageSide, render::kMaxImageSide)));
  if (auto bad_out = check_out(a.out)) return std::unexpected(*bad_out);

  // EGL before synthesis: a machine that cannot draw says so at once.
  auto renderer = render::Renderer::create();
  if (!renderer) return std::unexpected(CommandError{kExitFailure, "render: rendering off: " + renderer.error()});

  auto maker = stream::ClipMaker::open(a.db, bind_progress(err));
  if (!maker) return std::unexpected(CommandError{kExitFailure, "--db: " + a.db + ": " + maker.error()});
  stream::ClipRequest request;
  request.text = a.text;
  request.speaker = a.speaker;
  request.model = *model;
  request.timing = *timing;
  auto clip = (*maker)->make(request);
  if (!clip)
    return std::unexpected(
        CommandError{clip.error().kind == stream::ClipError::Kind::failure ? kExitFailure : kExitBadInput, clip.error().message});
  for (const std::string& warning : (*clip)->warnings) err << "fayin: warning: " << warning << '\n';

  render::RenderResult png =
      a.sheet ? (*renderer)->sheet_png(**clip, *sheet_views) : (*renderer)->frame_png(**clip, *a.t_s, *view, a.width, a.height);
  if (!png) {
    const render::RenderError& e = png.error();
    // A t outside the clip is the caller's; anything else that fails on a fine request is the machine's.
    const int code = e.kind == render::RenderError::Kind::bad_request ? kExitBadInput : kExitFailure;
    return std::unexpected(CommandError{code, (e.kind == render::RenderError::Kind::bad_request && !a.sheet ? "--" : "") + e.message});
  }
  std::ofstream file(a.out, std::ios::binary | std::ios::trunc);
  if (!file) return std::unexpected(bad("--out: " + a.out + ": cannot write"));
  file << *png;
  file.close();
  if (!file) {
    // A truncated PNG left behind would pass for a picture in a directory listing.
    std::error_code ignored;
    std::filesystem::remove(a.out, ignored);
    return std::unexpected(CommandError{kExitFailure, "--out: " + a.out + ": write failed (disk full?)"});
  }

  const stream::Clip& c = **clip;
  if (a.sheet) {
    const render::SheetLayout layout = render::sheet_layout(c, *sheet_views);
    out << fmt::format("{}: contact sheet of '{}', {} phoneme segments at their key times, {}x{} ({} {}x{} per segment)\n", a.out, c.text,
                       layout.cells.size(), layout.width, layout.height, a.sheet_views, render::kSheetCellWidth, render::kSheetCellHeight);
    if (!(*renderer)->labels_off_reason().empty())
      err << "fayin: warning: sheet drawn without labels: " << (*renderer)->labels_off_reason() << '\n';
  } else {
    out << fmt::format("{}: {} view of '{}' at t = {} s (frame {} of {}), {}x{}\n", a.out, a.view, c.text, *a.t_s,
                       render::frame_at(c, *a.t_s), c.frame_count, a.width, a.height);
  }
  if (c.speaker_provenance == synth::Provenance::estimate)
    out << "note: speaker '" << c.request.speaker << "' has estimated targets, not measurements\n";
  return {};
}

}  // namespace

void add_render_command(CLI::App& app, Action& action) {
  auto [cmd, args] = add_subcommand<RenderArgs>(app, action, "render",
                                                "Draw a frame of a text's clip (or its contact sheet) as PNG, headless (EGL)", run_render);
  add_text_argument(cmd, args->text);
  cmd->add_option("--out", args->out, "The PNG file to write")->required();
  cmd->add_option("--t", args->t_s, "Clip time in seconds, [0, the clip's duration]; the nearest frame is drawn (required unless --sheet)");
  cmd->add_option("--view", args->view, "front, side, mid (the midsagittal cutaway), or both (front and side side by side, front left)")
      ->capture_default_str();
  cmd->add_option("--width", args->width, "Image width in pixels, [16, 2048]")->capture_default_str();
  cmd->add_option("--height", args->height, "Image height in pixels, [16, 2048]")->capture_default_str();
  cmd->add_flag("--sheet", args->sheet,
                "Write the contact sheet instead: a column per phoneme segment at its key time, its label above a "
                "240x180 panel per --sheet-views view (--t, --view, --width, --height unused)");
  cmd->add_option("--sheet-views", args->sheet_views, "The sheet's panels, top to bottom: one to three of front, side, mid, e.g. mid,front")
      ->capture_default_str();
  add_speaker_option(cmd, args->speaker);
  add_model_option(cmd, args->model);
  add_timing_option(cmd, args->timing);
  add_db_option(cmd, args->db, kHeadStoreHelp);
  cmd->footer(
      "FAYIN_RENDER=off in the environment switches rendering off (exit 1, as on a machine without EGL). FAYIN_LABEL_FONT names the "
      "sheet labels' font file (default /usr/share/fonts/truetype/wqy/wqy-microhei.ttc; without it the labels are left out).");
}

}  // namespace fayin::cli
