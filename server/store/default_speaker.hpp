#pragma once
// The embedded default speaker: engineering estimates from data/default_speaker/targets.tsv (with its
// SOURCES.md), seeded into a store on first start.
#include <expected>
#include <filesystem>

#include "store/database.hpp"
#include "synth/speaker.hpp"

namespace fayin::store {

inline constexpr std::string_view kDefaultSpeakerId = "default";

// The default speaker as compiled into the binary (provenance estimate).
std::expected<synth::Speaker, StoreError> default_speaker();

// Inserts the default speaker when the store has none with its id; leaves an existing one untouched.
std::expected<void, StoreError> seed_default_speaker(Database& db);

// Opens the store at path (creating it), applies migrations and seeds reference data and the default
// speaker: what every subcommand that touches the store does first.
std::expected<Database, StoreError> open_store(const std::filesystem::path& path);

}  // namespace fayin::store
