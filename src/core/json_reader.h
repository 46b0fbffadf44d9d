// Typed field access on parsed JSON that names the file and the field in every error, so each reader of a
// project file says where a value is wrong the same way.
//
//   const gesture::JsonReader r("renders/wave/timing.json", "report.input");
//   double onset = r.Number(doc["gestures"][2], "word_onset_ms", "gestures[2]");
//   // missing -> Error "report.input": "renders/wave/timing.json: gestures[2].word_onset_ms: required field is
//   missing"
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <string>

#include "core/error.h"

namespace gesture {

class JsonReader {
 public:
  // `file` names the source in errors; every error has id `id`.
  JsonReader(std::string file, std::string id) : file_(std::move(file)), id_(std::move(id)) {}

  // `path` is the field path of `object` ("" for the document, "gestures[2]"); errors name path.key.
  const nlohmann::json& Get(const nlohmann::json& object, const std::string& key, const std::string& path) const;
  // nullptr when `object` is not an object, or the key is absent or null.
  const nlohmann::json* Find(const nlohmann::json& object, const std::string& key) const;
  double Number(const nlohmann::json& object, const std::string& key, const std::string& path) const;  // finite
  std::optional<double> OptionalNumber(const nlohmann::json& object, const std::string& key,
                                       const std::string& path) const;  // absent or null: nullopt
  int Integer(const nlohmann::json& object, const std::string& key, const std::string& path) const;
  std::string String(const nlohmann::json& object, const std::string& key, const std::string& path) const;
  std::string OptionalString(const nlohmann::json& object, const std::string& key,
                             const std::string& path) const;  // absent or null: ""
  bool Bool(const nlohmann::json& object, const std::string& key, const std::string& path) const;
  const nlohmann::json& Object(const nlohmann::json& object, const std::string& key, const std::string& path) const;
  const nlohmann::json& Array(const nlohmann::json& object, const std::string& key, const std::string& path) const;

  [[noreturn]] void Fail(const std::string& field, const std::string& message) const;
  Location Where(const std::string& field) const { return {.file = file_, .field = field}; }
  const std::string& file() const { return file_; }
  const std::string& id() const { return id_; }

 private:
  std::string file_;
  std::string id_;
};

}  // namespace gesture
