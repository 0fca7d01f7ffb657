#pragma once
// The request parser as every HTTP session sets it up (http_session.cpp), in a header of its own so that the
// fuzz harness (fuzz/http_request_fuzz.cpp) parses requests exactly as a connection does.
#include <boost/beast/http/field.hpp>
#include <boost/beast/http/parser.hpp>
#include <boost/beast/http/string_body.hpp>
#include <cstdint>

#include "http/server.hpp"

namespace fayin::http {

using RequestParser = boost::beast::http::request_parser<boost::beast::http::string_body>;

// A fresh parser's limits: over limits.header_bytes the parser fails with header_limit (431), over
// limits.body_bytes (or a Content-Length above it) with body_limit (413).
inline void configure_request_parser(RequestParser& parser, const Limits& limits) {
  parser.header_limit(static_cast<std::uint32_t>(limits.header_bytes));
  parser.body_limit(static_cast<std::uint64_t>(limits.body_bytes));
}

// A request whose header says Transfer-Encoding is answered 411 once its header is parsed, and its body is never
// parsed: Beast 1.74 asserts when a chunked body's last chunk arrives split across reads (DESIGN.md §6), and the
// API never needs one.
inline bool refuses_transfer_encoding(const RequestParser& parser) {
  return parser.get().count(boost::beast::http::field::transfer_encoding) > 0;
}

}  // namespace fayin::http
