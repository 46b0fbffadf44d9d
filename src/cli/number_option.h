// The one parser of every numeric command-line flag: the whole argument is a number (no trailing characters),
// finite, and within the flag's documented range; integer flags take whole numbers only. Anything else ends the
// program with Error "cli.number" naming the flag, the range and what was given:
//   [gesture.cli.number] --pause: expected a number in [0.01, 10], got 'nan'
//
// Usage (in a cmd_<name>.cc):
//   AddNumber(*cmd, "--pause", o->pause, "pause in seconds that ends a sentence", {0.01, 10.0});
//   AddNumber(*cmd, "-j,--jobs", o->jobs, "render processes", {1, 256});
// The default shown by --help is the target's value when AddNumber is called.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace gesture::cli {

struct NumberRange {
  double min = 0.0;
  double max = 0.0;
};

// Parses one argument of `flag`. Throws Error "cli.number".
double ParseNumberArgument(const std::string& text, const std::string& flag, NumberRange range);
int64_t ParseIntegerArgument(const std::string& text, const std::string& flag, NumberRange range);

// The range as the messages print it: "[0.01, 10]".
std::string FormatRange(NumberRange range);

// Adds `name` (CLI11 names, e.g. "-j,--jobs") parsing its argument(s) with the functions above.
CLI::Option* AddNumber(CLI::App& command, const std::string& name, double& target, const std::string& help,
                       NumberRange range);
CLI::Option* AddNumber(CLI::App& command, const std::string& name, int& target, const std::string& help,
                       NumberRange range);
CLI::Option* AddNumber(CLI::App& command, const std::string& name, long& target, const std::string& help,
                       NumberRange range);
CLI::Option* AddNumber(CLI::App& command, const std::string& name, uint64_t& target, const std::string& help,
                       NumberRange range);
// Optional values: unset unless given.
CLI::Option* AddNumber(CLI::App& command, const std::string& name, std::optional<double>& target,
                       const std::string& help, NumberRange range);
// Repeatable flags: every value is checked.
CLI::Option* AddNumber(CLI::App& command, const std::string& name, std::vector<double>& target, const std::string& help,
                       NumberRange range);

// A comma-separated list of integers ("1,2,4"), each checked; Error "cli.number" naming `flag`.
std::vector<int> ParseIntegerList(const std::string& text, const std::string& flag, NumberRange range);

}  // namespace gesture::cli
