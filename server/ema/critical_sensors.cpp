#include "ema/critical_sensors.hpp"

#include <cctype>
#include <vector>

#include "embedded.hpp"
#include "synth/speaker_table.hpp"

namespace fayin::ema {

std::expected<CriticalTable, std::string> parse_critical_table(std::string_view tsv, std::string_view file_name) {
  CriticalTable table;
  auto header = [](const std::vector<std::string_view>& fields, const std::string& where) -> std::expected<void, std::string> {
    if (fields != std::vector<std::string_view>{"phone", "ipa", "place", "critical"})
      return std::unexpected(where + "header must be: phone ipa place critical");
    return {};
  };
  auto row = [&](const std::vector<std::string_view>& fields, const std::string& where) -> std::expected<void, std::string> {
    if (fields.size() != 4) return std::unexpected(where + "expected 4 fields, found " + std::to_string(fields.size()));
    auto dominance = synth::parse_critical(fields[3], kImportedNonCriticalDominance);
    if (!dominance) return std::unexpected(where + dominance.error());
    if (!table.emplace(std::string(fields[0]), *dominance).second)
      return std::unexpected(where + "phone '" + std::string(fields[0]) + "' appears twice");
    return {};
  };
  if (auto ok = synth::for_each_table_line(tsv, file_name, header, row); !ok) return std::unexpected(ok.error());
  return table;
}

const CriticalTable* critical_table(std::string_view phone_set) {
  static const std::map<std::string, CriticalTable, std::less<>> tables = [] {
    std::map<std::string, CriticalTable, std::less<>> out;
    for (const EmbeddedFile& f : phone_set_files()) {
      auto table = parse_critical_table(f.bytes, f.name);
      if (table) out.emplace(std::string(f.name.substr(0, f.name.rfind('.'))), std::move(*table));
    }
    return out;
  }();
  const auto it = tables.find(phone_set);
  return it == tables.end() ? nullptr : &it->second;
}

std::optional<synth::PerSensor> critical_dominance(const CriticalTable& table, std::string_view label) {
  auto it = table.find(label);
  if (it == table.end() && !label.empty() && std::isdigit(static_cast<unsigned char>(label.back())))
    it = table.find(label.substr(0, label.size() - 1));
  if (it == table.end()) return std::nullopt;
  return it->second;
}

}  // namespace fayin::ema
