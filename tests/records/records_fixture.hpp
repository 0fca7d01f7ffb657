#pragma once
// A fresh migrated store in a temporary directory per test with Records and AuditLog over it, a fake clock,
// staff users inserted directly (argon2 would cost 0.1 s and 64 MiB each and is tested in tests/auth), and a
// WAV builder for audio.
#include <gtest/gtest.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "auth/audit.hpp"
#include "records/records.hpp"
#include "support/store_fixture.hpp"

namespace fayin::records {

// 2024-03-01T00:00:00Z, a leap year's March: "today" for every test unless it says otherwise.
using testing::kT0;
inline constexpr std::string_view kToday = "2024-03-01";
inline constexpr std::int64_t kDay_s = 24 * 60 * 60;

// A WAV file's parts, each changeable so that one test breaks one of them.
struct WavSpec {
  std::uint16_t format = 1;  // 1 PCM, 3 float, 0xFFFE extensible
  std::uint16_t channels = 1;
  std::uint32_t rate_Hz = 16000;
  std::uint16_t bits = 16;
  std::uint32_t frames = 160;  // 10 ms at 16 kHz
  std::uint32_t seed = 1;      // sample bytes from an LCG, so that each file's samples are distinct
  bool extensible_pcm = true;  // the extensible subformat: PCM, or IEEE float when false
};

inline void put16(std::string& out, std::uint32_t v) {
  out.push_back(static_cast<char>(v & 0xff));
  out.push_back(static_cast<char>((v >> 8) & 0xff));
}
inline void put32(std::string& out, std::uint32_t v) {
  put16(out, v & 0xffff);
  put16(out, v >> 16);
}
inline std::string chunk(std::string_view id, std::string_view body, bool pad = true) {
  std::string out(id);
  put32(out, static_cast<std::uint32_t>(body.size()));
  out += body;
  if (pad && body.size() % 2 == 1) out.push_back('\0');
  return out;
}
inline std::string fmt_body(const WavSpec& s) {
  std::string f;
  const std::uint16_t block = static_cast<std::uint16_t>(s.channels * s.bits / 8);
  put16(f, s.format);
  put16(f, s.channels);
  put32(f, s.rate_Hz);
  put32(f, s.rate_Hz * block);
  put16(f, block);
  put16(f, s.bits);
  if (s.format == 0xFFFE) {
    put16(f, 22);                           // cbSize
    put16(f, s.bits);                       // valid bits
    put32(f, s.channels == 1 ? 0x4 : 0x3);  // channel mask: centre, or left and right
    put32(f, s.extensible_pcm ? 1 : 3);     // the GUID's first field: PCM or IEEE float
    f += std::string("\x00\x00\x10\x00\x80\x00\x00\xAA\x00\x38\x9B\x71", 12);
  }
  return f;
}
inline std::string samples(const WavSpec& s) {
  std::string d;
  std::uint32_t x = s.seed * 2654435761u + 12345u;
  const std::size_t n = static_cast<std::size_t>(s.frames) * s.channels * s.bits / 8;
  for (std::size_t i = 0; i < n; ++i) {
    x = x * 1664525u + 1013904223u;
    d.push_back(static_cast<char>(x >> 24));
  }
  return d;
}
// "RIFF" size "WAVE" followed by the chunks, the RIFF size set to match.
inline std::string riff(std::string_view chunks) {
  std::string out = "RIFF";
  put32(out, static_cast<std::uint32_t>(4 + chunks.size()));
  out += "WAVE";
  out += chunks;
  return out;
}
inline std::string make_wav(const WavSpec& s = {}) { return riff(chunk("fmt ", fmt_body(s)) + chunk("data", samples(s))); }

class RecordsTest : public testing::StoreFixture {
 protected:
  void SetUp() override {
    StoreFixture::SetUp();
    if (HasFatalFailure()) return;
    records_.emplace(db());
    audit_.emplace(db());
  }
  void TearDown() override {
    audit_.reset();
    records_.reset();
    StoreFixture::TearDown();
  }
  Records& records() { return *records_; }
  auth::AuditLog& audit() { return *audit_; }

  std::int64_t staff(std::string_view name, std::string_view role = "teacher", bool disabled = false) {
    return insert_staff(name, role, disabled);
  }

  static NewChild new_child(std::vector<std::int64_t> teachers = {}) {
    return NewChild{"小明", 2018, Hearing::cochlear_implant, "likes trains", "parent", "2024-02-20", std::move(teachers)};
  }
  Child add_child(const NewChild& c = new_child(), std::int64_t actor = 0) {
    auto added = records().add_child(c, actor, kT0);
    EXPECT_TRUE(added.has_value()) << added.error().message;
    return added.value_or(Child{});
  }
  ErrorRecord add_record(std::int64_t child_id, std::string target = "zhi1", std::string produced = "zi1", std::string date = "") {
    auto added = records().add_record(child_id, NewRecord{std::move(target), std::move(produced), std::move(date), ""}, 0, kT0);
    EXPECT_TRUE(added.has_value()) << added.error().message;
    return added.value_or(ErrorRecord{});
  }
  static NewDrill new_drill(std::string name = "zh and z") {
    return NewDrill{std::move(name), "hand", {{"zhī", "zī", 3}, {"chi1", "", 1}, {"shi4", "si4", 2}}};
  }
  Drill add_drill(const NewDrill& d = new_drill(), std::int64_t actor = 0) {
    auto added = records().add_drill(d, actor, kT0);
    EXPECT_TRUE(added.has_value()) << added.error().message;
    return added.value_or(Drill{});
  }

  std::optional<Records> records_;
  std::optional<auth::AuditLog> audit_;
};

}  // namespace fayin::records
