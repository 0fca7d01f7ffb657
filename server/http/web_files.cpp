#include "http/web_files.hpp"

#include <openssl/evp.h>
#include <openssl/sha.h>

#include <array>
#include <deque>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <regex>
#include <vector>

namespace fayin::http {
namespace fs = std::filesystem;
namespace {

constexpr std::string_view kNodeModules = "/node_modules/";

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<std::string> matches(const std::string& text, const std::regex& pattern) {
  std::vector<std::string> out;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), pattern); it != std::sregex_iterator(); ++it) out.push_back((*it)[1].str());
  return out;
}

// The module's static and side-effect imports ("from './x.js'", "import '../y.js'") that are relative paths.
std::vector<std::string> relative_imports(const std::string& text) {
  static const std::regex pattern(R"((?:from|import)\s*['"](\.\.?/[^'"]+)['"])");
  return matches(text, pattern);
}

// Every specifier quoted in a module of web/js (the map's prefixes are looked for among them).
std::vector<std::string> client_specifiers(const fs::path& js_dir) {
  static const std::regex pattern(R"((?:from|import)\s*'([^'./][^']*)')");
  std::vector<std::string> out;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(js_dir, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (!it->is_regular_file() || it->path().extension() != ".js") continue;
    for (auto& specifier : matches(read_text(it->path()), pattern)) out.push_back(std::move(specifier));
  }
  return out;
}

bool is_module(std::string_view path) { return path.ends_with(".js") || path.ends_with(".mjs"); }

// Adds path and, for a module, what it imports relatively, while the files are in web_root's node_modules.
void add_closure(const fs::path& web_root, std::string path, std::set<std::string>& out) {
  std::deque<std::string> queue{std::move(path)};
  while (!queue.empty()) {
    const std::string next = std::move(queue.front());
    queue.pop_front();
    if (!next.starts_with(kNodeModules) || out.contains(next)) continue;
    const fs::path file = web_root / fs::path(next.substr(1));
    if (!fs::is_regular_file(file)) continue;
    out.insert(next);
    if (!is_module(next)) continue;
    const fs::path dir = fs::path(next).parent_path();
    for (const auto& specifier : relative_imports(read_text(file))) queue.push_back((dir / specifier).lexically_normal().generic_string());
  }
}

bool has_extension_under(std::string_view path, std::string_view dir, std::string_view extension) {
  return path.starts_with(dir) && path.ends_with(extension) && path.size() > dir.size() + extension.size();
}

}  // namespace

bool WebFiles::serves(std::string_view path) const {
  if (path == "/") return true;
  if (path.starts_with(kNodeModules)) return node_modules.contains(std::string(path));
  if (has_extension_under(path, "/js/", ".js") || has_extension_under(path, "/css/", ".css")) return true;
  return has_extension_under(path, "/", ".html") && path.find('/', 1) == std::string_view::npos;
}

std::string csp_sha256(std::string_view text) {
  std::array<unsigned char, SHA256_DIGEST_LENGTH> digest{};
  SHA256(reinterpret_cast<const unsigned char*>(text.data()), text.size(), digest.data());
  std::array<unsigned char, 4 * ((SHA256_DIGEST_LENGTH + 2) / 3) + 1> encoded{};
  const int length = EVP_EncodeBlock(encoded.data(), digest.data(), static_cast<int>(digest.size()));
  return "'sha256-" + std::string(reinterpret_cast<const char*>(encoded.data()), static_cast<std::size_t>(length)) + "'";
}

WebFiles read_web_files(const fs::path& web_root) {
  WebFiles files;
  const std::string head = read_text(web_root / "js" / "page_head.js");
  static const std::regex map_literal(R"(const kImportMap = '([^'\\]*)';)");
  std::smatch found;
  if (!std::regex_search(head, found, map_literal)) return files;
  const std::string map_text = found[1].str();
  files.import_map_hash = csp_sha256(map_text);

  const auto map = nlohmann::json::parse(map_text, nullptr, false);
  if (!map.is_object() || !map.contains("imports") || !map["imports"].is_object()) return files;
  std::vector<std::string> specifiers;
  for (const auto& [name, target] : map["imports"].items()) {
    if (!target.is_string()) continue;
    const std::string to = target.get<std::string>();
    if (!name.ends_with('/')) {
      add_closure(web_root, to, files.node_modules);
      continue;
    }
    if (specifiers.empty()) specifiers = client_specifiers(web_root / "js");
    for (const auto& specifier : specifiers)
      if (specifier.starts_with(name)) add_closure(web_root, to + specifier.substr(name.size()), files.node_modules);
  }
  // The other node_modules files page_head.js names: uPlot's stylesheet.
  static const std::regex quoted(R"('(/node_modules/[^']+)')");
  for (auto& path : matches(head, quoted)) add_closure(web_root, std::move(path), files.node_modules);
  return files;
}

}  // namespace fayin::http
