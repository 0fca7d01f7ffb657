#pragma once
// RFC 4648 base64 with padding, for bytes that ride in text: attempt audio in a child's export
// (records_routes.cpp), contact sheets as data: URIs in the printable report (report_html.cpp).
#include <string>
#include <string_view>

namespace fayin::api {

// 4 characters for every 3 bytes or part of them ('=' pads the last group).
std::string base64(std::string_view bytes);

}  // namespace fayin::api
