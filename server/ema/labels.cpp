#include "ema/labels.hpp"

#include <fmt/format.h>
#include <charconv>
#include <cmath>

namespace fayin::ema {
namespace {

constexpr double kHtkUnits_per_s = 1e7;  // HTK label times are in 100 ns units
// More tiers or intervals than a TextGrid of one recording has; a larger count is taken for a corrupt file.
constexpr double kMaxTextGridCount = 10'000'000;

std::string fail(std::string_view name, int line, std::string_view what) { return fmt::format("ema: {}: line {}: {}", name, line, what); }

bool parse_double(std::string_view s, double& out) {
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return !s.empty() && ec == std::errc() && ptr == s.data() + s.size();
}

std::vector<std::string_view> split_ws(std::string_view line, std::size_t max_fields) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    if (i >= line.size()) break;
    if (out.size() + 1 == max_fields) {  // the last field takes the rest (labels may contain spaces)
      std::string_view rest = line.substr(i);
      while (!rest.empty() && (rest.back() == '\r' || rest.back() == ' ' || rest.back() == '\t')) rest.remove_suffix(1);
      out.push_back(rest);
      break;
    }
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    out.push_back(line.substr(start, i - start));
  }
  return out;
}

std::vector<std::string_view> lines_of(std::string_view text) {
  std::vector<std::string_view> out;
  while (!text.empty()) {
    const std::size_t end = text.find('\n');
    out.push_back(text.substr(0, end));
    if (end == std::string_view::npos) break;
    text = text.substr(end + 1);
  }
  return out;
}

std::expected<void, EmaError> check_segment(Segment& s, const std::vector<Segment>& so_far, std::string_view name, int line) {
  s.line = line;
  if (!(s.end_s >= s.start_s) || s.start_s < 0)
    return std::unexpected(EmaError{fail(name, line, fmt::format("expected start <= end, got {} {}", s.start_s, s.end_s))});
  if (!so_far.empty() && s.start_s < so_far.back().end_s - 1e-6)
    return std::unexpected(EmaError{
        fail(name, line, fmt::format("segment starts at {} s, before the previous one ends ({} s)", s.start_s, so_far.back().end_s))});
  return {};
}

// "start end label" with times divided by units_per_s (MOCHA .lab: 1, HTK: 1e7).
std::expected<std::vector<Segment>, EmaError> read_start_end(std::string_view text, std::string_view name, double units_per_s) {
  std::vector<Segment> out;
  int line_no = 0;
  for (std::string_view line : lines_of(text)) {
    ++line_no;
    const auto f = split_ws(line, units_per_s == 1.0 ? 3 : 4);
    if (f.empty()) continue;
    Segment s;
    if (f.size() < 3 || !parse_double(f[0], s.start_s) || !parse_double(f[1], s.end_s))
      return std::unexpected(EmaError{fail(name, line_no, "expected \"start end label\"")});
    s.start_s /= units_per_s;
    s.end_s /= units_per_s;
    s.label = std::string(f[2]);
    if (auto ok = check_segment(s, out, name, line_no); !ok) return std::unexpected(ok.error());
    out.push_back(std::move(s));
  }
  if (out.empty()) return std::unexpected(EmaError{fail(name, line_no, "expected at least one segment")});
  return out;
}

std::expected<std::vector<Segment>, EmaError> read_xlabel(std::string_view text, std::string_view name) {
  std::vector<Segment> out;
  int line_no = 0;
  bool in_body = false;
  double previous_end = 0.0;
  for (std::string_view line : lines_of(text)) {
    ++line_no;
    if (!in_body) {
      const auto f = split_ws(line, 0);
      in_body = f.size() == 1 && f[0] == "#";
      continue;
    }
    const auto f = split_ws(line, 3);
    if (f.empty()) continue;
    double end = 0;
    if (f.size() < 2 || !parse_double(f[0], end))
      return std::unexpected(EmaError{fail(name, line_no, "expected \"end_time colour label\"")});
    Segment s{f.size() >= 3 ? std::string(f[2]) : std::string(), previous_end, end};
    if (auto ok = check_segment(s, out, name, line_no); !ok) return std::unexpected(ok.error());
    previous_end = end;
    out.push_back(std::move(s));
  }
  if (!in_body) return std::unexpected(EmaError{fail(name, line_no, "expected a header ended by a line \"#\"")});
  if (out.empty()) return std::unexpected(EmaError{fail(name, line_no, "expected at least one segment")});
  return out;
}

// A TextGrid token stream: numbers, "quoted strings" ("" escapes a quote), and flags/keys (skipped by the
// caller), each with its line.
struct GridToken {
  std::string text;
  bool quoted = false;
  int line = 0;
};

std::vector<GridToken> grid_tokens(std::string_view text) {
  std::vector<GridToken> out;
  int line = 1;
  std::size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      ++i;
    } else if (c == '"') {
      GridToken t{"", true, line};
      ++i;
      while (i < text.size()) {
        if (text[i] == '"') {
          if (i + 1 < text.size() && text[i + 1] == '"') {
            t.text += '"';
            i += 2;
            continue;
          }
          ++i;
          break;
        }
        if (text[i] == '\n') ++line;
        t.text += text[i++];
      }
      out.push_back(std::move(t));
    } else if (c == '[') {  // "item [1]:", "intervals [2]:": an index, not a value
      while (i < text.size() && text[i] != ']' && text[i] != '\n') ++i;
    } else if (c == '!') {  // comment to the end of the line
      while (i < text.size() && text[i] != '\n') ++i;
    } else if (c == ' ' || c == '\t' || c == '\r' || c == '=' || c == ':' || c == '[' || c == ']') {
      ++i;
    } else {
      GridToken t{"", false, line};
      while (i < text.size() && text[i] != ' ' && text[i] != '\t' && text[i] != '\r' && text[i] != '\n' && text[i] != '=' &&
             text[i] != ':' && text[i] != '[' && text[i] != ']' && text[i] != '"')
        t.text += text[i++];
      out.push_back(std::move(t));
    }
  }
  return out;
}

// Both text forms reduce to the same sequence of values once keys (xmin, intervals, size, item ...) are
// dropped: numbers and strings in a fixed order.
std::expected<std::vector<Segment>, EmaError> read_textgrid(std::string_view text, std::string_view name, std::string_view wanted_tier) {
  std::vector<GridToken> values;
  for (GridToken& t : grid_tokens(text)) {
    double d = 0;
    if (t.quoted || parse_double(t.text, d) || t.text == "<exists>" || t.text == "<absent>") values.push_back(std::move(t));
  }
  std::size_t i = 0;
  auto line_at = [&]() { return i < values.size() ? values[i].line : (values.empty() ? 1 : values.back().line); };
  auto expect_string = [&](std::string_view what) -> std::expected<std::string, EmaError> {
    if (i >= values.size() || !values[i].quoted)
      return std::unexpected(EmaError{fail(name, line_at(), fmt::format("expected {} (a quoted string)", what))});
    return values[i++].text;
  };
  auto expect_number = [&](std::string_view what) -> std::expected<double, EmaError> {
    double d = 0;
    if (i >= values.size() || values[i].quoted || !parse_double(values[i].text, d))
      return std::unexpected(EmaError{fail(name, line_at(), fmt::format("expected {} (a number)", what))});
    ++i;
    return d;
  };
  // A tier or interval count becomes a loop bound: NaN, fractions and values past int would be undefined
  // conversions (found by fuzz/labels_fuzz.cpp), so only whole numbers up to kMaxTextGridCount are counts.
  auto expect_count = [&](std::string_view what) -> std::expected<int, EmaError> {
    const int at = line_at();
    auto d = expect_number(what);
    if (!d) return std::unexpected(d.error());
    if (!(*d >= 0 && *d <= kMaxTextGridCount && *d == std::floor(*d)))
      return std::unexpected(
          EmaError{fail(name, at, fmt::format("expected {} (a whole number 0-{}), got {}", what, kMaxTextGridCount, *d))});
    return static_cast<int>(*d);
  };
  auto file_type = expect_string("File type = \"ooTextFile\"");
  if (!file_type || *file_type != "ooTextFile") return std::unexpected(EmaError{fail(name, 1, "expected File type = \"ooTextFile\"")});
  auto object = expect_string("Object class = \"TextGrid\"");
  if (!object || *object != "TextGrid") return std::unexpected(EmaError{fail(name, 2, "expected Object class = \"TextGrid\"")});
  if (auto v = expect_number("xmin"); !v) return std::unexpected(v.error());
  if (auto v = expect_number("xmax"); !v) return std::unexpected(v.error());
  if (i < values.size() && values[i].text == "<exists>")
    ++i;
  else if (i < values.size() && values[i].text == "<absent>")
    return std::unexpected(EmaError{fail(name, line_at(), "expected tiers, the TextGrid has none")});
  auto tiers = expect_count("the tier count");
  if (!tiers) return std::unexpected(tiers.error());
  for (int t = 0; t < *tiers; ++t) {
    auto cls = expect_string("a tier class");
    if (!cls) return std::unexpected(cls.error());
    auto tier_name = expect_string("a tier name");
    if (!tier_name) return std::unexpected(tier_name.error());
    if (auto v = expect_number("tier xmin"); !v) return std::unexpected(v.error());
    if (auto v = expect_number("tier xmax"); !v) return std::unexpected(v.error());
    auto count = expect_count("an interval count");
    if (!count) return std::unexpected(count.error());
    const bool intervals = *cls == "IntervalTier";
    const bool chosen = intervals && (wanted_tier.empty() || *tier_name == wanted_tier);
    std::vector<Segment> out;
    for (int k = 0; k < *count; ++k) {
      Segment s;
      const int line = line_at();
      auto a = expect_number(intervals ? "interval xmin" : "point time");
      if (!a) return std::unexpected(a.error());
      if (intervals) {
        auto b = expect_number("interval xmax");
        if (!b) return std::unexpected(b.error());
        s.end_s = *b;
      }
      auto label = expect_string(intervals ? "interval text" : "point mark");
      if (!label) return std::unexpected(label.error());
      s.start_s = *a;
      if (!intervals) s.end_s = *a;
      s.label = *label;
      if (!chosen || s.label.find_first_not_of(" \t") == std::string::npos) continue;
      if (auto ok = check_segment(s, out, name, line); !ok) return std::unexpected(ok.error());
      out.push_back(std::move(s));
    }
    if (chosen) return out;
  }
  return std::unexpected(EmaError{
      fail(name, line_at(),
           wanted_tier.empty() ? std::string("expected an IntervalTier") : fmt::format("no IntervalTier named \"{}\"", wanted_tier))});
}

std::expected<std::vector<Segment>, EmaError> read_tags(std::string_view text, std::string_view name,
                                                        const std::vector<std::string>& pair_names) {
  std::vector<std::pair<double, std::string>> tags;
  int line_no = 0;
  for (std::string_view line : lines_of(text)) {
    ++line_no;
    const auto f = split_ws(line, 0);
    if (f.empty()) continue;
    double t = 0;
    if (f.size() < 3 || !parse_double(f[0], t)) return std::unexpected(EmaError{fail(name, line_no, "expected \"time<TAB>wav<TAB>TagN\"")});
    tags.emplace_back(t, std::string(f[2]));
  }
  if (tags.empty() || tags.size() % 2 != 0)
    return std::unexpected(EmaError{fail(name, line_no, fmt::format("expected pairs of tags, got {}", tags.size()))});
  std::vector<Segment> out;
  for (std::size_t k = 0; k + 1 < tags.size(); k += 2) {
    Segment s;
    s.start_s = tags[k].first;
    s.end_s = tags[k + 1].first;
    s.label = k / 2 < pair_names.size() ? pair_names[k / 2] : tags[k].second + "-" + tags[k + 1].second;
    if (auto ok = check_segment(s, out, name, static_cast<int>(k + 2)); !ok) return std::unexpected(ok.error());
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace

std::expected<LabelFormat, std::string> parse_label_format(std::string_view name) {
  if (name == "mocha-lab") return LabelFormat::mocha_lab;
  if (name == "xlabel" || name == "esps") return LabelFormat::xlabel;
  if (name == "htk") return LabelFormat::htk;
  if (name == "textgrid") return LabelFormat::textgrid;
  if (name == "carstens-tags") return LabelFormat::carstens_tags;
  return std::unexpected("label format '" + std::string(name) + "' is not one of mocha-lab, xlabel, htk, textgrid, carstens-tags");
}

std::expected<std::vector<Segment>, EmaError> read_labels(std::string_view text, std::string_view name, LabelFormat format,
                                                          std::string_view tier, const std::vector<std::string>& pair_names) {
  switch (format) {
    case LabelFormat::mocha_lab: return read_start_end(text, name, 1.0);
    case LabelFormat::htk: return read_start_end(text, name, kHtkUnits_per_s);
    case LabelFormat::xlabel: return read_xlabel(text, name);
    case LabelFormat::textgrid: return read_textgrid(text, name, tier);
    case LabelFormat::carstens_tags: return read_tags(text, name, pair_names);
  }
  return std::unexpected(EmaError{"ema: unknown label format"});
}

}  // namespace fayin::ema
