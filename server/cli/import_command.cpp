// fayin import --speaker NAME [--manifest M.json] FILES...: EMA recordings -> a speaker's rest pose,
// phoneme targets and stored recordings, in one transaction.
#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/command.hpp"
#include "cli/subcommand.hpp"
#include "ema/critical_sensors.hpp"
#include "ema/manifest.hpp"
#include "ema/recording.hpp"
#include "store/default_speaker.hpp"
#include "store/recordings.hpp"

namespace fayin::cli {
namespace {

constexpr int kProgressWidth = 24;

struct ImportArgs {
  std::string speaker;
  std::string name;
  std::string manifest;
  std::vector<std::string> files;
  std::string db = kDefaultDbPath;
};

void progress(std::ostream& err, std::size_t done, std::size_t total, std::string_view what) {
  const auto filled = static_cast<int>(kProgressWidth * done / std::max<std::size_t>(1, total));
  err << fmt::format("import: [{}{}] {}/{} {}\n", std::string(static_cast<std::size_t>(filled), '#'),
                     std::string(static_cast<std::size_t>(kProgressWidth - filled), '.'), done, total, what);
}

// Which phones got critical sensors from data/phone_sets/<phone set>.tsv.
std::string critical_summary(const synth::Speaker& speaker, const std::string& phone_set) {
  const ema::CriticalTable* table = ema::critical_table(phone_set);
  if (table == nullptr)
    return fmt::format("critical sensors: no table for phone set {} (data/phone_sets/): dominance 1 on every sensor", phone_set);
  std::string without;
  int covered = 0;
  for (const auto& [phone, target] : speaker.targets) {
    if (ema::critical_dominance(*table, phone))
      ++covered;
    else
      without += (without.empty() ? "" : ", ") + phone;
  }
  return fmt::format("critical sensors: {} of {} phones from data/phone_sets/{}.tsv{}", covered, speaker.targets.size(), phone_set,
                     without.empty() ? "" : "; no row, so dominance 1 on every sensor: " + without);
}

CommandResult run_import(const ImportArgs& a, std::ostream& out, std::ostream& err) {
  if (a.speaker == store::kDefaultSpeakerId)
    return std::unexpected(CommandError{kExitBadInput, "--speaker: 'default' is the embedded estimated speaker; choose another id"});
  if (a.speaker.empty() || a.speaker.size() > 64)
    return std::unexpected(CommandError{kExitBadInput, "--speaker: expected an id of 1 to 64 characters"});
  ema::Manifest manifest = ema::default_manifest();
  if (!a.manifest.empty()) {
    auto bytes = ema::read_file_bytes(a.manifest);
    if (!bytes) return std::unexpected(CommandError{kExitBadInput, "--manifest: " + bytes.error().message});
    auto parsed = ema::parse_manifest(std::string_view(reinterpret_cast<const char*>(bytes->data()), bytes->size()),
                                      std::filesystem::path(a.manifest).filename().string());
    if (!parsed) return std::unexpected(CommandError{kExitBadInput, parsed.error().message});
    manifest = std::move(*parsed);
  }
  std::vector<ema::Recording> recordings;
  std::string sources = "imported from EMA recordings (" +
                        (manifest.description.empty() ? std::string(ema::to_string(manifest.format)) : manifest.description) + "):";
  for (std::size_t i = 0; i < a.files.size(); ++i) {
    auto rec = ema::load_recording(manifest, a.files[i]);
    if (!rec) return std::unexpected(CommandError{kExitBadInput, rec.error().message});
    for (const ema::Recording& r : recordings)
      if (r.name == rec->name)
        return std::unexpected(CommandError{kExitBadInput, a.files[i] + ": utterance '" + rec->name + "' given twice"});
    int speech = 0;
    for (const ema::Segment& s : rec->phones) speech += std::isnan(s.key_s) ? 0 : 1;
    progress(err, i + 1, a.files.size(),
             fmt::format("{}: {} frames at {:g} Hz, {} speech segments", rec->source, rec->frame_count(), rec->sample_rate_hz, speech));
    sources += " " + rec->source;
    recordings.push_back(std::move(*rec));
  }
  const synth::Speaker speaker = ema::build_speaker(a.speaker, a.name.empty() ? a.speaker : a.name, recordings, manifest, sources);
  auto db = store::open_store(a.db);
  if (!db) return std::unexpected(CommandError{kExitFailure, db.error().message});
  if (auto ok = store::save_imported_speaker(*db, speaker, manifest.phone_set, recordings, manifest.description); !ok)
    return std::unexpected(CommandError{kExitFailure, ok.error().message});
  std::string missing;
  for (int s = 0; s < synth::kSensorCount; ++s)
    if (manifest.articulatory_channel[static_cast<std::size_t>(s)].empty())
      missing += std::string(missing.empty() ? "" : ", ") + std::string(synth::articulatory_sensors()[static_cast<std::size_t>(s)].role);
  out << fmt::format("imported speaker {}: {} recordings, {} phone targets ({}), into {}\n", speaker.id, recordings.size(),
                     speaker.targets.size(), manifest.phone_set, a.db);
  if (!missing.empty()) out << "not recorded (zero displacement, excluded from RMS): " << missing << '\n';
  out << critical_summary(speaker, manifest.phone_set) << '\n';
  return {};
}

}  // namespace

void add_import_command(CLI::App& app, Action& action) {
  auto [cmd, args] = add_subcommand<ImportArgs>(
      app, action, "import", "Import EMA recordings as a speaker's rest pose, phoneme targets and recordings", run_import);
  cmd->add_option("--speaker", args->speaker, "Speaker id to create or replace")->required();
  cmd->add_option("--name", args->name, "Speaker's display name (default: the id)");
  cmd->add_option("--manifest", args->manifest,
                  "Recording-session manifest (JSON, see docs/ema.md); default: the paper's 10-sensor AG500 layout");
  cmd->add_option("files", args->files, "Recording files (.pos, EST track, MOCHA .ema, MVIEW .mat)")->required();
  add_db_option(cmd, args->db);
}

}  // namespace fayin::cli
