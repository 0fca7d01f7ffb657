#pragma once
// Haskins / MVIEW MATLAB .mat files (read with libmatio): one variable, a 1 x N struct array with fields
// NAME, SRATE, SIGNAL (frames x k double; columns 1-3 = x, y, z), and on the first record PHONES and
// WORDS (struct arrays of LABEL and OFFS = [start end] in seconds). The first record is the audio; every
// later record whose SIGNAL has at least 3 columns becomes a channel named NAME.
#include <cstddef>
#include <expected>
#include <span>
#include <string>

#include "ema/ema_error.hpp"
#include "ema/raw_recording.hpp"

namespace fayin::ema {

std::expected<RawRecording, EmaError> read_mview(const std::string& path);
// The same, given the file's bytes already read (checked before libmatio opens the path).
std::expected<RawRecording, EmaError> read_mview(const std::string& path, std::span<const std::byte> bytes);

}  // namespace fayin::ema
