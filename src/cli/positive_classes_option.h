// The --positive-classes flag shared by `gesture train` and `gesture eval`: one help text, and the value is
// checked by train::ParsePositiveClasses itself, so the accepted names live in one place (src/train/beat2.cc)
// and a wrong one ends the program like a bad number does:
//   error: [gesture.beat2.positive_classes] --positive-classes: unknown positive classes 'x': expected ...
#pragma once

#include <CLI/CLI.hpp>

#include <string>

#include "train/beat2.h"

namespace gesture::cli {

// `usage` ends the help text, e.g. "recorded in train_report.json".
inline CLI::Option* AddPositiveClassesOption(CLI::App& command, std::string& target, const std::string& usage) {
  return command
      .add_option_function<std::string>(
          "--positive-classes",
          [&target](const std::string& name) {
            train::ParsePositiveClasses(name);  // throws Error "beat2.positive_classes"
            target = name;
          },
          "which sem classes label a word: iconic+metaphoric (default: the paper's score > 0.5 rule) or iconic "
          "(docs/beat2-reader.md); " + usage)
      ->type_name("TEXT:{iconic+metaphoric,iconic}")
      ->default_str(target);
}

}  // namespace gesture::cli
