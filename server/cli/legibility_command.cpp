// fayin legibility: the legibility benchmark of issue 19 (render/legibility.hpp). For each of the paper's
// Table 2 pairs, nǐ / lǐ and rī / lī (or the --pair ones), both texts' clips at the key frame of the phoneme that
// tells them apart, drawn in the mid, side and front views at 640x480; prints a Markdown table of the
// distinguishing articulator's displacement (mm, pixels), the mouth region's changed pixels and the palate
// contacts. --out-dir writes each pair's two mid-view frames there.
#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "cli/bind_progress.hpp"
#include "cli/command.hpp"
#include "cli/subcommand.hpp"
#include "cli/timing_option.hpp"
#include "deform/palate_contact.hpp"
#include "render/legibility.hpp"
#include "store/default_speaker.hpp"
#include "stream/clip_maker.hpp"

namespace fayin::cli {
namespace {

struct LegibilityArgs {
  std::vector<std::string> pairs;  // "zī/zhī"
  std::string out_dir;
  std::string speaker = std::string(store::kDefaultSpeakerId);
  std::string timing = "espeak";
  std::string db = kDefaultDbPath;
};

CommandError bad(std::string message) { return {kExitBadInput, std::move(message)}; }

std::expected<std::vector<render::TextPair>, CommandError> pairs_of(const LegibilityArgs& a) {
  if (a.pairs.empty()) return render::legibility_pairs();
  std::vector<render::TextPair> out;
  for (const std::string& p : a.pairs) {
    const std::size_t slash = p.find('/');
    if (slash == std::string::npos || slash == 0 || slash + 1 == p.size() || p.find('/', slash + 1) != std::string::npos)
      return std::unexpected(bad("--pair: '" + p + "' is not two texts separated by one '/', e.g. zī/zhī"));
    out.push_back({p.substr(0, slash), p.substr(slash + 1)});
  }
  return out;
}

// The electrodes as an 8-row picture: '#' on, '.' off, rows separated by '/'.
std::string contacts_text(std::uint64_t on) {
  std::string s;
  int bit = 0;
  for (int row = 0; row < deform::kEpgRows; ++row) {
    if (row > 0) s += '/';
    for (int c = 0; c < deform::epg_row_size(row); ++c, ++bit) s += (on >> bit) & 1 ? '#' : '.';
  }
  return s;
}

std::string file_stem(const std::string& text) {
  std::string s;
  for (char c : text) s += (c == ' ' || c == '/') ? '_' : c;
  return s;
}

CommandResult write_file(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  file << bytes;
  file.close();
  if (!file) return std::unexpected(CommandError{kExitFailure, "--out-dir: " + path.string() + ": write failed"});
  return {};
}

CommandResult run_legibility(const LegibilityArgs& a, std::ostream& out, std::ostream& err) {
  auto pairs = pairs_of(a);
  if (!pairs) return std::unexpected(pairs.error());
  const auto timing = parse_timing(a.timing);
  if (!timing) return std::unexpected(timing.error());
  std::error_code ec;
  if (!a.out_dir.empty() && !std::filesystem::is_directory(a.out_dir, ec))
    return std::unexpected(bad("--out-dir: " + a.out_dir + " is not a directory"));
  auto renderer = render::Renderer::create();
  if (!renderer) return std::unexpected(CommandError{kExitFailure, "legibility: rendering off: " + renderer.error()});
  auto maker = stream::ClipMaker::open(a.db, bind_progress(err));
  if (!maker) return std::unexpected(CommandError{kExitFailure, "--db: " + a.db + ": " + maker.error()});

  out << "| pair | phonemes | articulator | mm | px mid | px side | px front | apex mm | apex px mid | changed mid | changed side | "
         "changed front | EPG a | EPG b | electrodes differing |\n";
  out << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  bool estimated = false;
  for (std::size_t i = 0; i < pairs->size(); ++i) {
    const render::TextPair& pair = (*pairs)[i];
    err << fmt::format("legibility: {}/{} {} / {}\n", i + 1, pairs->size(), pair.a, pair.b);
    std::shared_ptr<const stream::Clip> clips[2];
    for (int k = 0; k < 2; ++k) {
      stream::ClipRequest request;
      request.text = k == 0 ? pair.a : pair.b;
      request.speaker = a.speaker;
      request.timing = *timing;
      auto clip = (*maker)->make(request);
      if (!clip)
        return std::unexpected(CommandError{clip.error().kind == stream::ClipError::Kind::failure ? kExitFailure : kExitBadInput,
                                            "--pair: " + request.text + ": " + clip.error().message});
      clips[k] = *clip;
      estimated = estimated || (*clip)->speaker_provenance == synth::Provenance::estimate;
    }
    auto m = render::measure_legibility(**renderer, *clips[0], *clips[1]);
    if (!m) return std::unexpected(bad("--pair: " + m.error()));
    out << fmt::format(
        "| {} / {} | {} / {} | {} | {:.1f} | {:.0f} | {:.0f} | {:.0f} | {:.1f} | {:.0f} | {:.1f} % | {:.1f} % | {:.1f} % | `{}` | `{}` | "
        "{} |\n",
        m->a, m->b, m->phoneme_a, m->phoneme_b, m->articulator, m->articulator_mm, m->views[0].articulator_px, m->views[1].articulator_px,
        m->views[2].articulator_px, m->apex_mm, m->apex_px_mid, 100.0 * m->views[0].changed_share, 100.0 * m->views[1].changed_share,
        100.0 * m->views[2].changed_share, contacts_text(m->contacts_a), contacts_text(m->contacts_b), m->contacts_differing);
    if (!a.out_dir.empty())
      for (int k = 0; k < 2; ++k) {
        const double t = k == 0 ? m->key_a_s : m->key_b_s;
        auto png = (*renderer)->frame_png(*clips[k], t, render::View::mid, render::kLegibilityWidth, render::kLegibilityHeight);
        if (!png) return std::unexpected(CommandError{kExitFailure, "legibility: " + png.error().message});
        const auto path = std::filesystem::path(a.out_dir) / fmt::format("{}-mid.png", file_stem(clips[k]->text));
        if (auto ok = write_file(path, *png); !ok) return ok;
      }
  }
  out << "\nmm: the articulator's displacement between the two key frames; px: the same in a 640x480 render of each view; "
         "apex: the tongue tip's (the aims' articulator for the coronal pairs); "
         "changed: share of the mouth region's pixels that differ (any channel by more than "
      << render::kPixelTolerance << "); EPG: rows front to back separated by /, # an electrode the tongue touches.\n";
  if (estimated) out << "note: speaker '" << a.speaker << "' has estimated targets, not measurements\n";
  return {};
}

}  // namespace

void add_legibility_command(CLI::App& app, Action& action) {
  auto [cmd, args] =
      add_subcommand<LegibilityArgs>(app, action, "legibility",
                                     "Measure how visibly each confusable pair differs (Table 2's pairs, ni/li and ri/li): articulator "
                                     "displacement, changed pixels per view, palate contacts",
                                     run_legibility);
  cmd->add_option("--pair", args->pairs, "A pair to measure instead of the built-in ones, e.g. --pair zī/zhī (repeatable)");
  cmd->add_option("--out-dir", args->out_dir, "Write each pair's two mid-view key frames (TEXT-mid.png) into this directory");
  add_speaker_option(cmd, args->speaker);
  add_timing_option(cmd, args->timing);
  add_db_option(cmd, args->db, kHeadStoreHelp);
}

}  // namespace fayin::cli
