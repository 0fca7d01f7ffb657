#include "mesh/json_parse.hpp"

#include <new>

namespace fayin::mesh {
namespace {

struct TooDeep {};

}  // namespace

std::expected<nlohmann::json, std::string> parse_json_bounded(std::string_view text, std::size_t max_depth) {
  // The callback sees each value's depth as the (iterative) parser reaches it; throwing stops the parse
  // before anything deeper is built.
  const nlohmann::json::parser_callback_t bound = [max_depth](int depth, nlohmann::json::parse_event_t, nlohmann::json&) {
    if (static_cast<std::size_t>(depth) > max_depth) throw TooDeep{};
    return true;
  };
  try {
    return nlohmann::json::parse(text, bound);
  } catch (const TooDeep&) {
    return std::unexpected("nested deeper than " + std::to_string(max_depth) + " levels");
  } catch (const nlohmann::json::exception& e) { return std::unexpected(std::string(e.what())); } catch (const std::bad_alloc&) {
    return std::unexpected(std::string("out of memory"));
  }
}

}  // namespace fayin::mesh
