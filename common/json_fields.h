#pragma once
// Typed access to the fields of untrusted JSON. nlohmann's json::value() throws when a field
// holds another type than asked for, so the readers of files people bring use these instead:
// the one header that names nlohmann/json (the rest keep it inside their .cc files).

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "common/result.h"

namespace odori {

/// Whether `object` is an object whose field `key` is exactly this string.
inline bool FieldIs(const nlohmann::json& object, const char* key, std::string_view value) {
  if (!object.is_object()) return false;
  auto it = object.find(key);
  return it != object.end() && it->is_string() && it->get_ref<const std::string&>() == value;
}

/// Whether `object` is an object whose field `key` is this integer.
inline bool FieldIs(const nlohmann::json& object, const char* key, std::int64_t value) {
  if (!object.is_object()) return false;
  auto it = object.find(key);
  return it != object.end() && it->is_number_integer() && it->get<std::int64_t>() == value;
}

/// An optional field: `fallback` when the object lacks it, its value when it has the type, and
/// an Error "<where>.<key>: must be ..." when it holds anything else.
inline Result<std::string> OptionalString(const nlohmann::json& object, const char* key,
                                          std::string fallback, const std::string& where) {
  auto it = object.find(key);
  if (it == object.end()) return fallback;
  if (!it->is_string()) return Fail(where + "." + key, "must be a string");
  return it->get<std::string>();
}
inline Result<std::int64_t> OptionalInteger(const nlohmann::json& object, const char* key,
                                            std::int64_t fallback, const std::string& where) {
  auto it = object.find(key);
  if (it == object.end()) return fallback;
  if (!it->is_number_integer()) return Fail(where + "." + key, "must be an integer");
  return it->get<std::int64_t>();
}
inline Result<double> OptionalNumber(const nlohmann::json& object, const char* key,
                                     double fallback, const std::string& where) {
  auto it = object.find(key);
  if (it == object.end()) return fallback;
  if (!it->is_number()) return Fail(where + "." + key, "must be a number");
  return it->get<double>();
}

}  // namespace odori
