#pragma once
// FAYIN_TO_JSON(Type, field...) defines to_json(json&, const Type&), writing each named field under its own name,
// so that json(value) of a record an answer shows as it is needs no list of keys to keep in step with the struct.
// It is nlohmann's NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE without the from_json no answer needs (and which fields such
// as an enum could not give): 3.12 has it as NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_ONLY_SERIALIZE, Debian's 3.11.2
// does not. Use it in the type's namespace (where json(value) looks) and in one file per type: two definitions of
// one type's to_json would break the one-definition rule.
#include <nlohmann/json.hpp>

#define FAYIN_TO_JSON(Type, ...)                                                      \
  inline void to_json(nlohmann::json& nlohmann_json_j, const Type& nlohmann_json_t) { \
    NLOHMANN_JSON_EXPAND(NLOHMANN_JSON_PASTE(NLOHMANN_JSON_TO, __VA_ARGS__))          \
  }
