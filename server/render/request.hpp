#pragma once
// What a render request names (a view, an image size, a time in a clip) and what it answers: PNG bytes or an
// error whose kind the caller turns into an HTTP status or an exit code. No EGL or GL header here.
#include <expected>
#include <optional>
#include <string>
#include <string_view>

namespace fayin::stream {
struct Clip;
}

namespace fayin::render {

// front: the face seen from in front; side: seen from the speaker's left, through the translucent cheek;
// mid: the midsagittal cutaway (the head cut at y = 0, its left half removed, the cut faces capped and outlined,
// as a phonetics textbook draws the vocal tract; docs/render.md); both: front and side side by side (front
// left, side right), as the player shows them.
enum class View { front, side, mid, both };

std::optional<View> parse_view(std::string_view name);  // "front" | "side" | "mid" | "both"
std::string_view view_name(View view);

struct RenderError {
  enum class Kind {
    busy,         // the render queue is full: try again later
    unavailable,  // no EGL on this machine, or rendering switched off (FAYIN_RENDER=off)
    bad_request,  // t outside the clip, an image size outside [kMinImageSide, kMaxImageSide], no key frames
    failed,       // GL, the clip's frames or PNG encoding failed on a request that was fine
  } kind;
  std::string message;  // lower-case, names the input and the problem
};

using RenderResult = std::expected<std::string, RenderError>;  // PNG bytes

// Image sides a request may ask for: at 2048 x 2048 the 4x multisampled colour and depth buffers take 128 MB and
// the resolved image and its copies 48 MB more, held while one render runs; below 16 nothing is recognisable.
inline constexpr int kMinImageSide = 16;
inline constexpr int kMaxImageSide = 2048;
// The image a request gets when it names no size (GET …/frame.png, fayin render), and the one fayin legibility
// measures in.
inline constexpr int kDefaultImageWidth = 640;
inline constexpr int kDefaultImageHeight = 480;

// FAYIN_RENDER=off switches rendering off in every renderer of the process (tests use it for the no-EGL path;
// an operator can use it on a machine whose GL driver misbehaves).
inline constexpr const char* kRenderSwitchVariable = "FAYIN_RENDER";

// The checks every frame request passes before anything is drawn: t in [0, the clip's duration], both sides in
// [kMinImageSide, kMaxImageSide]. The error is a bad_request naming the field: "t: 3.2 s is outside the clip
// (0 to 1.25 s)".
std::optional<RenderError> check_frame_request(const stream::Clip& clip, double t_s, int width, int height);

}  // namespace fayin::render
