#pragma once
// What the routes that read JSON bodies and path ids share (the records route files, perception_routes.cpp): the
// 422 of a bad field, the answer to a store's error, a body read whole, the reading of an object's fields one by
// one with the first problem kept, the 404 of an id that names nothing the caller may reach, and the path's {id}.
// No Beast.
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdint>
#include <expected>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "api/route_helpers.hpp"
#include "http/api.hpp"
#include "http/json_body.hpp"

namespace fayin::api {

// A body that parsed but does not fit: 422 with the field and the problem ("items[2].a: a string is required").
inline http::ApiResponse invalid(std::string_view detail) { return http::error_response(422, "invalid_request", detail); }

// The same answer for an id that does not exist and for one the caller may not reach.
inline http::ApiResponse no_such(std::string_view what, std::int64_t id) {
  return http::error_response(404, "not_found", fmt::format("{} {}: no such id", what, id));
}

// The answer to a store's error by its kind (records::RecordsError, perception::PerceptionError: bad_input,
// not_found, conflict, failure): 422 with the store's message, 404, 409, else 500 store_failed.
template <typename Error>
http::ApiResponse error_answer(const Error& e) {
  using Kind = typename Error::Kind;
  switch (e.kind) {
    case Kind::bad_input: return invalid(e.message);
    case Kind::not_found: return http::error_response(404, "not_found", e.message);
    case Kind::conflict: return http::error_response(409, "conflict", e.message);
    case Kind::failure: break;
  }
  return http::error_response(500, "store_failed", e.message);
}

// The request's JSON body as read (json -> std::expected<T, ApiResponse>) makes it, or the answer that refuses it
// (http/json_body.hpp's 400 or 415, or read's 422).
template <typename Read>
auto read_body(const http::ApiRequest& req, Read&& read) -> decltype(read(std::declval<const nlohmann::json&>())) {
  auto body = http::parse_json_body(req);
  if (!body) return std::unexpected(std::move(body.error()));
  return read(*body);
}

// A not_found of a store (an error type with Kind::not_found) as the same 404 an unreachable id gets; other
// failures as to_http maps them.
template <typename Error, typename ToHttp>
http::ApiResponse not_found_as(const Error& e, std::string_view what, std::int64_t id, ToHttp&& to_http) {
  return e.kind == Error::Kind::not_found ? no_such(what, id) : to_http(e);
}

// The path's {key} as an id; 404 for anything else (such a path names nothing).
inline std::expected<std::int64_t, http::ApiResponse> path_id(const http::ApiRequest& req, const char* key, std::string_view what) {
  std::int64_t id = 0;
  const std::string& text = req.params.at(key);
  if (!parse_integer(text, id) || id < 1)
    return std::unexpected(http::error_response(404, "not_found", fmt::format("{} '{}': no such id", what, text.substr(0, 32))));
  return id;
}

// The fields of one JSON object, read one by one. The first problem is kept and names its field
// ("consent.date: a string is required"), so a reader takes every field and then checks ok() once; the
// optionals of required fields are set whenever ok().
class JsonFields {
 public:
  JsonFields(const nlohmann::json& object, std::string prefix, std::initializer_list<std::string_view> known)
      : object_(object), prefix_(std::move(prefix)) {
    if (!object.is_object()) {
      fail("", "a JSON object is required");
      return;
    }
    for (const auto& [key, value] : object.items())
      if (std::find(known.begin(), known.end(), key) == known.end()) {
        fail("", fmt::format("unknown field '{}'", key.substr(0, 64)));
        return;
      }
  }

  bool has(std::string_view key) const { return ok() && object_.contains(key); }
  bool ok() const { return !error_; }
  http::ApiResponse error() const { return invalid(error_.value_or("")); }

  std::nullopt_t failed(std::string_view key, std::string_view what) {
    fail(key, what);
    return std::nullopt;
  }

  void fail(std::string_view key, std::string_view what) {
    if (error_) return;
    std::string name = prefix_;
    if (!key.empty()) name += name.empty() ? std::string(key) : "." + std::string(key);
    error_ = fmt::format("{}: {}", name.empty() ? "body" : name, what);
  }

  std::optional<std::string> text(std::string_view key, bool required = true) {
    const nlohmann::json* v = find(key, required, "a string is required");
    if (!v) return std::nullopt;
    if (!v->is_string()) return failed(key, "a string is required");
    return v->get<std::string>();
  }

  std::optional<std::int64_t> integer(std::string_view key, std::int64_t min, std::int64_t max, bool required = true) {
    const nlohmann::json* v = find(key, required, "an integer is required");
    if (!v) return std::nullopt;
    if (!v->is_number_integer()) return failed(key, "an integer is required");
    const bool too_big = v->is_number_unsigned() && v->get<std::uint64_t>() > static_cast<std::uint64_t>(max);
    if (too_big || v->get<std::int64_t>() < min || v->get<std::int64_t>() > max)
      return failed(key, fmt::format("{} is not {}-{}", v->dump(), min, max));
    return v->get<std::int64_t>();
  }

  std::optional<double> number(std::string_view key, double min, double max, bool required = true) {
    const nlohmann::json* v = find(key, required, "a number is required");
    if (!v) return std::nullopt;
    if (!v->is_number()) return failed(key, "a number is required");
    const double x = v->get<double>();
    if (!(x >= min && x <= max)) return failed(key, fmt::format("{} is not {}-{}", v->dump(), min, max));
    return x;
  }

  // Names, each one of parse's (std::optional<T>(std::string_view)) and at most once; allowed lists them.
  template <typename T, typename Parse>
  std::optional<std::vector<T>> names(std::string_view key, Parse&& parse, std::string_view allowed) {
    const nlohmann::json* v = find(key, true, fmt::format("an array of {} is required", allowed));
    if (!v) return std::nullopt;
    if (!v->is_array() || v->empty()) return failed(key, fmt::format("a non-empty array of {} is required", allowed));
    std::vector<T> out;
    for (std::size_t i = 0; i < v->size(); ++i) {
      const nlohmann::json& name = (*v)[i];
      const std::string at = fmt::format("{}[{}]", key, i);
      if (!name.is_string()) return failed(at, fmt::format("one of {} is required", allowed));
      const std::optional<T> parsed = parse(name.get_ref<const std::string&>());
      if (!parsed.has_value()) return failed(at, fmt::format("one of {} is required", allowed));
      const T value = parsed.value_or(T{});
      if (std::find(out.begin(), out.end(), value) != out.end()) return failed(at, fmt::format("{} is given twice", name.dump()));
      out.push_back(value);
    }
    return out;
  }

  // Positive integer ids, each at most once.
  std::optional<std::vector<std::int64_t>> ids(std::string_view key, bool required = true) {
    const nlohmann::json* v = find(key, required, "an array of user ids is required");
    if (!v) return std::nullopt;
    if (!v->is_array()) return failed(key, "an array of user ids is required");
    std::vector<std::int64_t> out;
    for (std::size_t i = 0; i < v->size(); ++i) {
      const nlohmann::json& id = (*v)[i];
      const bool fits =
          id.is_number_integer() && !(id.is_number_unsigned() && id.get<std::uint64_t>() > std::numeric_limits<std::int64_t>::max());
      if (!fits || id.get<std::int64_t>() < 1) return failed(fmt::format("{}[{}]", key, i), "a user id (an integer >= 1) is required");
      if (std::find(out.begin(), out.end(), id.get<std::int64_t>()) != out.end())
        return failed(fmt::format("{}[{}]", key, i), fmt::format("{} is given twice", id.get<std::int64_t>()));
      out.push_back(id.get<std::int64_t>());
    }
    return out;
  }

  const nlohmann::json* object(std::string_view key) {
    const nlohmann::json* v = find(key, true, "an object is required");
    if (!v || v->is_object()) return v;
    fail(key, "an object is required");
    return nullptr;
  }

  const nlohmann::json* array(std::string_view key) {
    const nlohmann::json* v = find(key, true, "an array is required");
    if (!v || v->is_array()) return v;
    fail(key, "an array is required");
    return nullptr;
  }

 private:
  const nlohmann::json* find(std::string_view key, bool required, std::string_view missing) {
    if (!ok()) return nullptr;
    const auto it = object_.find(key);
    if (it != object_.end()) return &*it;
    if (required) fail(key, missing);
    return nullptr;
  }

  const nlohmann::json& object_;
  std::string prefix_;
  std::optional<std::string> error_;
};

}  // namespace fayin::api
