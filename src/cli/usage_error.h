// Usage errors: the one translation of CLI11's parse errors into the project's format, and the checks of flag
// values that CLI11 would otherwise word itself. Every subcommand's command line goes through main()'s one
// app.parse, so UsageErrorOf is the only place a CLI11 exception becomes text:
//   gesture check out --band strict      error: [gesture.cli.bad_value] --band: expected one of tight, lenient, ...
//   gesture render --colour red ...      error: [gesture.cli.unknown_flag] --colour: gesture render has no such ...
// Every usage error (an Error whose id starts with "cli.") exits with kUsageExitCode (docs/errors.md, "Usage
// errors and exit codes").
//
// Usage (in a cmd_<name>.cc):
//   RequireOneOf(command.add_option("--band", o.band, "...")->capture_default_str(), {"tight", "lenient"});
//   RequireExistingFile(command.add_option("--timings", o.timings, "..."));
#pragma once

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "core/emotion.h"
#include "core/error.h"

namespace gesture::cli {

// The exit status of every usage error, as of `gesture` alone and of a bad batch manifest.
inline constexpr int kUsageExitCode = 2;

// The usage Error for `error`, thrown while `app` (the whole program's app) parsed a command line. The id names
// the class: cli.unknown_command, cli.unknown_flag, cli.extra_argument, cli.required, cli.missing_value,
// cli.repeated_flag, cli.bad_value, cli.missing_file, cli.conflict, cli.usage. The field is the flag (or the
// positional argument's name); the message says what the command expected. Never CLI11's own wording.
Error UsageErrorOf(const CLI::ParseError& error, const CLI::App& app);

// Whether `error` is a usage error: its id is one of the CLI's own ("cli.*").
bool IsUsageError(const Error& error);

// The option's values must be one of `allowed`; otherwise Error cli.bad_value listing them. --help shows the
// list as CLI::IsMember would ("TEXT:{tight,lenient}").
CLI::Option* RequireOneOf(CLI::Option* option, std::vector<std::string> allowed);

// The option's value must name an emotion (core ParseEmotion: any case, "happiness" = joy), or with `list` be a
// comma-separated list of them (empty entries skipped); otherwise Error cli.bad_value with ParseEmotion's message,
// before the command starts its work.
CLI::Option* RequireEmotion(CLI::Option* option, bool list = false);

// The emotions of a comma-separated list such as --emotions takes (empty entries skipped); Error emotion.unknown
// for a name ParseEmotion refuses.
std::vector<Emotion> ParseEmotionList(const std::string& list);

// The option's values must name an existing file (a folder is refused) / an existing folder; otherwise Error
// cli.missing_file naming the flag and the path.
CLI::Option* RequireExistingFile(CLI::Option* option);
CLI::Option* RequireExistingFolder(CLI::Option* option);

}  // namespace gesture::cli
