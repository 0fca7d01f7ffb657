#include "cli/synthesized_text.hpp"

#include <ostream>

#include "store/default_speaker.hpp"
#include "store/speakers.hpp"

namespace fayin::cli {

std::expected<SynthesizedText, CommandError> synthesize_text(const pipeline::UtteranceRequest& request, const std::string& db_path,
                                                             const std::string& speaker_id, std::ostream& err) {
  auto parsed = pipeline::parse_utterance(request);
  if (!parsed) return std::unexpected(CommandError{kExitBadInput, parsed.error().message});
  auto db = store::open_store(db_path);
  if (!db) return std::unexpected(CommandError{kExitFailure, db.error().message});
  auto speaker = store::load_speaker(*db, speaker_id);
  if (!speaker)
    return std::unexpected(CommandError{speaker.error().not_found ? kExitBadInput : kExitFailure, "--speaker: " + speaker.error().message});
  auto utterance = pipeline::synthesize_utterance(request, std::move(*parsed), *speaker);
  if (!utterance)
    return std::unexpected(CommandError{utterance.error().bad_input ? kExitBadInput : kExitFailure, utterance.error().message});
  for (const std::string& w : utterance->warnings) err << "fayin: warning: " << w << '\n';
  return SynthesizedText{std::move(*db), std::move(*speaker), std::move(*utterance)};
}

}  // namespace fayin::cli
