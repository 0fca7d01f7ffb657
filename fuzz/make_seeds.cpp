// Writes the binary seed inputs of fuzz/corpus with fayin's own writers (and libmatio for .mat, as MVIEW does):
//   fuzz_make_seeds <corpus dir>
// Small synthetic files only; nothing comes from ../shared. The text seeds are written by hand in fuzz/corpus.
#include <matio.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <span>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "audio/wav.hpp"
#include "ema/carstens_pos.hpp"
#include "ema/est_track.hpp"
#include "mesh/gltf.hpp"
#include "mesh/obj.hpp"
#include "stream/frame_codec.hpp"
#include "stream/wire.hpp"

namespace {

namespace fs = std::filesystem;

void put(const fs::path& file, std::string_view bytes) {
  fs::create_directories(file.parent_path());
  std::ofstream(file, std::ios::binary) << bytes;
  std::printf("%s: %zu bytes\n", file.c_str(), bytes.size());
}

template <class T>
void append(std::string& out, T value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof value);
}

// Frames of channels x 7 float32 (x y z phi theta rms extra), each value a little different.
std::string pos_frames(int frames, int channels) {
  std::string out;
  for (int f = 0; f < frames; ++f)
    for (int c = 0; c < channels; ++c)
      for (int v = 0; v < fayin::ema::kPosValuesPerChannel; ++v) append<float>(out, static_cast<float>(f + 10 * c + 0.25 * v));
  return out;
}

std::string ag501(std::string_view version, std::string_view terminator) {
  std::string fields = "NumberOfChannels=2\nSamplingFrequencyHz=250\nDate=2024-01-01\n";
  std::string rest = std::string(fields) + std::string(terminator);
  const std::string first = "AG50xDATA_" + std::string(version) + "\n";
  const std::size_t length = first.size() + 9 + rest.size();  // the length line is 8 digits and '\n'
  char digits[16];
  std::snprintf(digits, sizeof digits, "%08zu\n", length);
  return first + digits + rest + pos_frames(3, 2);
}

std::string est_binary(bool big_endian) {
  std::string out = "EST_File Track\nDataType binary\nByteOrder ";
  out += big_endian ? "10" : "01";
  out +=
      "\nNumFrames 2\nNumChannels 3\nNumAuxChannels 0\nEqualSpace 1\nBreaksPresent true\nCommentChar ;\n"
      "Channel_0 tt_x\nChannel_1 tt_y\nChannel_2 tt_z\nfile_type 13\nEST_Header_End\n";
  for (int f = 0; f < 2; ++f)
    for (float v : {0.005f * static_cast<float>(f), 1.0f, 1.5f, -2.25f, 30.0f}) {
      std::uint32_t u = 0;
      std::memcpy(&u, &v, 4);
      if (big_endian) u = __builtin_bswap32(u);
      append<std::uint32_t>(out, u);
    }
  return out;
}

fayin::ema::EstTrack est_track() {
  fayin::ema::EstTrack t;
  t.channel_names = {"ui_x", "ui_y", "ui_z", "tt_x", "tt_y", "tt_z"};
  for (int f = 0; f < 3; ++f) {
    t.times_s.push_back(0.002f * static_cast<float>(f));
    t.breaks.push_back(1.0f);
    for (std::size_t c = 0; c < t.channel_names.size(); ++c) t.values.push_back(static_cast<float>(c) - 0.5f * static_cast<float>(f));
  }
  t.features = {{"file_type", "13"}};
  return t;
}

matvar_t* char_var(const char* text) {
  std::size_t dims[2] = {1, std::strlen(text)};
  return Mat_VarCreate(nullptr, MAT_C_CHAR, MAT_T_UINT8, 2, dims, const_cast<char*>(text), 0);
}

matvar_t* double_var(std::size_t rows, std::size_t cols, const std::vector<double>& values) {
  std::size_t dims[2] = {rows, cols};
  return Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, const_cast<double*>(values.data()), 0);
}

// PHONES or WORDS: a 1 x n struct array of LABEL and OFFS = [start end].
matvar_t* segments(const std::vector<std::pair<const char*, std::pair<double, double>>>& list) {
  const char* fields[] = {"LABEL", "OFFS"};
  std::size_t dims[2] = {1, list.size()};
  matvar_t* s = Mat_VarCreateStruct(nullptr, 2, dims, fields, 2);
  for (std::size_t i = 0; i < list.size(); ++i) {
    Mat_VarSetStructFieldByName(s, "LABEL", i, char_var(list[i].first));
    Mat_VarSetStructFieldByName(s, "OFFS", i, double_var(1, 2, {list[i].second.first, list[i].second.second}));
  }
  return s;
}

// An MVIEW file: AUDIO first (with PHONES and WORDS), then two sensors of 3 frames x 3 columns.
void mview(const fs::path& file, matio_compression compression) {
  fs::create_directories(file.parent_path());
  fs::remove(file);
  mat_t* mat = Mat_CreateVer(file.c_str(), nullptr, MAT_FT_MAT5);
  const char* fields[] = {"NAME", "SRATE", "SIGNAL", "PHONES", "WORDS"};
  std::size_t dims[2] = {1, 3};
  matvar_t* records = Mat_VarCreateStruct("s01_0001", 2, dims, fields, 5);
  const char* names[] = {"AUDIO", "TT", "UL"};
  for (std::size_t r = 0; r < 3; ++r) {
    Mat_VarSetStructFieldByName(records, "NAME", r, char_var(names[r]));
    Mat_VarSetStructFieldByName(records, "SRATE", r, double_var(1, 1, {r == 0 ? 22050.0 : 100.0}));
    std::vector<double> signal;
    for (int i = 0; i < 9; ++i) signal.push_back(static_cast<double>(i) + 0.5 * static_cast<double>(r));
    Mat_VarSetStructFieldByName(records, "SIGNAL", r, r == 0 ? double_var(4, 1, {0, 0.1, -0.1, 0}) : double_var(3, 3, signal));
  }
  Mat_VarSetStructFieldByName(records, "PHONES", 0, segments({{"sil", {0.0, 0.01}}, {"a", {0.01, 0.03}}}));
  Mat_VarSetStructFieldByName(records, "WORDS", 0, segments({{"a", {0.01, 0.03}}}));
  Mat_VarWrite(mat, records, compression);
  Mat_VarFree(records);
  Mat_Close(mat);
  std::printf("%s: %ju bytes\n", file.c_str(), static_cast<std::uintmax_t>(fs::file_size(file)));
}

// A short mono 16-bit tone at rate_hz, as fayin writes its audio.
std::string wav_tone(int rate_hz, int samples) {
  fayin::audio::Audio a;
  a.sample_rate_hz = rate_hz;
  for (int i = 0; i < samples; ++i) a.samples.push_back(static_cast<std::int16_t>((i % 16) * 4096 - 32768));
  return fayin::audio::encode_wav(a);
}

void put_u32_at(std::string& b, std::size_t at, std::uint32_t v) {
  for (std::size_t i = 0; i < 4; ++i) b[at + i] = static_cast<char>((v >> (8 * i)) & 0xff);
}

// The writer's file with the chunks other writers add: an odd LIST (padded) before data, an id3 one after it.
std::string wav_with_chunks() {
  std::string b = wav_tone(16'000, 40);
  b.insert(36, std::string("LIST\x05\0\0\0INFOa\0", 14));
  b += std::string("id3 \x03\0\0\0ID3", 11);
  put_u32_at(b, 4, static_cast<std::uint32_t>(b.size() - 8));
  return b;
}

// The writer's header rewritten as WAVE_FORMAT_EXTENSIBLE, 2 channels of 24 bits at 48 kHz (what a phone may
// upload); its 40-byte fmt chunk replaces the 16-byte one.
std::string wav_extensible() {
  std::string b = wav_tone(48'000, 60);  // 120 bytes of samples: 20 frames of 6 bytes
  std::string fmt;
  const auto u16 = [&](std::uint16_t v) { append<std::uint16_t>(fmt, v); };
  const auto u32 = [&](std::uint32_t v) { append<std::uint32_t>(fmt, v); };
  u16(fayin::audio::kWavFormatExtensible);
  u16(2);
  u32(48'000);
  u32(48'000 * 6);
  u16(6);
  u16(24);
  u16(22);                                                                   // cbSize
  u16(24);                                                                   // valid bits
  u32(0x3);                                                                  // left and right
  fmt += std::string("\x01\0\0\0\0\0\x10\0\x80\0\0\xaa\0\x38\x9b\x71", 16);  // KSDATAFORMAT_SUBTYPE_PCM
  std::string out = b.substr(0, 12) + "fmt ";
  append<std::uint32_t>(out, static_cast<std::uint32_t>(fmt.size()));
  out += fmt + b.substr(36);
  put_u32_at(out, 4, static_cast<std::uint32_t>(out.size() - 8));
  return out;
}

fayin::mesh::PartMesh tetrahedron(fayin::mesh::Part part, double x) {
  fayin::mesh::PartMesh m;
  m.part = part;
  m.vertices_mm.resize(4, 3);
  m.vertices_mm << x, 0, 0, x + 10, 0, 0, x, 10, 0, x, 0, 10;
  m.normals = m.vertices_mm.rowwise().normalized();
  m.normals.row(0) << -0.577, -0.577, -0.577;
  m.triangles.resize(4, 3);
  m.triangles << 0, 2, 1, 0, 1, 3, 1, 2, 3, 2, 0, 3;
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_make_seeds <corpus dir>\n");
    return 2;
  }
  const fs::path corpus = argv[1];
  put(corpus / "pos" / "ag500-2frames", pos_frames(2, fayin::ema::kAg500Channels));
  put(corpus / "pos" / "ag501-v002", ag501("V002", std::string_view("\0\x1a", 2)));
  put(corpus / "pos" / "ag501-v003", ag501("V003", std::string_view("\0", 1)));
  put(corpus / "est" / "binary-le", est_binary(false));
  put(corpus / "est" / "binary-be", est_binary(true));
  put(corpus / "est" / "ascii", fayin::ema::est_ascii(est_track()));
  mview(corpus / "mview" / "mview-3records.mat", MAT_COMPRESSION_NONE);
  mview(corpus / "mview" / "mview-3records-zlib.mat", MAT_COMPRESSION_ZLIB);

  put(corpus / "wav" / "mono16-8k", wav_tone(8'000, 64));
  put(corpus / "wav" / "mono16-22k-written", wav_tone(22'050, 300));
  put(corpus / "wav" / "list-and-id3-chunks", wav_with_chunks());
  put(corpus / "wav" / "extensible-stereo24", wav_extensible());
  for (const char* seed : {"mono16-8k", "mono16-22k-written", "list-and-id3-chunks", "extensible-stereo24"}) {
    std::ifstream in(corpus / "wav" / seed, std::ios::binary);
    const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    if (!fayin::audio::parse_wav(bytes)) {
      std::fprintf(stderr, "fuzz_make_seeds: the seed wav %s does not parse\n", seed);
      return 1;
    }
  }

  fayin::mesh::Head head;
  head.name = "fuzz";
  head.parts = {tetrahedron(fayin::mesh::Part::upper_lip, 0), tetrahedron(fayin::mesh::Part::tongue, 20)};
  head.landmarks = {{fayin::synth::Sensor::tongue_tip, fayin::mesh::Part::tongue, 1}};
  const std::string glb = fayin::mesh::write_glb(head);
  if (!fayin::mesh::read_glb(glb, "seed.glb")) {
    std::fprintf(stderr, "fuzz_make_seeds: the seed glb does not read back\n");
    return 1;
  }
  put(corpus / "glb" / "two-parts.glb", glb);
  std::ostringstream obj;
  fayin::mesh::write_obj(obj, head.parts[1]);
  put(corpus / "obj" / "written.obj", obj.str());

  std::vector<std::uint16_t> codes, moved;
  for (std::uint16_t v = 0; v < 6; ++v)
    for (std::uint16_t c = 0; c < 4; ++c) codes.push_back(c == 3 ? 0 : static_cast<std::uint16_t>(1000 * v + 7 * c));
  moved = codes;
  moved[0] += 3;
  moved[5] -= 2;
  fayin::stream::FrameHeader h{.flags = fayin::stream::kFlagKeyframe,
                               .clip_key = 0x0123456789abcdefULL,
                               .frame_index = 0,
                               .time_us = 0,
                               .jaw_angle_rad = 0.01f,
                               .vertex_count = 6};
  // One streamed part of 6 vertices, as frame_fuzz decodes them; the residuals here are small values of either sign.
  fayin::stream::StreamLayout layout;
  layout.vertex_count = 6;
  layout.parts.push_back({fayin::mesh::Part::face, 0, 0, 6});
  for (std::uint16_t& c : codes) c = static_cast<std::uint16_t>(c % 50);
  for (std::uint16_t& c : moved) c = static_cast<std::uint16_t>(c % 50);
  moved[5] = static_cast<std::uint16_t>(-2);
  fayin::stream::Drivers drivers{};
  drivers[3] = 1.5f;
  put(corpus / "frame" / "keyframe", fayin::stream::frame_message(h, fayin::stream::encode_payload(layout, drivers, codes, {})));
  h.flags = fayin::stream::kFlagLastFrame;
  h.frame_index = 1;
  h.time_us = 16667;
  const std::string delta = fayin::stream::frame_message(h, fayin::stream::encode_payload(layout, drivers, moved, codes));
  put(corpus / "frame" / "delta-last", delta);
  // Both as one bundle (a viewer's frames ahead), the delta due a frame interval after the keyframe.
  h.flags = fayin::stream::kFlagKeyframe;
  h.frame_index = 0;
  h.time_us = 0;
  const std::string key = fayin::stream::frame_message(h, fayin::stream::encode_payload(layout, drivers, codes, {}));
  const std::vector<fayin::stream::BundleEntry> entries = {{static_cast<std::uint32_t>(key.size()), 0},
                                                           {static_cast<std::uint32_t>(delta.size()), 16'667}};
  put(corpus / "frame" / "bundle", fayin::stream::bundle_header(entries) + key + delta);
  return 0;
}
