#include "synth/speaker_table.hpp"

#include <charconv>
#include <cmath>
#include <vector>

namespace fayin::synth {
namespace {

constexpr int kValueColumns = kSensorCount * kAxisCount;
constexpr int kFieldCount = 2 + kValueColumns + 1;  // phoneme, ipa, values, critical

}  // namespace

std::expected<PerSensor, std::string> parse_critical(std::string_view field, double non_critical) {
  PerSensor dominance = PerSensor::Constant(non_critical);
  if (field == "-") return dominance;
  for (std::string_view name : split_table_fields(field, ',')) {
    if (name == "lip_corners") {
      dominance(static_cast<int>(Sensor::right_lip_corner)) = 1.0;
      dominance(static_cast<int>(Sensor::left_lip_corner)) = 1.0;
      continue;
    }
    const auto sensor = find_sensor(name);
    if (!sensor) return std::unexpected("critical sensor '" + std::string(name) + "' is unknown");
    dominance(static_cast<int>(*sensor)) = 1.0;
  }
  return dominance;
}

namespace {

std::expected<void, std::string> check_header(const std::vector<std::string_view>& fields) {
  if (fields.size() != kFieldCount || fields[0] != "phoneme" || fields.back() != "critical")
    return std::unexpected("header must be: phoneme ipa <sensor>.<axis> x 21 critical");
  for (int s = 0; s < kSensorCount; ++s) {
    for (int a = 0; a < kAxisCount; ++a) {
      const std::string expected = std::string(articulatory_sensors()[s].role) + "." + std::string(kAxisNames[a]);
      if (fields[2 + s * kAxisCount + a] != expected)
        return std::unexpected("header column " + std::to_string(3 + s * kAxisCount + a) + " must be " + expected);
    }
  }
  return {};
}

}  // namespace

std::vector<std::string_view> split_table_fields(std::string_view line, char sep) {
  std::vector<std::string_view> out;
  std::size_t begin = 0;
  while (true) {
    const std::size_t end = line.find(sep, begin);
    out.push_back(line.substr(begin, end - begin));
    if (end == std::string_view::npos) return out;
    begin = end + 1;
  }
}

std::expected<double, std::string> parse_table_number(std::string_view field) {
  double value = 0;
  const auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (ec != std::errc() || ptr != field.data() + field.size() || !std::isfinite(value))
    return std::unexpected("'" + std::string(field) + "' is not a number");
  return value;
}

std::expected<Speaker, std::string> parse_speaker_table(std::string_view tsv, std::string_view file_name) {
  Speaker speaker;
  bool rest_seen = false;
  auto header = [](const std::vector<std::string_view>& fields, const std::string& where) -> std::expected<void, std::string> {
    if (auto ok = check_header(fields); !ok) return std::unexpected(where + ok.error());
    return {};
  };
  auto row = [&](const std::vector<std::string_view>& fields, const std::string& where) -> std::expected<void, std::string> {
    if (fields.size() != kFieldCount)
      return std::unexpected(where + "expected " + std::to_string(kFieldCount) + " fields, found " + std::to_string(fields.size()));
    Pose values;
    for (int i = 0; i < kValueColumns; ++i) {
      auto v = parse_table_number(fields[2 + i]);
      if (!v) return std::unexpected(where + v.error());
      values(i / kAxisCount, i % kAxisCount) = *v;
    }
    if (fields[0] == "rest") {
      speaker.rest_mm = values;
      rest_seen = true;
      return {};
    }
    auto dominance = parse_critical(fields.back());
    if (!dominance) return std::unexpected(where + dominance.error());
    PhonemeTarget target;
    target.displacement_mm = values;
    target.dominance = *dominance;
    if (!speaker.targets.emplace(std::string(fields[0]), target).second)
      return std::unexpected(where + "phoneme '" + std::string(fields[0]) + "' appears twice");
    return {};
  };
  if (auto ok = for_each_table_line(tsv, file_name, header, row); !ok) return std::unexpected(ok.error());
  if (!rest_seen) return std::unexpected(std::string(file_name) + ": no rest row");
  return speaker;
}

}  // namespace fayin::synth
