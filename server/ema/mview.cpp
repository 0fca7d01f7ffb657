#include "ema/mview.hpp"

#include <fmt/format.h>
#include <matio.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <memory>

#include "ema/carstens_pos.hpp"
#include "ema/mat_check.hpp"

namespace fayin::ema {
namespace {

constexpr std::string_view kMviewAudioName = "AUDIO";

struct MatCloser {
  void operator()(mat_t* m) const { Mat_Close(m); }
};
struct VarFreer {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};

std::string fail(const std::string& path, std::string_view what) {
  return fmt::format("ema: {}: {}", std::filesystem::path(path).filename().string(), what);
}

// The product of the dims, or SIZE_MAX when it overflows.
std::size_t element_count(const matvar_t* v) {
  std::size_t n = 1;
  for (int d = 0; d < v->rank; ++d)
    if (__builtin_mul_overflow(n, v->dims[d], &n)) return SIZE_MAX;
  return n;
}

// A MATLAB char array as a string (MVIEW labels are ASCII). matio's data hold nbytes, which need not be what the
// dims say in a corrupt file (a heap overflow found by fuzz/mview_fuzz.cpp): no more is read.
std::string char_string(const matvar_t* v) {
  if (!v || v->class_type != MAT_C_CHAR || !v->data) return {};
  const bool wide = v->data_type == MAT_T_UINT16 || v->data_type == MAT_T_UTF16;
  const std::size_t n = std::min(element_count(v), v->nbytes / (wide ? 2 : 1));
  std::string out;
  if (wide) {
    const auto* p = static_cast<const std::uint16_t*>(v->data);
    for (std::size_t i = 0; i < n; ++i) out += static_cast<char>(p[i] < 128 ? p[i] : '?');
  } else {
    const auto* p = static_cast<const char*>(v->data);
    out.assign(p, n);
  }
  return out;
}

// MVIEW stores SIGNAL as single and SRATE / OFFS as double; both are accepted everywhere. Only when the data
// matio read cover every element the dims promise, and there is at least one (real_at trusts both).
bool is_real_matrix(const matvar_t* v) {
  if (!v || (v->class_type != MAT_C_DOUBLE && v->class_type != MAT_C_SINGLE) || !v->data || v->isComplex) return false;
  const std::size_t width = v->class_type == MAT_C_SINGLE ? sizeof(float) : sizeof(double);
  const std::size_t n = element_count(v);
  return n >= 1 && n != SIZE_MAX && v->nbytes / width >= n;
}

double real_at(const matvar_t* v, std::size_t i) {
  if (v->class_type == MAT_C_SINGLE) return static_cast<const float*>(v->data)[i];
  return static_cast<const double*>(v->data)[i];
}

std::expected<std::vector<Segment>, EmaError> read_segments(matvar_t* records, const std::string& path, const char* field) {
  matvar_t* list = Mat_VarGetStructFieldByName(records, field, 0);
  if (!list || list->class_type != MAT_C_STRUCT) return std::vector<Segment>{};
  std::vector<Segment> out;
  const std::size_t n = element_count(list);
  for (std::size_t i = 0; i < n; ++i) {
    const matvar_t* label = Mat_VarGetStructFieldByName(list, "LABEL", i);
    const matvar_t* offs = Mat_VarGetStructFieldByName(list, "OFFS", i);
    if (!is_real_matrix(offs) || element_count(offs) != 2)
      return std::unexpected(EmaError{fail(path, fmt::format("record 1: {}({}).OFFS: expected [start end] in seconds", field, i + 1))});
    Segment s{char_string(label), real_at(offs, 0), real_at(offs, 1)};
    if (!(s.end_s >= s.start_s) || (!out.empty() && s.start_s < out.back().end_s - 1e-6))
      return std::unexpected(
          EmaError{fail(path, fmt::format("record 1: {}({}): segment [{}, {}] out of order", field, i + 1, s.start_s, s.end_s))});
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace

std::expected<RawRecording, EmaError> read_mview(const std::string& path) {
  auto bytes = read_file_bytes(path);
  if (!bytes) return std::unexpected(bytes.error());
  return read_mview(path, *bytes);
}

std::expected<RawRecording, EmaError> read_mview(const std::string& path, std::span<const std::byte> bytes) {
  // libmatio allocates what a header declares before it reads the data: nothing reaches it unwalked.
  if (auto ok = check_mat_file(bytes, path); !ok) return std::unexpected(ok.error());
  std::unique_ptr<mat_t, MatCloser> mat(Mat_Open(path.c_str(), MAT_ACC_RDONLY));
  if (!mat) return std::unexpected(EmaError{fail(path, "byte 0: expected a MATLAB 5 / 7.3 MAT-file")});
  std::unique_ptr<matvar_t, VarFreer> records(Mat_VarReadNext(mat.get()));
  if (!records || records->class_type != MAT_C_STRUCT)
    return std::unexpected(EmaError{fail(path, "expected one variable holding an MVIEW struct array")});
  for (const char* field : {"NAME", "SRATE", "SIGNAL"}) {
    if (!Mat_VarGetStructFieldByName(records.get(), field, 0))
      return std::unexpected(
          EmaError{fail(path, fmt::format("variable {}: expected field {}", records->name ? records->name : "?", field))});
  }
  RawRecording raw;
  raw.source = path;
  raw.locate = [](std::size_t f, std::size_t record) { return fmt::format("record {} SIGNAL row {}", record + 1, f + 1); };
  const std::size_t n = element_count(records.get());
  for (std::size_t r = 0; r < n; ++r) {
    const std::string name = char_string(Mat_VarGetStructFieldByName(records.get(), "NAME", r));
    if (name == kMviewAudioName) continue;  // the audio record, wherever it sits
    const matvar_t* rate = Mat_VarGetStructFieldByName(records.get(), "SRATE", r);
    const matvar_t* signal = Mat_VarGetStructFieldByName(records.get(), "SIGNAL", r);
    if (!is_real_matrix(rate) || !is_real_matrix(signal) || signal->rank != 2)
      return std::unexpected(EmaError{fail(path, fmt::format("record {} ({}): expected SRATE and a 2-D numeric SIGNAL", r + 1, name))});
    if (signal->dims[1] < 3) continue;
    const double rate_hz = real_at(rate, 0);
    const auto frames = static_cast<Eigen::Index>(signal->dims[0]);
    if (raw.channels.empty()) raw.sample_rate_hz = rate_hz;
    if (rate_hz != raw.sample_rate_hz || (!raw.channels.empty() && frames != raw.channels.front().xyz.rows()))
      return std::unexpected(
          EmaError{fail(path, fmt::format("record {} ({}): expected {} frames at {} Hz like the first sensor, got {} at {} Hz", r + 1, name,
                                          raw.frame_count(), raw.sample_rate_hz, frames, rate_hz))});
    RawChannel c{name, Eigen::Matrix<double, Eigen::Dynamic, 3>(frames, 3), {r, r, r}};
    for (Eigen::Index f = 0; f < frames; ++f)
      for (Eigen::Index a = 0; a < 3; ++a) c.xyz(f, a) = real_at(signal, static_cast<std::size_t>(a * frames + f));  // column-major
    raw.channels.push_back(std::move(c));
  }
  if (raw.channels.empty()) return std::unexpected(EmaError{fail(path, "expected at least one sensor record after the audio")});
  auto phones = read_segments(records.get(), path, "PHONES");
  if (!phones) return std::unexpected(phones.error());
  auto words = read_segments(records.get(), path, "WORDS");
  if (!words) return std::unexpected(words.error());
  raw.phones = std::move(*phones);
  raw.words = std::move(*words);
  return raw;
}

}  // namespace fayin::ema
