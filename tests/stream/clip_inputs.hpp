#pragma once
// The deformation inputs of a synthesized clip of the default speaker, as ClipMaker makes them (the pipeline, then
// deform::frame_inputs): what the stream tests deform again to check a clip's frames against.
#include <gtest/gtest.h>

#include <vector>

#include "deform/head_frame.hpp"
#include "pipeline/utterance.hpp"
#include "store/default_speaker.hpp"
#include "stream/clip.hpp"

namespace fayin::stream {

// Empty, with a test failure, when the speaker or the synthesis fails.
inline std::vector<deform::FrameInput> clip_inputs(const ClipRequest& request) {
  auto speaker = store::default_speaker();
  EXPECT_TRUE(speaker) << speaker.error().message;
  if (!speaker) return {};
  pipeline::UtteranceRequest u;
  u.text = request.text;
  u.timing = request.timing;
  u.synthesis.fps = request.fps;
  auto utterance = pipeline::synthesize_utterance(u, *speaker);
  EXPECT_TRUE(utterance) << utterance.error().message;
  return utterance ? deform::frame_inputs(utterance->trajectories, utterance->timeline, deform::JawFloor::vowels)
                   : std::vector<deform::FrameInput>{};
}

}  // namespace fayin::stream
