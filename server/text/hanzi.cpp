#include "text/hanzi.hpp"

#include <bzlib.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>

namespace fayin::text {
namespace {

// Words whose reading differs from the first Unihan reading of their characters: polyphones (行 xíng /
// háng, 长 zhǎng / cháng, 觉 jué / jiào ...), the neutral tone of a second syllable, and 一 and 不 with the
// tone they are spoken with before a fourth tone (tone sandhi; the synthesizer applies no other sandhi).
// Standalone 的 and 了 need no entry: Unihan already reads them de and le, the neutral tone.
constexpr std::array<HanziDictionary::Word, 37> kWords = {{
    {U"银行", "yin2 hang2"}, {U"行长", "hang2 zhang3"}, {U"长城", "chang2 cheng2"},   {U"长短", "chang2 duan3"}, {U"很长", "hen3 chang2"},
    {U"长大", "zhang3 da4"}, {U"重要", "zhong4 yao4"},  {U"重新", "chong2 xin1"},     {U"音乐", "yin1 yue4"},    {U"快乐", "kuai4 le4"},
    {U"了解", "liao3 jie3"}, {U"好了", "hao3 le5"},     {U"睡觉", "shui4 jiao4"},     {U"觉得", "jue2 de5"},     {U"地方", "di4 fang5"},
    {U"地图", "di4 tu2"},    {U"土地", "tu3 di4"},      {U"目的", "mu4 di4"},         {U"的确", "di2 que4"},     {U"一个", "yi2 ge4"},
    {U"一样", "yi2 yang4"},  {U"不是", "bu2 shi4"},     {U"不要", "bu2 yao4"},        {U"不对", "bu2 dui4"},     {U"还是", "hai2 shi4"},
    {U"还有", "hai2 you3"},  {U"还给", "huan2 gei3"},   {U"头发", "tou2 fa5"},        {U"理发", "li3 fa4"},      {U"便宜", "pian2 yi5"},
    {U"着急", "zhao2 ji2"},  {U"睡着", "shui4 zhao2"},  {U"差不多", "cha4 bu5 duo1"}, {U"出差", "chu1 chai1"},   {U"暖和", "nuan3 huo5"},
    {U"大夫", "dai4 fu5"},   {U"谢谢", "xie4 xie5"},
}};

constexpr std::size_t kReadChunkBytes = 1 << 20;
constexpr std::string_view kMandarinField = "kMandarin";

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

// Decompresses a .bz2 file that may hold several concatenated streams, as bzip2 itself accepts.
class Bz2Reader {
 public:
  explicit Bz2Reader(std::FILE* file) : file_(file) {}
  Bz2Reader(const Bz2Reader&) = delete;
  Bz2Reader& operator=(const Bz2Reader&) = delete;
  ~Bz2Reader() { close(); }

  // Appends up to `max_bytes` to `out`; returns false at the end of the data; sets error() on failure.
  bool read(std::string& out, std::size_t max_bytes) {
    if (done_) return false;
    if (bz_ == nullptr && !open()) return false;
    const std::size_t old_size = out.size();
    out.resize(old_size + max_bytes);
    int status = BZ_OK;
    const int n = BZ2_bzRead(&status, bz_, out.data() + old_size, static_cast<int>(max_bytes));
    out.resize(old_size + static_cast<std::size_t>(std::max(n, 0)));
    if (status == BZ_OK) return true;
    if (status != BZ_STREAM_END) return fail("bzip2 error " + std::to_string(status));
    void* unused = nullptr;
    int unused_count = 0;
    BZ2_bzReadGetUnused(&status, bz_, &unused, &unused_count);
    pending_.assign(static_cast<const char*>(unused), static_cast<std::size_t>(unused_count));
    close();
    return true;
  }

  const std::string& error() const { return error_; }

 private:
  bool open() {
    if (pending_.empty()) {
      const int next = std::fgetc(file_);
      if (next == EOF) {
        done_ = true;
        return false;
      }
      std::ungetc(next, file_);
    }
    int status = BZ_OK;
    bz_ = BZ2_bzReadOpen(&status, file_, 0, 0, pending_.data(), static_cast<int>(pending_.size()));
    if (status != BZ_OK) {
      bz_ = nullptr;
      return fail("bzip2 error " + std::to_string(status));
    }
    return true;
  }

  void close() {
    if (bz_ == nullptr) return;
    int status = BZ_OK;
    BZ2_bzReadClose(&status, bz_);
    bz_ = nullptr;
  }

  bool fail(std::string message) {
    error_ = std::move(message);
    done_ = true;
    return false;
  }

  std::FILE* file_;
  BZFILE* bz_ = nullptr;
  std::string pending_;  // bytes read past the end of one stream: the start of the next
  std::string error_;
  bool done_ = false;
};

// "U+77E5\tkMandarin\tzhī" -> entry; other lines -> nullopt.
std::optional<HanziDictionary::Entry> parse_mandarin_line(std::string_view line) {
  if (!line.starts_with("U+")) return std::nullopt;
  const auto tab1 = line.find('\t');
  if (tab1 == std::string_view::npos) return std::nullopt;
  const auto tab2 = line.find('\t', tab1 + 1);
  if (tab2 == std::string_view::npos || line.substr(tab1 + 1, tab2 - tab1 - 1) != kMandarinField) { return std::nullopt; }
  std::uint32_t value = 0;
  const char* first = line.data() + 2;
  const char* last = line.data() + tab1;
  const auto [end, ec] = std::from_chars(first, last, value, 16);
  if (ec != std::errc() || end != last) return std::nullopt;
  std::string_view readings = line.substr(tab2 + 1);
  if (readings.ends_with('\r')) readings.remove_suffix(1);
  return HanziDictionary::Entry{static_cast<char32_t>(value), std::string(readings)};
}

}  // namespace

bool is_hanzi(char32_t c) {
  return c == 0x3007 ||                   // 〇
         (c >= 0x3400 && c <= 0x4DBF) ||  // extension A
         (c >= 0x4E00 && c <= 0x9FFF) ||  // unified ideographs
         (c >= 0xF900 && c <= 0xFAFF) ||  // compatibility ideographs
         (c >= 0x20000 && c <= 0x3FFFF);  // extensions B-H, compatibility supplement (planes 2-3)
}

HanziDictionary::HanziDictionary(std::vector<Entry> entries) : entries_(std::move(entries)) {
  std::ranges::stable_sort(entries_, {}, &Entry::code_point);
  const auto duplicates = std::ranges::unique(entries_, {}, &Entry::code_point);
  entries_.erase(duplicates.begin(), duplicates.end());
}

std::expected<HanziDictionary, std::string> HanziDictionary::load_unihan(const std::filesystem::path& path) {
  const auto fail = [&](const std::string& what) { return std::unexpected("unihan: " + path.string() + ": " + what); };
  const File file(std::fopen(path.c_str(), "rb"));
  if (!file) return fail(std::strerror(errno));

  std::vector<Entry> entries;
  entries.reserve(45'000);
  Bz2Reader reader(file.get());
  std::string text;
  std::size_t line_start = 0;
  bool more = true;
  while (more) {
    text.erase(0, line_start);
    line_start = 0;
    more = reader.read(text, kReadChunkBytes);
    if (!reader.error().empty()) return fail(reader.error());
    const std::string_view view = text;
    for (auto newline = view.find('\n'); newline != std::string_view::npos; newline = view.find('\n', line_start)) {
      if (auto entry = parse_mandarin_line(view.substr(line_start, newline - line_start))) { entries.push_back(std::move(*entry)); }
      line_start = newline + 1;
    }
  }
  if (auto entry = parse_mandarin_line(std::string_view(text).substr(line_start))) { entries.push_back(std::move(*entry)); }
  if (entries.empty()) return fail("no kMandarin readings");
  return HanziDictionary(std::move(entries));
}

const HanziDictionary::Entry* HanziDictionary::find(char32_t code_point) const {
  const auto found = std::ranges::lower_bound(entries_, code_point, {}, &Entry::code_point);
  if (found == entries_.end() || found->code_point != code_point) return nullptr;
  return &*found;
}

std::optional<std::string_view> HanziDictionary::reading(char32_t code_point) const {
  const auto all = readings(code_point);
  if (!all) return std::nullopt;
  return all->substr(0, all->find(' '));
}

std::optional<std::string_view> HanziDictionary::readings(char32_t code_point) const {
  const Entry* entry = find(code_point);
  if (entry == nullptr) return std::nullopt;
  return std::string_view(entry->readings);
}

const HanziDictionary::Word* HanziDictionary::longest_word(std::u32string_view text) {
  const Word* best = nullptr;
  for (const Word& word : kWords) {
    if (!text.starts_with(word.hanzi)) continue;
    if (best == nullptr || word.hanzi.size() > best->hanzi.size()) best = &word;
  }
  return best;
}

std::span<const HanziDictionary::Word> HanziDictionary::words() { return kWords; }

std::expected<const HanziDictionary*, std::string> default_hanzi_dictionary() {
  static const std::expected<HanziDictionary, std::string> loaded = HanziDictionary::load_unihan();
  if (!loaded) return std::unexpected(loaded.error());
  return &*loaded;
}

}  // namespace fayin::text
