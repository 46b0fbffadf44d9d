// The one place where a module's params field becomes the command-line flag that sets it. Modules throw Errors
// that name their own field (RenderJob::output_dir: "output_dir"); the CLI prints every Error through FlagWording,
// so the user reads the flag they typed:
//   [gesture.render.params] output_dir: no output folder given    (pipeline::RenderPrepared, e.g. in a test)
//   [gesture.render.params] --output: no output folder given      (gesture render)
// Only the (id, field) pairs of the table are rewritten: a field read from a file (a manifest's "text") keeps its
// name.
#pragma once

#include <string>
#include <string_view>

#include "core/error.h"

namespace gesture::cli {

struct FieldFlag {
  std::string_view id;     // the Error's id, e.g. "render.params"
  std::string_view field;  // the params field it names, e.g. "output_dir"
  std::string_view flag;   // the flag that sets the field, e.g. "--output"
};

// The flag of (id, field), or "" when the table has none.
std::string_view FlagOfField(std::string_view id, std::string_view field);

// `error` with its field replaced by the flag that sets it; `error` itself when the table has no such pair.
Error InFlagWording(const Error& error);

// What the CLI prints for `error`: InFlagWording(error).what().
std::string FlagWording(const Error& error);

}  // namespace gesture::cli
