#pragma once
// Makes clips: text -> syllables -> timing -> trajectories (pipeline), or an imported recording's sensor
// positions resampled to the clip's fps -> a deformed head per frame (deform) -> quantized, meshopt-encoded
// wire messages (this library, frame_maker.hpp), the first frames before the clip is shared and the rest after. Holds its own connection to
// the store for the speakers, their recordings and the cached head weights, and one bound HeadModel per speaker. Thread-safe: make() may
// run on several threads at once (espeak-ng itself is serialized by the speech library).
#include <cstdint>
#include <expected>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>

#include "ema/recording.hpp"
#include "store/database.hpp"
#include "stream/clip.hpp"

namespace fayin::stream {

struct ClipError {
  enum class Kind { bad_request, not_found, failure };
  Kind kind = Kind::bad_request;
  std::string message;  // names the field and the problem: "text: 'zhx' at column 1 is not pinyin"
};

using deform::BindProgress;  // binding a head's weights (the first request for a speaker)

class ClipMaker {
 public:
  // Opens (creating and migrating) the store at db_path.
  static std::expected<std::unique_ptr<ClipMaker>, std::string> open(const std::filesystem::path& db_path, BindProgress progress = {});

  // The canonical key and id of the clip a request would make, after checking every field (limits, speaker
  // exists); the cache looks these up before making anything.
  struct Identity {
    std::string key;
    std::string id;
    std::uint64_t hash = 0;
  };
  std::expected<Identity, ClipError> identify(const ClipRequest& request);

  // A clip whose first frames are made (frames_made() > 0) and the making of the rest (clip.hpp,
  // FrameProgress): finish makes them in order, publishing each, and may run on any one thread; it is empty when
  // every frame is made. Everything else of the clip (timeline, audio, trajectories, frame count) is set.
  struct Started {
    std::shared_ptr<const Clip> clip;
    std::function<void()> finish;
  };
  std::expected<Started, ClipError> start(const ClipRequest& request);
  // start, then finish on this thread: every frame made.
  std::expected<std::shared_ptr<const Clip>, ClipError> make(const ClipRequest& request);

  // The head of a speaker, bound on first use.
  std::expected<std::shared_ptr<const HeadModel>, ClipError> head(std::string_view speaker_id);

 private:
  // A stored recording and the hash of everything in it that a clip of it depends on.
  struct StoredRecording {
    ema::Recording recording;
    std::uint64_t hash = 0;
  };

  explicit ClipMaker(store::Database db, BindProgress progress) : db_(std::move(db)), progress_(std::move(progress)) {}
  // Forgets the speakers and recordings read before when the store changed since; db_mutex_ held. Returns
  // PRAGMA data_version, or -1 when it could not be read (then nothing read is kept).
  std::int64_t refresh_locked();
  std::expected<synth::Speaker, ClipError> load_speaker(std::string_view id);
  std::expected<std::shared_ptr<const StoredRecording>, ClipError> load_recording(std::string_view speaker_id, std::string_view name);
  std::expected<std::shared_ptr<const HeadModel>, ClipError> head_for(const synth::Speaker& speaker);
  std::expected<Started, ClipError> start_recorded(const ClipRequest& request);

  std::mutex db_mutex_;  // one connection; speaker and recording loads are short
  store::Database db_;
  std::map<std::string, synth::Speaker, std::less<>> speakers_;  // read at speakers_version_ (PRAGMA data_version)
  // By "speaker\x1fname", read at speakers_version_; a few at most (identify and make read the same one).
  std::map<std::string, std::shared_ptr<const StoredRecording>, std::less<>> recordings_;
  std::int64_t speakers_version_ = -1;
  BindProgress progress_;
  std::mutex heads_mutex_;  // held while binding: two first requests for a speaker bind once
  std::map<std::string, std::shared_ptr<const HeadModel>, std::less<>> heads_;
};

}  // namespace fayin::stream
