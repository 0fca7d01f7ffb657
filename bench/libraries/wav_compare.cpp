// fayin's two WAV readers (server/speech/wav.cpp decode_wav/encode_wav, server/records/wav.cpp check_wav, as at
// commit 9fe6b5b, before they were merged) against libsndfile 1.2.0 (libsndfile1-dev), in memory through
// sf_open_virtual. Built by hand with those two files and -lsndfile (docs/libraries.md); not part of the CMake build.
//   wav_compare strict          hand-made headers (truncated, oversized, odd formats, odd structure) through all
//   wav_compare time [REPS]     decode and encode time, 30 s and 10 min of 16 kHz mono 16-bit, median of REPS
#include <sndfile.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "records/records.hpp"
#include "speech/wav.hpp"

namespace {

// --- libsndfile on a memory buffer ---------------------------------------------------------------------------------

// Reading views the caller's bytes (no copy); writing appends to or overwrites bytes.
struct Memory {
  std::string_view in;
  std::string bytes;
  bool writing = false;
  sf_count_t pos = 0;
  sf_count_t size() const { return static_cast<sf_count_t>(writing ? bytes.size() : in.size()); }
};

sf_count_t vio_len(void* u) { return static_cast<Memory*>(u)->size(); }
sf_count_t vio_seek(sf_count_t offset, int whence, void* u) {
  auto* m = static_cast<Memory*>(u);
  const sf_count_t base = whence == SEEK_SET ? 0 : whence == SEEK_CUR ? m->pos : m->size();
  if (base + offset < 0) return -1;
  m->pos = base + offset;
  return m->pos;
}
sf_count_t vio_read(void* ptr, sf_count_t count, void* u) {
  auto* m = static_cast<Memory*>(u);
  const sf_count_t n = std::max<sf_count_t>(0, std::min(count, m->size() - m->pos));
  if (n > 0) std::memcpy(ptr, (m->writing ? m->bytes.data() : m->in.data()) + m->pos, static_cast<std::size_t>(n));
  m->pos += n;
  return n;
}
sf_count_t vio_write(const void* ptr, sf_count_t count, void* u) {
  auto* m = static_cast<Memory*>(u);
  const auto end = static_cast<std::size_t>(m->pos + count);
  if (m->bytes.size() < end) m->bytes.resize(end);
  std::memcpy(m->bytes.data() + m->pos, ptr, static_cast<std::size_t>(count));
  m->pos += count;
  return count;
}
sf_count_t vio_tell(void* u) { return static_cast<Memory*>(u)->pos; }
SF_VIRTUAL_IO vio{vio_len, vio_seek, vio_read, vio_write, vio_tell};

struct Snd {
  bool opened = false;
  std::string why;  // sf_strerror when not opened
  SF_INFO info{};
  std::vector<short> samples;  // interleaved, as read
  bool log_warns = false;      // the parse log has a "***" line (libsndfile's own warnings)
};

Snd snd_read(std::string_view bytes) {
  Snd s;
  Memory m;
  m.in = bytes;
  SNDFILE* f = sf_open_virtual(&vio, SFM_READ, &s.info, &m);
  if (f == nullptr) {
    s.why = sf_strerror(nullptr);
    return s;
  }
  s.opened = true;
  char log[8192] = {};
  sf_command(f, SFC_GET_LOG_INFO, log, sizeof log);
  s.log_warns = std::strstr(log, "***") != nullptr;
  if (s.info.channels > 0 && s.info.frames > 0 && s.info.frames < (sf_count_t{1} << 28)) {
    s.samples.resize(static_cast<std::size_t>(s.info.frames) * static_cast<std::size_t>(s.info.channels));
    const sf_count_t got = sf_readf_short(f, s.samples.data(), s.info.frames);
    s.samples.resize(static_cast<std::size_t>(std::max<sf_count_t>(got, 0)) * static_cast<std::size_t>(s.info.channels));
  }
  sf_close(f);
  return s;
}

std::string format_name(int format) {
  SF_FORMAT_INFO major{format & SF_FORMAT_TYPEMASK, nullptr, nullptr}, sub{format & SF_FORMAT_SUBMASK, nullptr, nullptr};
  sf_command(nullptr, SFC_GET_FORMAT_INFO, &major, sizeof major);
  sf_command(nullptr, SFC_GET_FORMAT_INFO, &sub, sizeof sub);
  return std::string(major.name ? major.name : "?") + "/" + (sub.name ? sub.name : "?");
}

// What a libsndfile-based decode_wav could check with the library's API: WAV container, 16-bit PCM, mono, the
// speech reader's rates and size limit, and every frame the header promises actually read.
std::string snd_as_speech(std::string_view bytes, const Snd& s) {
  if (!s.opened) return "reject: " + s.why;
  if (bytes.size() > fayin::speech::kMaxWavBytes) return "reject: over 64 MiB";
  if ((s.info.format & SF_FORMAT_TYPEMASK) != SF_FORMAT_WAV) return "reject: not WAV (" + format_name(s.info.format) + ")";
  if ((s.info.format & SF_FORMAT_SUBMASK) != SF_FORMAT_PCM_16) return "reject: not PCM 16 (" + format_name(s.info.format) + ")";
  if (s.info.channels != 1) return "reject: " + std::to_string(s.info.channels) + " channels";
  if (s.info.samplerate < fayin::speech::kMinWavSampleRateHz || s.info.samplerate > fayin::speech::kMaxWavSampleRateHz)
    return "reject: " + std::to_string(s.info.samplerate) + " Hz";
  if (static_cast<sf_count_t>(s.samples.size()) != s.info.frames) return "reject: short read";
  return "accept " + std::to_string(s.samples.size()) + " samples";
}

std::string snd_raw(const Snd& s) {
  if (!s.opened) return "refuses";
  return "opens " + format_name(s.info.format) + " " + std::to_string(s.info.channels) + " ch " + std::to_string(s.info.samplerate) +
         " Hz " + std::to_string(s.info.frames) + " frames" + (s.log_warns ? " (log: ***)" : "");
}

// --- hand-made files -----------------------------------------------------------------------------------------------

void u16(std::string& s, std::uint16_t v) { s.append(reinterpret_cast<const char*>(&v), 2); }
void u32(std::string& s, std::uint32_t v) { s.append(reinterpret_cast<const char*>(&v), 4); }
void set_u32(std::string& s, std::size_t at, std::uint32_t v) { std::memcpy(s.data() + at, &v, 4); }

std::string chunk(const char* id, const std::string& body, long declared = -1) {
  std::string c(id, 4);
  u32(c, declared >= 0 ? static_cast<std::uint32_t>(declared) : static_cast<std::uint32_t>(body.size()));
  c += body;
  if (body.size() % 2 == 1) c.push_back('\0');
  return c;
}

std::string fmt_body(std::uint16_t tag, std::uint16_t channels, std::uint32_t rate, std::uint16_t bits) {
  std::string f;
  const auto align = static_cast<std::uint16_t>(channels * bits / 8);
  u16(f, tag);
  u16(f, channels);
  u32(f, rate);
  u32(f, rate * align);
  u16(f, align);
  u16(f, bits);
  return f;
}

std::string riff(const std::string& chunks, long declared = -1) {
  std::string r = "RIFF";
  u32(r, declared >= 0 ? static_cast<std::uint32_t>(declared) : static_cast<std::uint32_t>(4 + chunks.size()));
  return r + "WAVE" + chunks;
}

std::string pcm_bytes(std::size_t samples) {
  std::string d;
  for (std::size_t i = 0; i < samples; ++i) u16(d, static_cast<std::uint16_t>(static_cast<std::int16_t>((i * 37) % 2000 - 1000)));
  return d;
}

fayin::speech::Audio tone(int rate, std::size_t samples) {
  fayin::speech::Audio a;
  a.sample_rate_hz = rate;
  a.samples.resize(samples);
  for (std::size_t i = 0; i < samples; ++i) a.samples[i] = static_cast<std::int16_t>((i * 37) % 2000 - 1000);
  return a;
}

// A file libsndfile itself writes in another container (AIFF, AU, FLAC ...), 16-bit mono.
std::string snd_write(int format, const fayin::speech::Audio& a) {
  Memory m;
  m.writing = true;
  m.bytes.reserve(64 + 2 * a.samples.size());
  SF_INFO info{};
  info.samplerate = a.sample_rate_hz;
  info.channels = 1;
  info.format = format;
  SNDFILE* f = sf_open_virtual(&vio, SFM_WRITE, &info, &m);
  if (f == nullptr) return {};
  sf_writef_short(f, a.samples.data(), static_cast<sf_count_t>(a.samples.size()));
  sf_close(f);
  return std::move(m.bytes);
}

struct Case {
  std::string name;
  std::string bytes;
};

std::vector<Case> cases() {
  const std::string data = pcm_bytes(1600);  // 0.1 s at 16 kHz
  const std::string fmt16 = chunk("fmt ", fmt_body(1, 1, 16000, 16));
  const std::string good = riff(fmt16 + chunk("data", data));
  std::vector<Case> c;
  c.push_back({"(valid) canonical 16 kHz mono 16-bit", good});
  c.push_back({"(valid) LIST chunk of odd size before data", riff(fmt16 + chunk("LIST", "INFOx") + chunk("data", data))});
  c.push_back(
      {"(valid) 18-byte fmt (cbSize 0)", riff(chunk("fmt ", fmt_body(1, 1, 16000, 16) + std::string(2, '\0')) + chunk("data", data))});
  {
    std::string ext = fmt_body(0xFFFE, 1, 16000, 16);
    u16(ext, 22);
    u16(ext, 16);
    u32(ext, 4);  // channel mask: front centre
    const unsigned char pcm[16] = {0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x10, 0x00, 0x80, 0x00, 0x00, 0xAA, 0x00, 0x38, 0x9B, 0x71};
    ext.append(reinterpret_cast<const char*>(pcm), 16);
    c.push_back({"extensible PCM 16-bit mono", riff(chunk("fmt ", ext) + chunk("data", data))});
  }
  c.push_back({"empty data chunk", riff(fmt16 + chunk("data", ""))});
  // Truncated.
  c.push_back({"cut inside the header (30 bytes)", good.substr(0, 30)});
  c.push_back({"cut in the data (100 bytes short)", good.substr(0, good.size() - 100)});
  c.push_back({"cut by 1 byte (odd end)", good.substr(0, good.size() - 1)});
  {
    std::string cut = good.substr(0, good.size() - 100);
    set_u32(cut, 4, static_cast<std::uint32_t>(cut.size() - 8));
    c.push_back({"cut in the data, RIFF size fixed up", cut});
  }
  // Oversized or inconsistent sizes.
  c.push_back({"data size 0xFFFFFFFF", riff(fmt16 + chunk("data", data, 0xFFFFFFFF))});
  {
    std::string f = good;
    set_u32(f, 40, static_cast<std::uint32_t>(data.size() + 2));
    c.push_back({"data size 2 bytes past the file", f});
  }
  c.push_back({"RIFF size + 100", riff(fmt16 + chunk("data", data), static_cast<long>(4 + fmt16.size() + 8 + data.size() + 100))});
  c.push_back({"RIFF size - 100", riff(fmt16 + chunk("data", data), static_cast<long>(4 + fmt16.size() + 8 + data.size() - 100))});
  c.push_back({"RIFF size 0", riff(fmt16 + chunk("data", data), 0)});
  c.push_back({"fmt size 0xFFFFFFF0", riff(chunk("fmt ", fmt_body(1, 1, 16000, 16), 0xFFFFFFF0) + chunk("data", data))});
  c.push_back({"fmt size 14 (no bits field)", riff(chunk("fmt ", fmt_body(1, 1, 16000, 16).substr(0, 14)) + chunk("data", data))});
  c.push_back({"4 junk bytes after the file", good + "JUNK"});
  c.push_back({"odd data size (1601 bytes)", riff(fmt16 + chunk("data", data + "x"))});
  c.push_back({"70 MB (over 64 MiB), otherwise valid", riff(fmt16 + chunk("data", std::string(70'000'000, '\0')))});
  // Odd formats.
  c.push_back({"stereo 16-bit", riff(chunk("fmt ", fmt_body(1, 2, 16000, 16)) + chunk("data", data))});
  c.push_back({"8-bit PCM", riff(chunk("fmt ", fmt_body(1, 1, 16000, 8)) + chunk("data", data))});
  c.push_back({"24-bit PCM", riff(chunk("fmt ", fmt_body(1, 1, 16000, 24)) + chunk("data", data.substr(0, 3 * 1000)))});
  c.push_back({"32-bit PCM", riff(chunk("fmt ", fmt_body(1, 1, 16000, 32)) + chunk("data", data))});
  c.push_back({"IEEE float 32 (format 3)", riff(chunk("fmt ", fmt_body(3, 1, 16000, 32)) + chunk("data", data))});
  c.push_back({"A-law (format 6)", riff(chunk("fmt ", fmt_body(6, 1, 16000, 8)) + chunk("data", data))});
  c.push_back({"mu-law (format 7)", riff(chunk("fmt ", fmt_body(7, 1, 16000, 8)) + chunk("data", data))});
  c.push_back({"format 0x1234 (unknown)", riff(chunk("fmt ", fmt_body(0x1234, 1, 16000, 16)) + chunk("data", data))});
  c.push_back({"4000 Hz", riff(chunk("fmt ", fmt_body(1, 1, 4000, 16)) + chunk("data", data))});
  c.push_back({"384000 Hz", riff(chunk("fmt ", fmt_body(1, 1, 384000, 16)) + chunk("data", data))});
  c.push_back({"0 Hz", riff(chunk("fmt ", fmt_body(1, 1, 0, 16)) + chunk("data", data))});
  {
    std::string f = fmt_body(1, 1, 16000, 16);
    set_u32(f, 8, 12345);
    c.push_back({"byte rate 12345 (wrong)", riff(chunk("fmt ", f) + chunk("data", data))});
    f = fmt_body(1, 1, 16000, 16);
    f[12] = 4;
    c.push_back({"block align 4 (wrong)", riff(chunk("fmt ", f) + chunk("data", data))});
    f = fmt_body(1, 1, 16000, 16);
    f[14] = 12;
    c.push_back({"12 bits per sample in 2-byte frames", riff(chunk("fmt ", f) + chunk("data", data))});
    f = fmt_body(1, 0, 16000, 16);
    c.push_back({"0 channels", riff(chunk("fmt ", f) + chunk("data", data))});
  }
  // Structure.
  c.push_back({"data before fmt", riff(chunk("data", data) + fmt16)});
  c.push_back({"two fmt chunks", riff(fmt16 + fmt16 + chunk("data", data))});
  c.push_back({"no data chunk", riff(fmt16)});
  c.push_back({"no fmt chunk", riff(chunk("data", data))});
  c.push_back({"two data chunks", riff(fmt16 + chunk("data", data) + chunk("data", data))});
  {
    std::string f = good;
    std::memcpy(f.data(), "RIFX", 4);
    c.push_back({"RIFX (big-endian RIFF) header", f});
    f = good;
    std::memcpy(f.data(), "RF64", 4);
    c.push_back({"RF64 header without ds64", f});
  }
  const fayin::speech::Audio a = tone(16000, 1600);
  c.push_back({"AIFF file (libsndfile-written)", snd_write(SF_FORMAT_AIFF | SF_FORMAT_PCM_16, a)});
  c.push_back({"AU file (libsndfile-written)", snd_write(SF_FORMAT_AU | SF_FORMAT_PCM_16, a)});
  c.push_back({"FLAC file (libsndfile-written)", snd_write(SF_FORMAT_FLAC | SF_FORMAT_PCM_16, a)});
  c.push_back({"WAV IMA ADPCM (libsndfile-written)", snd_write(SF_FORMAT_WAV | SF_FORMAT_IMA_ADPCM, a)});
  c.push_back({"W64 file (libsndfile-written)", snd_write(SF_FORMAT_W64 | SF_FORMAT_PCM_16, a)});
  c.push_back({"64 bytes of zeros", std::string(64, '\0')});
  c.push_back({"empty input", ""});
  return c;
}

std::string speech_verdict(std::string_view b) {
  auto r = fayin::speech::decode_wav(b, "x.wav");
  return r ? "accept " + std::to_string(r->samples.size()) + " samples" : "reject: " + r.error().substr(std::string("wav: x.wav: ").size());
}

std::string records_verdict(std::string_view b) {
  auto r = fayin::records::check_wav(b);
  return r ? std::string("accept") : "reject: " + r.error().message.substr(std::string("audio: ").size());
}

std::string clip(std::string s, std::size_t n) { return s.size() <= n ? s : s.substr(0, n - 3) + "..."; }

int run_strict() {
  int differ = 0, snd_looser = 0;
  for (const Case& k : cases()) {
    const Snd s = snd_read(k.bytes);
    const std::string a = speech_verdict(k.bytes), r = records_verdict(k.bytes), l = snd_as_speech(k.bytes, s);
    const bool same = a.substr(0, 6) == l.substr(0, 6);
    differ += !same;
    snd_looser += !same && l.starts_with("accept");
    std::printf(
        "%s %s\n      speech::decode_wav:  %s\n      records::check_wav:  %s\n      libsndfile:          %s\n"
        "      libsndfile + checks: %s\n",
        same ? "  " : "!!", k.name.c_str(), clip(a, 100).c_str(), clip(r, 100).c_str(), snd_raw(s).c_str(), l.c_str());
  }
  // Every truncation of a canonical file.
  const std::string good = fayin::speech::encode_wav(tone(16000, 1600));
  int speech_ok = 0, records_ok = 0, snd_opens = 0, snd_checked_ok = 0;
  for (std::size_t n = 0; n < good.size(); ++n) {
    const std::string_view cut(good.data(), n);
    const Snd s = snd_read(cut);
    speech_ok += fayin::speech::decode_wav(cut, "x").has_value();
    records_ok += fayin::records::check_wav(cut).has_value();
    snd_opens += s.opened;
    snd_checked_ok += snd_as_speech(cut, s).starts_with("accept");
  }
  std::printf(
      "every truncation of a %zu-byte canonical file (lengths 0..%zu): accepted by speech::decode_wav %d, records::check_wav %d, "
      "opened by libsndfile %d, accepted by libsndfile + checks %d\n",
      good.size(), good.size() - 1, speech_ok, records_ok, snd_opens, snd_checked_ok);
  std::printf("%d cases where speech::decode_wav and libsndfile + checks differ, %d of them accepted only by libsndfile\n", differ,
              snd_looser);
  return 0;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void timed(const char* what, int reps, const std::function<std::size_t()>& f) {
  std::vector<double> t;
  std::size_t sink = f();
  for (int i = 0; i < reps; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    sink += f();
    t.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::printf("  %-44s median %8.3f ms  min %8.3f ms  (%d runs, %zu)\n", what, median(t), *std::min_element(t.begin(), t.end()), reps,
              sink % 10);
}

int run_time(int reps) {
  for (const std::size_t seconds : {30, 600}) {
    const fayin::speech::Audio audio = tone(16000, 16000 * seconds);
    const std::string bytes = fayin::speech::encode_wav(audio);
    const Snd s = snd_read(bytes);
    const std::string theirs = snd_write(SF_FORMAT_WAV | SF_FORMAT_PCM_16, audio);
    std::printf("%zu s of 16 kHz mono 16-bit (%zu bytes): libsndfile reads the same samples: %s; writes %s bytes\n", seconds, bytes.size(),
                s.samples == audio.samples ? "yes" : "NO",
                theirs == bytes ? "identical" : ("different (" + std::to_string(theirs.size()) + ")").c_str());
    timed("decode: speech::decode_wav", reps, [&] { return fayin::speech::decode_wav(bytes, "x")->samples.size(); });
    if (bytes.size() <= fayin::records::kMaxAudioBytes)
      timed("check:  records::check_wav", reps, [&] { return static_cast<std::size_t>(fayin::records::check_wav(bytes).has_value()); });
    timed("decode: libsndfile sf_open_virtual + readf", reps, [&] { return snd_read(bytes).samples.size(); });
    timed("encode: speech::encode_wav", reps, [&] { return fayin::speech::encode_wav(audio).size(); });
    timed("encode: libsndfile sf_open_virtual + writef", reps, [&] { return snd_write(SF_FORMAT_WAV | SF_FORMAT_PCM_16, audio).size(); });
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  if (mode == "strict") return run_strict();
  if (mode == "time") return run_time(argc > 2 ? std::atoi(argv[2]) : 21);
  std::fprintf(stderr, "usage: wav_compare strict | time [REPS]\n");
  return 2;
}
