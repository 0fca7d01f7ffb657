#pragma once
// Files compiled into the binary by cmake/embed.cmake (schema migrations, the default speaker's table, ...).
#include <span>
#include <string_view>

namespace fayin {

struct EmbeddedFile {
  std::string_view name;  // file name without directory, e.g. "001_speakers.sql"
  std::string_view bytes;
};

// Each returns its files sorted by the order given to fayin_embed().
std::span<const EmbeddedFile> schema_migrations();
std::span<const EmbeddedFile> default_speaker_files();  // targets.tsv, SOURCES.md, jaw.tsv
std::span<const EmbeddedFile> head_manifests();         // data/heads/*.json
std::span<const EmbeddedFile> api_documents();          // server/api/openapi.json
std::span<const EmbeddedFile> phone_set_files();        // data/phone_sets/*.tsv

}  // namespace fayin
