#pragma once
// The steps `fayin synth` and `fayin deform` share: check the text, open the store, load the speaker,
// synthesize, and print the pipeline's warnings.
#include <expected>
#include <iosfwd>
#include <string>

#include "cli/command.hpp"
#include "pipeline/utterance.hpp"
#include "store/database.hpp"
#include "synth/speaker.hpp"

namespace fayin::cli {

struct SynthesizedText {
  store::Database db;
  synth::Speaker speaker;
  pipeline::Utterance utterance;
};

// The text is checked before the store is touched, so a typo creates no database.
std::expected<SynthesizedText, CommandError> synthesize_text(const pipeline::UtteranceRequest& request, const std::string& db_path,
                                                             const std::string& speaker_id, std::ostream& err);

}  // namespace fayin::cli
