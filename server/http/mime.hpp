#pragma once
// The Content-Type of a web asset, from its file name's extension.
#include <string_view>

namespace fayin::http {

// "index.html" -> "text/html; charset=utf-8"; an extension not in the table -> "application/octet-stream".
std::string_view mime_type(std::string_view file_name);

}  // namespace fayin::http
