// JSON parsing with this project's errors: every reader of a user's JSON file parses through ParseJsonText, so
// no nlohmann exception text ("[json.exception.out_of_range.406] number overflow") reaches the user bare.
//
// Usage:
//   const nlohmann::json doc = gesture::ParseJsonText(text, "take1.json", "timings.json");
//   // invalid JSON -> Error "timings.json": "take1.json:3: invalid JSON: ..." (file, line and column)
#pragma once

#include <nlohmann/json.hpp>

#include <string>

#include "core/error.h"

namespace gesture {

// Parses `text`; syntax errors, numbers outside the range of a double (1e999) and a key that appears twice in one
// object become Error `id` with the file, the line and column and what was wrong. `file` names the source in
// errors. Duplicate keys are refused rather than resolved (nlohmann keeps the last one): a file that says two
// things about one field is a mistake its author wants to hear about.
nlohmann::json ParseJsonText(const std::string& text, const std::string& file, const std::string& id);

// One line of a JSON Lines file (a batch manifest, a sentence-embedding file): ParseJsonText on `line_text`, with
// errors placed at `line_number` of `file` (the column is the column within that line).
nlohmann::json ParseJsonLine(const std::string& line_text, const std::string& file, int line_number,
                             const std::string& id);

// Field path helpers for messages: JsonField("words", 3) = "words[3]", JsonField("a", "b") = "a.b".
std::string JsonField(const std::string& path, size_t index);
std::string JsonField(const std::string& path, const std::string& key);

// A JSON value as an int in [min, max]: Error `id` naming the field when it is not an integer or out of range
// (a number above 2^31 is refused, not wrapped).
int JsonInt(const nlohmann::json& value, int min, int max, const std::string& id, const Location& where);

// A JSON value as a finite double in [min, max]; Error `id` naming the field otherwise.
double JsonNumber(const nlohmann::json& value, double min, double max, const std::string& id, const Location& where);

}  // namespace gesture
