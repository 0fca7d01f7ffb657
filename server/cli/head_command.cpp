// fayin head export --out head.glb: the rest pose of a head as binary glTF, one mesh per part.
#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <ostream>

#include "cli/command.hpp"
#include "embedded.hpp"
#include "mesh/default_head.hpp"
#include "mesh/gltf.hpp"
#include "mesh/manifest.hpp"
#include "store/default_speaker.hpp"

namespace fayin::cli {
namespace {

struct HeadExportArgs {
  std::string out_path;
  std::string head = "default";
  std::string manifest;                               // a manifest file instead of a built-in head
  std::string assets = "../shared/assets/makehuman";  // where a manifest's part files are
  bool head_given = false;                            // --head on the command line
};

// --out must name a file in an existing directory; checked before any work so a typo costs nothing.
std::optional<std::string> out_path_problem(const std::string& out) {
  const std::filesystem::path p(out);
  std::error_code ec;
  if (std::filesystem::is_directory(p, ec)) return "--out: " + out + ": is a directory";
  const std::filesystem::path dir = p.parent_path();
  if (!dir.empty() && !std::filesystem::is_directory(dir, ec)) return "--out: " + out + ": directory " + dir.string() + " does not exist";
  return std::nullopt;
}

// The manifests compiled into the binary (data/heads/NAME.json).
const EmbeddedFile* builtin_manifest(std::string_view name) {
  for (const EmbeddedFile& f : head_manifests())
    if (f.name == std::string(name) + ".json") return &f;
  return nullptr;
}

CommandResult run_head_export(const HeadExportArgs& a, std::ostream& out) {
  if (auto problem = out_path_problem(a.out_path)) return std::unexpected(CommandError{kExitBadInput, *problem});
  if (!a.manifest.empty() && a.head_given && a.head != "default")
    return std::unexpected(CommandError{kExitBadInput, "--manifest and --head " + a.head + " both name a head; give one"});
  if (a.manifest.empty() && a.head != "default" && a.head != "makehuman")
    return std::unexpected(CommandError{kExitBadInput, "--head: '" + a.head + "' is not one of default, makehuman"});
  const bool needs_assets = !a.manifest.empty() || a.head != "default";
  std::error_code ec;
  if (needs_assets && !std::filesystem::is_directory(a.assets, ec))
    return std::unexpected(
        CommandError{kExitBadInput, "--assets: " + a.assets + ": no such directory (the head's part files are looked up there)"});
  auto speaker = store::default_speaker();
  if (!speaker) return std::unexpected(CommandError{kExitFailure, speaker.error().message});
  mesh::Head head;
  if (a.manifest.empty() && a.head == "default") {
    head = mesh::default_head(speaker->rest_mm);
  } else {
    std::expected<mesh::LoadedHead, mesh::MeshError> loaded;
    if (!a.manifest.empty()) {
      loaded = mesh::load_head_manifest(a.manifest, a.assets, speaker->rest_mm);
    } else {
      const EmbeddedFile* f = builtin_manifest(a.head);
      if (f == nullptr) return std::unexpected(CommandError{kExitBadInput, "--head: '" + a.head + "' is not one of default, makehuman"});
      loaded = mesh::load_head_manifest_text(f->bytes, f->name, a.assets, speaker->rest_mm);
    }
    if (!loaded) return std::unexpected(CommandError{kExitBadInput, loaded.error().message});
    out << fmt::format("registration: {} pairs, scale {:.2f} mm/unit, residual rms {:.2f} mm, max {:.2f} mm\n", loaded->registration_pairs,
                       loaded->registration_scale, loaded->registration_rms_mm, loaded->registration_max_mm);
    head = std::move(loaded->head);
  }
  const std::string bytes = mesh::write_glb(head);
  std::ofstream file(a.out_path, std::ios::binary | std::ios::trunc);
  if (!file) return std::unexpected(CommandError{kExitFailure, "--out: " + a.out_path + ": cannot write"});
  file.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  file.flush();
  if (!file) return std::unexpected(CommandError{kExitFailure, "--out: " + a.out_path + ": write failed"});
  out << fmt::format("{}: head '{}', {} parts, {} vertices, {} bytes\n", a.out_path, head.name, head.parts.size(), head.vertex_count(),
                     bytes.size());
  return {};
}

}  // namespace

void add_head_command(CLI::App& app, Action& action) {
  CLI::App* head = app.add_subcommand("head", "Talking-head meshes");
  head->require_subcommand(1);
  auto args = std::make_shared<HeadExportArgs>();
  CLI::App* cmd = head->add_subcommand("export", "Write a head's rest pose as binary glTF (.glb), one mesh per part");
  cmd->add_option("--out", args->out_path, "The .glb file to write")->required();
  CLI::Option* head_option =
      cmd->add_option("--head", args->head, "default (procedural) or makehuman (CC0 meshes, see --assets)")->capture_default_str();
  cmd->add_option("--manifest", args->manifest, "A head manifest (JSON, docs/head.md) instead of --head");
  cmd->add_option("--assets", args->assets, "Directory the manifest's part files are in")->capture_default_str();
  cmd->callback([args, head_option, &action] {
    args->head_given = head_option->count() > 0;
    action = [args](std::ostream& out, std::ostream&) { return run_head_export(*args, out); };
  });
}

}  // namespace fayin::cli
