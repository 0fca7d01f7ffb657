#include "text/hanzi.hpp"

#include <bzlib.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <unordered_map>

#include "text/pinyin.hpp"
#include "text/pinyin_phrases.hpp"
#include "text/tone_sandhi.hpp"
#include "text/utf8.hpp"

#if !defined(FAYIN_CEDICT_PATH) || !defined(FAYIN_PHRASES_PATH)
#error "FAYIN_CEDICT_PATH and FAYIN_PHRASES_PATH are set by server/text/CMakeLists.txt"
#endif

namespace fayin::text {
namespace {

constexpr std::size_t kReadChunkBytes = 1 << 20;
constexpr std::string_view kMandarinField = "kMandarin";
constexpr std::string_view kStandard2013Field = "kTGHZ2013";
constexpr std::string_view kStandard1983Field = "kXHC1983";
constexpr std::string_view kSpokenField = "kHanyuPinlu";
constexpr std::string_view kSimplifiedField = "kSimplifiedVariant";
constexpr std::string_view kSemanticField = "kSemanticVariant";
// terra_pinyin writes 儿 in an r-coloured word (这儿 zhèr) as the syllable r; it is animated as the syllable er.
constexpr std::string_view kErhuaSyllable = "r5";
constexpr std::string_view kErSyllable = "er5";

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

// "U+77E5" -> U+77E5; anything else -> nullopt.
std::optional<char32_t> parse_code_point(std::string_view text) {
  if (!text.starts_with("U+")) return std::nullopt;
  std::uint32_t value = 0;
  const char* first = text.data() + 2;
  const char* last = text.data() + text.size();
  const auto [end, ec] = std::from_chars(first, last, value, 16);
  if (ec != std::errc() || end != last) return std::nullopt;
  return static_cast<char32_t>(value);
}

struct UnihanLine {
  char32_t code_point = 0;
  std::string_view field;
  std::string_view value;
};

// "U+77E5\tkMandarin\tzhī" -> {U+77E5, kMandarin, zhī}; other lines -> nullopt.
std::optional<UnihanLine> parse_unihan_line(std::string_view line) {
  if (!line.starts_with("U+")) return std::nullopt;
  const auto tab1 = line.find('\t');
  if (tab1 == std::string_view::npos) return std::nullopt;
  const auto tab2 = line.find('\t', tab1 + 1);
  if (tab2 == std::string_view::npos) return std::nullopt;
  const auto code_point = parse_code_point(line.substr(0, tab1));
  if (!code_point) return std::nullopt;
  std::string_view value = line.substr(tab2 + 1);
  if (value.ends_with('\r')) value.remove_suffix(1);
  return UnihanLine{*code_point, line.substr(tab1 + 1, tab2 - tab1 - 1), value};
}

// Calls `line` with every line of a bzip2-compressed file (a last line without a newline too).
template <typename OnLine>
std::expected<void, std::string> for_each_bz2_line(const std::filesystem::path& path, OnLine line) {
  const auto fail = [&](const std::string& what) { return std::unexpected("unihan: " + path.string() + ": " + what); };
  const File file(std::fopen(path.c_str(), "rb"));
  if (!file) return fail(std::strerror(errno));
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
      line(view.substr(line_start, newline - line_start));
      line_start = newline + 1;
    }
  }
  line(std::string_view(text).substr(line_start));
  return {};
}

// "0121.040:cháng 1456.020:zhǎng" (kXHC1983) or "486.030,486.040:zhù" (kTGHZ2013) -> "cháng zhǎng", each once.
std::string standard_readings_of(std::string_view value) {
  std::vector<std::string_view> readings;
  std::size_t begin = 0;
  while (begin < value.size()) {
    const auto end = std::min(value.find(' ', begin), value.size());
    const std::string_view token = value.substr(begin, end - begin);
    const auto colon = token.rfind(':');
    const std::string_view reading = colon == std::string_view::npos ? token : token.substr(colon + 1);
    if (!reading.empty() && std::ranges::find(readings, reading) == readings.end()) readings.push_back(reading);
    begin = end + 1;
  }
  std::string out;
  for (const std::string_view reading : readings) {
    if (!out.empty()) out.push_back(' ');
    out += reading;
  }
  return out;
}

// Splits on single spaces.
std::vector<std::string_view> split_words(std::string_view text) {
  std::vector<std::string_view> out;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const auto end = std::min(text.find(' ', begin), text.size());
    if (end > begin) out.push_back(text.substr(begin, end - begin));
    begin = end + 1;
  }
  return out;
}

// A reading as tone-numbered letters ("zhǎng", "zhang3" -> "zhang3"), or nullopt when it is not pinyin.
std::optional<std::string> numbered(std::string_view reading) {
  const auto spelled = normalize_pinyin(reading, 1);
  if (!spelled) return std::nullopt;
  return spelled->letters + std::to_string(spelled->tone);
}

bool same_letters(std::string_view a, std::string_view b) { return a.substr(0, a.size() - 1) == b.substr(0, b.size() - 1); }

// A character's readings as the word reader compares them, tone-numbered once: the words name each character
// many times.
struct NumberedReadings {
  std::vector<std::string> standard;                   // the standard's (kMandarin's when it lists none)
  std::string own;                                     // HanziDictionary::reading, or empty
  std::vector<std::pair<std::string, double>> spoken;  // kHanyuPinlu "huan(252)": reading (empty if not pinyin), count
  double spoken_total = 0;
};

NumberedReadings numbered_readings(const HanziDictionary& characters, char32_t c) {
  NumberedReadings out;
  const auto standard = characters.standard_readings(c);
  for (const std::string_view reading : split_words(standard ? *standard : characters.readings(c).value_or(""))) {
    if (auto n = numbered(reading)) out.standard.push_back(std::move(*n));
  }
  out.own = numbered(characters.reading(c).value_or("")).value_or("");
  for (const std::string_view token : split_words(characters.spoken(c))) {
    const auto open = token.find('(');
    if (open == std::string_view::npos) continue;
    double n = 0;
    const std::string_view digits = token.substr(open + 1, token.size() - open - 2);
    if (std::from_chars(digits.data(), digits.data() + digits.size(), n).ec != std::errc()) continue;
    out.spoken_total += n;
    out.spoken.emplace_back(numbered(token.substr(0, open)).value_or(""), n);
  }
  return out;
}

// The share of a character's spoken occurrences that have this reading; for 一 and 不, whose tone in a word is
// their tone sandhi's, that have its letters with any full tone. 0 when unknown.
double spoken_share(char32_t character, const NumberedReadings& readings, std::string_view syllable) {
  const bool sandhi = (character == U'一' || character == U'不') && syllable.back() != '5';
  double count = 0;
  for (const auto& [reading, n] : readings.spoken) {
    if (reading.empty()) continue;
    if (sandhi ? same_letters(reading, syllable) && reading.back() != '5' : reading == syllable) count += n;
  }
  return readings.spoken_total > 0 ? count / readings.spoken_total : 0;
}

bool neutral(std::string_view syllable) { return syllable.back() == '5'; }

std::string joined(const std::vector<std::string>& syllables) {
  std::string out;
  for (const std::string& s : syllables) {
    if (!out.empty()) out.push_back(' ');
    out += s;
  }
  return out;
}

// The terra_pinyin words as the mainland standard reads them: grouped by their simplified spelling, each
// syllable checked against the standard, and of a word's several readings the one most of whose syllables
// the standard lists; of those, the letters listed first (睡覺 shuì jiào before shuì jué: a character's spoken
// shares say nothing of which word it is in), and of those tones the ones spoken most often for their
// characters (喜歡 xǐ huan before xǐ huān), then the one closest to its characters' own readings, then a
// neutral one, then the first. CC-CEDICT's words then correct them (merged) or add to them (cedict_only); npm pinyin's
// phrases decide between a word's readings (Score::phrase), vote for neutral tones (merged) and add words (phrase_only).
class WordReader {
 public:
  WordReader(const HanziDictionary& characters, const std::unordered_map<char32_t, char32_t>& simplified)
      : characters_(characters), simplified_(simplified) {}

  // One "長度<TAB>chang2 du4[<TAB>weight]" line; a line that is not such a word of two or more characters is skipped.
  void add(std::string_view line) {
    const auto tab = line.find('\t');
    if (tab == std::string_view::npos || line.starts_with('#')) return;
    const auto decoded = decode_utf8(line.substr(0, tab));
    if (!decoded || decoded->size() < 2) return;
    std::string_view rest = line.substr(tab + 1);
    rest = rest.substr(0, rest.find('\t'));
    if (rest.ends_with('\r')) rest.remove_suffix(1);
    const auto syllables = split_words(rest);
    if (syllables.size() != decoded->size()) return;
    std::u32string written;
    std::u32string hanzi;
    for (const CodePoint& c : *decoded) {
      if (!is_hanzi(c.value)) return;
      written.push_back(c.value);
      const auto found = simplified_.find(c.value);
      hanzi.push_back(found == simplified_.end() ? c.value : found->second);
    }
    Reading reading{std::move(written), {}};
    for (const std::string_view syllable : syllables) {
      auto spelled = numbered(syllable == kErhuaSyllable ? kErSyllable : syllable);
      if (!spelled) return;
      reading.syllables.push_back(std::move(*spelled));
    }
    group_of(hanzi).readings.push_back(std::move(reading));
  }

  // The readings CC-CEDICT gives a simplified word, tone-numbered in lower case (a name's too: 明朝 Míng cháo is
  // a reading of 明朝), each once; one with a syllable that is not Mandarin (xx5) or of another length is skipped.
  void add(const CedictWord& word) {
    std::vector<std::vector<std::string>> readings;
    for (const std::string& written : word.readings) {
      auto reading = spelled(written, word.hanzi.size());
      if (!reading || std::ranges::find(readings, *reading) != readings.end()) continue;
      readings.push_back(std::move(*reading));
    }
    if (readings.empty()) return;
    ++cedict_words_;
    group_of(word.hanzi).cedict = std::move(readings);
  }

  // The reading npm pinyin's phrase dictionary gives a word, tone-numbered; one with a syllable that is not
  // Mandarin or of another length is skipped.
  void add(const PinyinPhrase& phrase) {
    auto reading = spelled(phrase.reading, phrase.hanzi.size());
    if (!reading) return;
    ++phrases_words_;
    group_of(phrase.hanzi).phrase = std::move(*reading);
  }

  std::size_t cedict_words() const { return cedict_words_; }
  std::size_t phrases_words() const { return phrases_words_; }
  std::size_t groups() const { return groups_.size(); }
  void reserve(std::size_t groups) {
    index_.reserve(groups);
    groups_.reserve(groups);
  }

  std::vector<HanziDictionary::Word> words() const {
    std::vector<HanziDictionary::Word> out;
    out.reserve(groups_.size());
    for (const Group& group : groups_) {
      if (group.readings.empty() && group.cedict.empty()) {
        out.push_back({group.hanzi, joined(phrase_only(group))});
        continue;
      }
      if (group.readings.empty()) {
        out.push_back({group.hanzi, joined(cedict_only(group))});
        continue;
      }
      auto terra = best_terra(group);
      if (!group.cedict.empty()) terra = merged(group.hanzi, terra, closest(group.hanzi, terra, group.cedict), group.phrase);
      out.push_back({group.hanzi, joined(terra)});
    }
    return out;
  }

 private:
  struct Score {
    int standard;   // syllables the standard lists as written
    int phrase;     // 1 when npm pinyin's phrase dictionary gives the same letters
    int listed;     // minus the place in the file of the first reading spelled with the same letters
    double spoken;  // the sum of the syllables' spoken shares
    int own;        // syllables that are their character's own reading
    int neutral;    // neutral syllables
    auto operator<=>(const Score&) const = default;
  };
  struct Reading {
    std::u32string written;              // the characters as terra_pinyin writes them
    std::vector<std::string> syllables;  // tone-numbered
  };
  struct Group {
    std::u32string hanzi;                            // simplified
    std::vector<Reading> readings;                   // terra_pinyin's
    std::vector<std::vector<std::string>> cedict{};  // CC-CEDICT's, tone-numbered, in its order
    std::vector<std::string> phrase{};               // npm pinyin's, tone-numbered, or empty
  };

  // Whether two readings have the same letters syllable by syllable.
  static bool same_spelling(const std::vector<std::string>& a, const std::vector<std::string>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t k = 0; k < a.size(); ++k) {
      if (!same_letters(a[k], b[k])) return false;
    }
    return true;
  }

  // 一 and 不 given their tone sandhi within the word, as the front end gives it outside words.
  static std::vector<std::string> with_sandhi(const std::u32string& hanzi, std::vector<std::string> out) {
    for (std::size_t k = 0; k + 1 < out.size(); ++k) {
      if (out[k] != "yi1" && out[k] != "bu4") continue;
      const char32_t before = k == 0 ? U'\0' : hanzi[k - 1];
      const int next_tone = out[k + 1].back() - '0';
      if (const auto tone = yi_bu_sandhi(hanzi[k], before, next_tone)) out[k] = *tone;
    }
    return out;
  }

  // A word list's reading of a word of `length` characters, its syllables space separated as cedict_syllable reads
  // them, tone-numbered; nullopt when a syllable is not Mandarin or their count is not the word's.
  std::optional<std::vector<std::string>> spelled(std::string_view written, std::size_t length) {
    const auto syllables = split_words(written);
    if (syllables.size() != length) return std::nullopt;
    std::vector<std::string> reading;
    for (const std::string_view syllable : syllables) {
      const auto& one = cedict_syllable(syllable);
      if (!one) return std::nullopt;
      reading.push_back(*one);
    }
    return reading;
  }

  // A syllable as CC-CEDICT writes it ("Da4", "lu:4", "r5") tone-numbered ("da4", "lv4", "er5"), or nullopt when it
  // is not a Mandarin syllable; each of the few thousand spellings is read once.
  const std::optional<std::string>& cedict_syllable(std::string_view written) {
    const auto found = cedict_syllables_.find(written);
    if (found != cedict_syllables_.end()) return found->second;
    auto spelled = numbered(written == kErhuaSyllable || written == "R5" ? kErSyllable : written);
    if (spelled && !parse_pinyin_syllable(*spelled, 1)) spelled.reset();
    return cedict_syllables_.emplace(std::string(written), std::move(spelled)).first->second;
  }

  Group& group_of(const std::u32string& hanzi) {
    auto [group, inserted] = index_.try_emplace(hanzi, groups_.size());
    if (inserted) groups_.push_back({hanzi, {}, {}, {}});
    return groups_[group->second];
  }

  // A reading's syllables checked against the standard, and its score.
  std::pair<Score, std::vector<std::string>> scored(const std::u32string& written, const std::u32string& hanzi,
                                                    const std::vector<std::string>& syllables,
                                                    const std::vector<std::string>& phrase) const {
    Score score{0, 0, 0, 0, 0, 0};
    std::vector<std::string> out;
    for (std::size_t k = 0; k < syllables.size(); ++k) {
      auto [syllable, standard] = checked(written[k], hanzi[k], syllables[k]);
      score.standard += standard ? 1 : 0;
      const NumberedReadings& readings = numbered_of(hanzi[k]);
      score.spoken += spoken_share(hanzi[k], readings, syllable);
      score.own += syllable == readings.own ? 1 : 0;
      score.neutral += neutral(syllable) ? 1 : 0;
      out.push_back(std::move(syllable));
    }
    score.phrase = same_spelling(out, phrase) ? 1 : 0;
    return {score, std::move(out)};
  }

  std::vector<std::string> best_terra(const Group& group) const {
    std::vector<std::pair<Score, std::vector<std::string>>> checked_readings;
    std::vector<std::string> spellings;  // each reading's syllables without their tones, in the file's order
    for (const Reading& reading : group.readings) {
      auto checked_reading = scored(reading.written, group.hanzi, reading.syllables, group.phrase);
      std::string letters;
      for (const std::string& syllable : checked_reading.second) letters += syllable.substr(0, syllable.size() - 1) + ' ';
      const auto first_spelled = std::ranges::find(spellings, letters);
      checked_reading.first.listed = -static_cast<int>(first_spelled - spellings.begin());
      if (first_spelled == spellings.end()) spellings.push_back(letters);
      checked_readings.push_back(std::move(checked_reading));
    }
    return std::ranges::max_element(checked_readings, {}, &std::pair<Score, std::vector<std::string>>::first)->second;
  }

  // A word only CC-CEDICT lists: of its readings (in CC-CEDICT's alphabetical order, which says nothing of which is
  // spoken more) the best as terra_pinyin's are chosen but for their order, with 一 and 不 given their tone sandhi
  // within the word as the front end gives it outside words (CC-CEDICT writes 一 yī and 不 bù throughout).
  // Of several, the one npm pinyin's phrase dictionary gives the letters of (便宜 pián yi).
  std::vector<std::string> cedict_only(const Group& group) const {
    std::vector<std::pair<Score, std::vector<std::string>>> checked_readings;
    for (const auto& reading : group.cedict) checked_readings.push_back(scored(group.hanzi, group.hanzi, reading, group.phrase));
    return with_sandhi(group.hanzi,
                       std::ranges::max_element(checked_readings, {}, &std::pair<Score, std::vector<std::string>>::first)->second);
  }

  // A word only npm pinyin's phrase dictionary lists (长剑 cháng jiàn): its one reading, each syllable checked against
  // the standard, with 一 and 不 given their tone sandhi (it writes yī and bù throughout).
  std::vector<std::string> phrase_only(const Group& group) const {
    return with_sandhi(group.hanzi, scored(group.hanzi, group.hanzi, group.phrase, group.phrase).second);
  }

  // Of CC-CEDICT's readings of a word, the one closest to terra_pinyin's: fewest syllables of other letters, then
  // fewest other full tones (a neutral tone is decided apart), then most syllables the same, then most the standard
  // lists, then the first. CC-CEDICT corrects terra_pinyin's reading of the word; it does not pick another word
  // (便宜 biàn yí stays, though CC-CEDICT also lists pián yi).
  const std::vector<std::string>& closest(const std::u32string& hanzi, const std::vector<std::string>& terra,
                                          const std::vector<std::vector<std::string>>& cedict) const {
    const auto score = [&](const std::vector<std::string>& reading) {
      std::array<int, 4> s{0, 0, 0, 0};
      for (std::size_t k = 0; k < reading.size(); ++k) {
        const bool letters = same_letters(reading[k], terra[k]);
        s[0] -= letters ? 0 : 1;
        s[1] -= letters && reading[k] != terra[k] && !neutral(reading[k]) && !neutral(terra[k]) ? 1 : 0;
        s[2] += reading[k] == terra[k] ? 1 : 0;
        s[3] += lists(numbered_of(hanzi[k]).standard, reading[k]) ? 1 : 0;
      }
      return s;
    };
    return *std::ranges::max_element(cedict, {}, score);
  }

  // terra_pinyin's checked reading of a word corrected by CC-CEDICT's, syllable by syllable (docs/readings.md, step 3):
  // - 一 and 不 keep terra_pinyin's syllable (its tone sandhi; CC-CEDICT writes none);
  // - other letters: CC-CEDICT's when the standard lists them for the character (似乎 sì, 血液 xuè, 角色 jué), with
  //   CC-CEDICT's tone, or with the standard's first tone of those letters when only CC-CEDICT makes it neutral;
  // - the same letters, both full tones: CC-CEDICT's tone when the standard lists it (成绩 jì, 应用 yìng);
  // - neutral in one dictionary only: the full tone, from whichever has it (checked against the standard), unless
  //   npm pinyin's phrase dictionary (`phrase`, or empty) makes it neutral too: then two of the three word lists do.
  //   Its full tone is no vote: it leaves full most of the neutral tones CC-CEDICT gives (衣服 yī fú, 丈夫 zhàng fū).
  std::vector<std::string> merged(const std::u32string& hanzi, std::vector<std::string> terra, const std::vector<std::string>& cedict,
                                  const std::vector<std::string>& phrase) const {
    for (std::size_t k = 0; k < terra.size(); ++k) {
      const char32_t c = hanzi[k];
      std::string& t = terra[k];
      const std::string& e = cedict[k];
      if (c == U'一' || c == U'不' || t == e) continue;
      // npm pinyin makes CC-CEDICT's neutral syllable neutral too.
      const bool phrase_neutral = !phrase.empty() && neutral(phrase[k]) && same_letters(phrase[k], e);
      const std::vector<std::string>& standard = numbered_of(c).standard;
      if (!same_letters(t, e)) {
        if (!lists(standard, e)) continue;
        if (!neutral(e) || neutral(t) || phrase_neutral) {
          t = e;
          continue;
        }
        t = *std::ranges::find_if(standard, [&](const std::string& s) { return same_letters(s, e); });
        continue;
      }
      if (neutral(t) != neutral(e)) {
        if (phrase_neutral && !neutral(t)) t = e;
        if (!phrase_neutral && neutral(t)) t = checked(c, c, e).first;
        continue;
      }
      if (std::ranges::find(standard, e) != standard.end()) t = e;
    }
    return terra;
  }

  // Whether the standard lists the syllable for a character: as written, or for a neutral one its letters with a tone.
  static bool lists(const std::vector<std::string>& standard, std::string_view syllable) {
    if (!neutral(syllable)) return std::ranges::find(standard, syllable) != standard.end();
    return std::ranges::any_of(standard, [&](const std::string& s) { return same_letters(s, syllable); });
  }

  const NumberedReadings& numbered_of(char32_t c) const {
    auto found = numbered_.find(c);
    if (found == numbered_.end()) found = numbered_.emplace(c, numbered_readings(characters_, c)).first;
    return found->second;
  }

  // The syllable as the standard reads the character, and whether the standard lists it as written: a neutral
  // tone and the tone sandhi of 一 and 不 are kept; another reading the standard does not list becomes the
  // standard's reading of the same letters (研究 jiu4 -> jiu1), else the character's own first reading.
  std::pair<std::string, bool> checked(char32_t written, char32_t hanzi, const std::string& syllable) const {
    if (syllable.back() == '5') return {syllable, true};
    if ((hanzi == U'一' && same_letters(syllable, "yi1")) || (hanzi == U'不' && same_letters(syllable, "bu4"))) return {syllable, true};
    std::vector<std::string> standard = numbered_of(written).standard;
    if (written != hanzi) std::ranges::copy(numbered_of(hanzi).standard, std::back_inserter(standard));
    if (standard.empty() || std::ranges::find(standard, syllable) != standard.end()) return {syllable, true};
    const auto same = std::ranges::find_if(standard, [&](const std::string& s) { return same_letters(s, syllable); });
    if (same != standard.end()) return {*same, false};
    const std::string& own = numbered_of(hanzi).own;
    return {own.empty() ? syllable : own, false};
  }

  const HanziDictionary& characters_;
  const std::unordered_map<char32_t, char32_t>& simplified_;
  std::unordered_map<std::u32string, std::size_t> index_;
  std::vector<Group> groups_;
  std::size_t cedict_words_ = 0;
  std::size_t phrases_words_ = 0;
  std::map<std::string, std::optional<std::string>, std::less<>> cedict_syllables_;
  mutable std::unordered_map<char32_t, NumberedReadings> numbered_;  // filled as words() meets each character
};

}  // namespace

bool is_hanzi(char32_t c) {
  return c == 0x3007 ||                   // 〇
         (c >= 0x3400 && c <= 0x4DBF) ||  // extension A
         (c >= 0x4E00 && c <= 0x9FFF) ||  // unified ideographs
         (c >= 0xF900 && c <= 0xFAFF) ||  // compatibility ideographs
         (c >= 0x20000 && c <= 0x3FFFF);  // extensions B-H, compatibility supplement (planes 2-3)
}

std::optional<std::u32string> hanzi_word(std::string_view utf8) {
  const auto decoded = decode_utf8(utf8);
  if (!decoded || decoded->size() < 2) return std::nullopt;
  std::u32string out;
  for (const CodePoint& c : *decoded) {
    if (!is_hanzi(c.value)) return std::nullopt;
    out.push_back(c.value);
  }
  return out;
}

std::expected<std::string, std::string> read_word_list(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) return std::unexpected(std::strerror(errno));
  std::string text{std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
  if (file.bad()) return std::unexpected("read failed");
  return text;
}

HanziDictionary::HanziDictionary(std::vector<Entry> entries, std::vector<Word> words)
    : entries_(std::move(entries)), words_(std::move(words)) {
  std::ranges::stable_sort(entries_, {}, &Entry::code_point);
  const auto duplicates = std::ranges::unique(entries_, {}, &Entry::code_point);
  entries_.erase(duplicates.begin(), duplicates.end());
  std::ranges::stable_sort(words_, {}, &Word::hanzi);
  const auto duplicate_words = std::ranges::unique(words_, {}, &Word::hanzi);
  words_.erase(duplicate_words.begin(), duplicate_words.end());
  for (const Word& word : words_) longest_word_ = std::max(longest_word_, word.hanzi.size());
}

std::expected<HanziDictionary, std::string> HanziDictionary::load_unihan(const std::filesystem::path& path) {
  std::vector<Entry> entries;
  entries.reserve(45'000);
  std::unordered_map<char32_t, std::string> standard_2013;
  std::unordered_map<char32_t, std::string> standard_1983;
  std::unordered_map<char32_t, std::string> spoken;
  const auto read = for_each_bz2_line(path, [&](std::string_view text) {
    const auto line = parse_unihan_line(text);
    if (!line) return;
    if (line->field == kMandarinField) entries.push_back({line->code_point, std::string(line->value), {}, {}});
    if (line->field == kStandard2013Field) standard_2013[line->code_point] = standard_readings_of(line->value);
    if (line->field == kStandard1983Field) standard_1983[line->code_point] = standard_readings_of(line->value);
    if (line->field == kSpokenField) spoken[line->code_point] = std::string(line->value);
  });
  if (!read) return std::unexpected(read.error());
  if (entries.empty()) return std::unexpected("unihan: " + path.string() + ": no kMandarin readings");
  for (Entry& entry : entries) {
    if (auto found = standard_2013.find(entry.code_point); found != standard_2013.end()) {
      entry.standard = std::move(found->second);
    } else if (auto older = standard_1983.find(entry.code_point); older != standard_1983.end()) {
      entry.standard = std::move(older->second);
    }
    if (auto found = spoken.find(entry.code_point); found != spoken.end()) entry.spoken = std::move(found->second);
  }
  return HanziDictionary(std::move(entries));
}

std::expected<HanziDictionary, std::string> HanziDictionary::load(const Sources& sources) {
  auto characters = load_unihan(sources.readings);
  if (!characters) return characters;
  // A traditional character's simplified one: its kSimplifiedVariant, else its kSemanticVariant's (爲, a variant
  // of 為, has none of its own: 成爲 is 成为).
  std::unordered_map<char32_t, char32_t> simplified;
  std::unordered_map<char32_t, char32_t> semantic;
  const auto variants = for_each_bz2_line(sources.variants, [&](std::string_view text) {
    const auto line = parse_unihan_line(text);
    if (!line || (line->field != kSimplifiedField && line->field != kSemanticField)) return;
    const auto first = parse_code_point(line->value.substr(0, line->value.find_first_of(" <")));
    if (!first || *first == line->code_point) return;
    (line->field == kSimplifiedField ? simplified : semantic).emplace(line->code_point, *first);
  });
  if (!variants) return std::unexpected(variants.error());
  for (const auto& [character, variant] : semantic) {
    const auto found = simplified.find(variant);
    if (found != simplified.end()) simplified.emplace(character, found->second);
  }

  std::ifstream in(sources.words, std::ios::binary);
  if (!in) return std::unexpected("words: " + sources.words.string() + ": " + std::strerror(errno));
  WordReader reader(*characters, simplified);
  bool body = false;  // past the YAML header's "..." line
  for (std::string line; std::getline(in, line);) {
    if (!body) {
      body = line == "..." || line == "...\r";
      continue;
    }
    reader.add(line);
  }
  if (reader.groups() == 0) return std::unexpected("words: " + sources.words.string() + ": no words after the header's \"...\" line");
  if (!sources.cedict.empty()) {
    const auto cedict = read_cedict(sources.cedict);
    if (!cedict) return std::unexpected(cedict.error());
    reader.reserve(reader.groups() + cedict->size());
    for (const CedictWord& word : *cedict) reader.add(word);
    if (reader.cedict_words() == 0) return std::unexpected("cedict: " + sources.cedict.string() + ": no words of two or more Hanzi");
  }
  if (!sources.phrases.empty()) {
    const auto phrases = read_pinyin_phrases(sources.phrases);
    if (!phrases) return std::unexpected(phrases.error());
    for (const PinyinPhrase& phrase : *phrases) reader.add(phrase);
    if (reader.phrases_words() == 0) return std::unexpected("phrases: " + sources.phrases.string() + ": no words of two or more Hanzi");
  }
  std::vector<Entry> entries(characters->entries().begin(), characters->entries().end());
  HanziDictionary out(std::move(entries), reader.words());
  out.cedict_words_ = reader.cedict_words();
  out.phrases_words_ = reader.phrases_words();
  return out;
}

const HanziDictionary::Entry* HanziDictionary::find(char32_t code_point) const {
  const auto found = std::ranges::lower_bound(entries_, code_point, {}, &Entry::code_point);
  if (found == entries_.end() || found->code_point != code_point) return nullptr;
  return &*found;
}

std::optional<std::string_view> HanziDictionary::reading(char32_t code_point) const {
  const Entry* entry = find(code_point);
  if (entry == nullptr) return std::nullopt;
  const std::string_view all = entry->readings;
  const std::string_view first = all.substr(0, all.find(' '));
  if (entry->standard.empty()) return first;
  const auto standard = split_words(entry->standard);
  const auto first_numbered = numbered(first);
  for (const std::string_view reading : standard) {
    if (numbered(reading) == first_numbered) return first;
  }
  return standard.front();
}

std::optional<std::string_view> HanziDictionary::readings(char32_t code_point) const {
  const Entry* entry = find(code_point);
  if (entry == nullptr) return std::nullopt;
  return std::string_view(entry->readings);
}

std::string_view HanziDictionary::spoken(char32_t code_point) const {
  const Entry* entry = find(code_point);
  return entry == nullptr ? std::string_view{} : std::string_view(entry->spoken);
}

std::optional<std::string_view> HanziDictionary::standard_readings(char32_t code_point) const {
  const Entry* entry = find(code_point);
  if (entry == nullptr || entry->standard.empty()) return std::nullopt;
  return std::string_view(entry->standard);
}

const HanziDictionary::Word* HanziDictionary::longest_word(std::u32string_view text) const {
  for (std::size_t length = std::min(longest_word_, text.size()); length >= 2; --length) {
    const std::u32string_view prefix = text.substr(0, length);
    const auto found = std::ranges::lower_bound(words_, prefix, {}, [](const Word& w) { return std::u32string_view(w.hanzi); });
    if (found != words_.end() && found->hanzi == prefix) return &*found;
  }
  return nullptr;
}

std::filesystem::path built_in_cedict_path() { return FAYIN_CEDICT_PATH; }

namespace {

// The file of an npm word list: the one $variable names, none when it is "off", else the built-in path when it
// exists. Why it is left out is appended to `note`.
std::filesystem::path npm_word_list(std::string_view variable, const std::filesystem::path& built_in, std::string_view name,
                                    std::string& note) {
  const auto left_out = [&](const std::string& why) {
    note += (note.empty() ? "" : "; ") + why + ": words read without " + std::string(name);
    return std::filesystem::path();
  };
  const char* set = std::getenv(std::string(variable).c_str());
  if (set != nullptr && set == kWordListOff) return left_out(std::string(variable) + "=off");
  if (set != nullptr) return set;
  if (std::error_code ec; std::filesystem::exists(built_in, ec)) return built_in;
  return left_out(std::string(name) + " not found at " + built_in.string() + " (deploy/install.sh installs it; " + std::string(variable) +
                  "=PATH names another)");
}

}  // namespace

std::filesystem::path built_in_phrases_path() { return FAYIN_PHRASES_PATH; }

// The default sources, CC-CEDICT and npm pinyin's phrases as default_hanzi_dictionary says, and why either is left out.
std::expected<HanziDictionary, std::string> HanziDictionary::load_default() {
  HanziDictionary::Sources sources;
  std::string note;
  sources.cedict = npm_word_list(kCedictVariable, built_in_cedict_path(), "CC-CEDICT", note);
  sources.phrases = npm_word_list(kPhrasesVariable, built_in_phrases_path(), "npm pinyin's phrases", note);
  auto loaded = HanziDictionary::load(sources);
  if (loaded) loaded->words_note_ = std::move(note);
  return loaded;
}

std::expected<const HanziDictionary*, std::string> default_hanzi_dictionary() {
  static const std::expected<HanziDictionary, std::string> loaded = HanziDictionary::load_default();
  if (!loaded) return std::unexpected(loaded.error());
  return &*loaded;
}

}  // namespace fayin::text
