#pragma once
// What of web/ the server shows the world, read once at start from the folder itself: the pages (*.html at the
// top), the client's own modules and stylesheets (js/, css/), and of node_modules only the files the pages load
// (the import map's targets, the addons the modules import through it, what those import in turn, and the
// stylesheets js/page_head.js names). Also the sha256 of the import map, the one inline script, by which the
// pages' Content-Security-Policy allows it. No Beast.
#include <filesystem>
#include <set>
#include <string>
#include <string_view>

namespace fayin::http {

struct WebFiles {
  // Request paths under /node_modules/ that may be served ("/node_modules/three/build/three.module.js").
  std::set<std::string> node_modules;
  // "'sha256-…'" of js/page_head.js's kImportMap text; empty when the page head or its map is missing.
  std::string import_map_hash;

  // True when a GET of the decoded request path may be answered from the folder: "/" and "/NAME.html",
  // "/js/….js", "/css/….css", or one of node_modules. Not README.md, package.json or package-lock.json.
  bool serves(std::string_view path) const;
};

// Reads web_root (canonical): js/page_head.js's import map and stylesheets, web/js's imports of mapped prefixes,
// and the relative imports of every node_modules module reached, transitively.
WebFiles read_web_files(const std::filesystem::path& web_root);

// "'sha256-BASE64'", the CSP source expression of text's SHA-256.
std::string csp_sha256(std::string_view text);

}  // namespace fayin::http
