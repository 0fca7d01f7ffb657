#include "text/pinyin_phrases.hpp"

#include <algorithm>
#include <optional>

#include "text/hanzi.hpp"

namespace fayin::text {
namespace {

constexpr std::string_view kObjectStart = "const phrases_dict = {";
constexpr std::string_view kObjectEnd = "};";
// pinyin 4.0.0's lib/cjs/pinyin.js holds 41,140 phrases in its 7,446,419 bytes, with the code and its other data.
constexpr std::size_t kPhrasesReserved = 42'000;
// The shortest word it can keep, `"便宜":[["a"],["b"]]`, is 22 bytes: a shorter text is not given the whole reserve.
constexpr std::size_t kShortestMemberBytes = 22;

// One member line, `"便宜": [["pián"], ["yí"]],`, read left to right.
class Line {
 public:
  explicit Line(std::string_view text) : text_(text) {}

  bool take(std::string_view what) {
    while (at_ < text_.size() && text_[at_] == ' ') ++at_;
    if (!text_.substr(at_).starts_with(what)) return false;
    at_ += what.size();
    return true;
  }
  // A string without escapes (the dictionary writes none), or nullopt.
  std::optional<std::string_view> string() {
    if (!take("\"")) return std::nullopt;
    const auto end = text_.find_first_of("\"\\", at_);
    if (end == std::string_view::npos || text_[end] != '"') return std::nullopt;
    const std::string_view out = text_.substr(at_, end - at_);
    at_ = end + 1;
    return out;
  }
  bool at_end() {
    take("");
    return at_ == text_.size();
  }

 private:
  std::string_view text_;
  std::size_t at_ = 0;
};

struct Member {
  std::string_view word;
  std::string reading;        // "pián yí"
  std::size_t syllables = 0;  // 2
  bool alternatives = false;  // a syllable is given two readings (朝阳 [["zhāo","cháo"], ["yáng"]])
};

// The next quoted syllable of `in`: not empty and without a space (the reading joins syllables with spaces).
std::expected<std::string_view, std::string> syllable(Line& in) {
  const auto quoted = in.string();
  if (!quoted) return std::unexpected("expected a quoted syllable");
  if (quoted->empty() || quoted->find(' ') != std::string_view::npos)
    return std::unexpected("expected one syllable, not \"" + std::string(*quoted) + "\"");
  return *quoted;
}

// `"便宜": [["pián"], ["yí"]],` -> {便宜, "pián yí"}; the error says what was expected.
std::expected<Member, std::string> member(std::string_view text) {
  Line in(text);
  const auto word = in.string();
  if (!word) return std::unexpected("expected a quoted word");
  if (!in.take(":") || !in.take("[")) return std::unexpected("expected ': ['");
  Member out{*word, {}};
  for (bool first = true; first || !in.take("]"); first = false) {
    if (!first && !in.take(",")) return std::unexpected("expected ',' or ']'");
    if (!in.take("[")) return std::unexpected("expected '['");
    const auto first_reading = syllable(in);
    if (!first_reading) return std::unexpected(first_reading.error());
    while (in.take(",")) {
      if (auto alternative = syllable(in); !alternative) return std::unexpected(alternative.error());
      out.alternatives = true;
    }
    if (!in.take("]")) return std::unexpected("expected ']'");
    if (!out.reading.empty()) out.reading.push_back(' ');
    out.reading += *first_reading;
    ++out.syllables;
  }
  in.take(",");
  if (!in.at_end()) return std::unexpected("expected the end of the line");
  return out;
}

}  // namespace

std::expected<std::vector<PinyinPhrase>, std::string> parse_pinyin_phrases(std::string_view text) {
  std::vector<PinyinPhrase> out;
  out.reserve(std::min(kPhrasesReserved, text.size() / kShortestMemberBytes));
  bool inside = false;
  std::size_t number = 0;
  for (std::size_t begin = 0; begin < text.size();) {
    const auto end = std::min(text.find('\n', begin), text.size());
    std::string_view line = text.substr(begin, end - begin);
    begin = end + 1;
    ++number;
    if (line.ends_with('\r')) line.remove_suffix(1);
    if (!inside) {
      inside = line == kObjectStart;
      continue;
    }
    if (line == kObjectEnd) return out;
    const auto parsed = member(line);
    if (!parsed) return std::unexpected("line " + std::to_string(number) + ": " + parsed.error());
    auto hanzi = hanzi_word(parsed->word);
    if (hanzi && !parsed->alternatives && parsed->syllables == hanzi->size()) out.push_back({std::move(*hanzi), parsed->reading});
  }
  if (!inside) return std::unexpected("no line \"" + std::string(kObjectStart) + "\"");
  return std::unexpected("no line \"" + std::string(kObjectEnd) + "\" after \"" + std::string(kObjectStart) + "\"");
}

std::expected<std::vector<PinyinPhrase>, std::string> read_pinyin_phrases(const std::filesystem::path& path) {
  const auto text = read_word_list(path);
  if (!text) return std::unexpected("phrases: " + path.string() + ": " + text.error());
  auto phrases = parse_pinyin_phrases(*text);
  if (!phrases) return std::unexpected("phrases: " + path.string() + ": not npm pinyin's lib/cjs/pinyin.js: " + phrases.error());
  return phrases;
}

}  // namespace fayin::text
