#include "core/json_reader.h"

#include <cmath>
#include <cstdint>

#include "core/json_util.h"

namespace gesture {

using nlohmann::json;

void JsonReader::Fail(const std::string& field, const std::string& message) const {
  throw Error(id_, message, Where(field));
}

const json& JsonReader::Get(const json& object, const std::string& key, const std::string& path) const {
  if (!object.is_object()) Fail(path, "expected an object, got " + std::string(object.type_name()));
  const auto it = object.find(key);
  if (it == object.end()) Fail(JsonField(path, key), "required field is missing");
  return *it;
}

const json* JsonReader::Find(const json& object, const std::string& key) const {
  if (!object.is_object()) return nullptr;
  const auto it = object.find(key);
  return it == object.end() || it->is_null() ? nullptr : &*it;
}

double JsonReader::Number(const json& object, const std::string& key, const std::string& path) const {
  const json& v = Get(object, key, path);
  if (!v.is_number()) Fail(JsonField(path, key), "expected a number, got " + std::string(v.type_name()));
  const double d = v.get<double>();
  if (!std::isfinite(d)) Fail(JsonField(path, key), "expected a finite number");
  return d;
}

std::optional<double> JsonReader::OptionalNumber(const json& object, const std::string& key,
                                                 const std::string& path) const {
  if (Find(object, key) == nullptr) return std::nullopt;
  return Number(object, key, path);
}

int JsonReader::Integer(const json& object, const std::string& key, const std::string& path) const {
  const json& v = Get(object, key, path);
  if (!v.is_number_integer()) Fail(JsonField(path, key), "expected an integer, got " + std::string(v.type_name()));
  return JsonInt(v, INT32_MIN, INT32_MAX, id_, Where(JsonField(path, key)));
}

std::string JsonReader::String(const json& object, const std::string& key, const std::string& path) const {
  const json& v = Get(object, key, path);
  if (!v.is_string()) Fail(JsonField(path, key), "expected a string, got " + std::string(v.type_name()));
  return v.get<std::string>();
}

std::string JsonReader::OptionalString(const json& object, const std::string& key, const std::string& path) const {
  if (Find(object, key) == nullptr) return "";
  return String(object, key, path);
}

bool JsonReader::Bool(const json& object, const std::string& key, const std::string& path) const {
  const json& v = Get(object, key, path);
  if (!v.is_boolean()) Fail(JsonField(path, key), "expected true or false, got " + std::string(v.type_name()));
  return v.get<bool>();
}

const json& JsonReader::Object(const json& object, const std::string& key, const std::string& path) const {
  const json& v = Get(object, key, path);
  if (!v.is_object()) Fail(JsonField(path, key), "expected an object, got " + std::string(v.type_name()));
  return v;
}

const json& JsonReader::Array(const json& object, const std::string& key, const std::string& path) const {
  const json& v = Get(object, key, path);
  if (!v.is_array()) Fail(JsonField(path, key), "expected an array, got " + std::string(v.type_name()));
  return v;
}

}  // namespace gesture
