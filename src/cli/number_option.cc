#include "cli/number_option.h"

#include <charconv>
#include <cmath>
#include <sstream>

#include "core/error.h"
#include "core/format.h"

namespace gesture::cli {
namespace {

// The long name of a CLI11 option spec: "-j,--jobs" -> "--jobs".
std::string FlagName(const std::string& spec) {
  const size_t comma = spec.rfind(',');
  return comma == std::string::npos ? spec : spec.substr(comma + 1);
}

[[noreturn]] void Fail(const std::string& flag, const std::string& expected, NumberRange range,
                       const std::string& text) {
  throw Error("cli.number", "expected " + expected + " in " + FormatRange(range) + ", got '" + text + "'",
              {.field = flag});
}

std::string_view Unsigned(std::string_view s) { return !s.empty() && s.front() == '+' ? s.substr(1) : s; }

template <typename T>
CLI::Option* AddInteger(CLI::App& command, const std::string& name, T& target, const std::string& help,
                        NumberRange range) {
  const std::string flag = FlagName(name);
  return command
      .add_option_function<std::string>(
          name,
          [&target, flag, range](const std::string& text) {
            target = static_cast<T>(ParseIntegerArgument(text, flag, range));
          },
          help + " (integer in " + FormatRange(range) + ")")
      ->type_name("INT")
      ->default_str(std::to_string(target));
}

}  // namespace

std::string FormatRange(NumberRange range) {
  return "[" + FormatNumber(range.min, 10) + ", " + FormatNumber(range.max, 10) + "]";
}

double ParseNumberArgument(const std::string& text, const std::string& flag, NumberRange range) {
  const std::string_view s = Unsigned(text);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size() || !std::isfinite(value) || value < range.min ||
      value > range.max) {
    Fail(flag, "a number", range, text);
  }
  return value;
}

int64_t ParseIntegerArgument(const std::string& text, const std::string& flag, NumberRange range) {
  const std::string_view s = Unsigned(text);
  int64_t value = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size() || static_cast<double>(value) < range.min ||
      static_cast<double>(value) > range.max) {
    Fail(flag, "an integer", range, text);
  }
  return value;
}

CLI::Option* AddNumber(CLI::App& command, const std::string& name, double& target, const std::string& help,
                       NumberRange range) {
  const std::string flag = FlagName(name);
  return command
      .add_option_function<std::string>(
          name, [&target, flag, range](const std::string& text) { target = ParseNumberArgument(text, flag, range); },
          help + " (in " + FormatRange(range) + ")")
      ->type_name("NUMBER")
      ->default_str(FormatNumber(target, 10));
}

CLI::Option* AddNumber(CLI::App& command, const std::string& name, int& target, const std::string& help,
                       NumberRange range) {
  return AddInteger(command, name, target, help, range);
}

CLI::Option* AddNumber(CLI::App& command, const std::string& name, long& target, const std::string& help,
                       NumberRange range) {
  return AddInteger(command, name, target, help, range);
}

CLI::Option* AddNumber(CLI::App& command, const std::string& name, uint64_t& target, const std::string& help,
                       NumberRange range) {
  return AddInteger(command, name, target, help, range);
}

CLI::Option* AddNumber(CLI::App& command, const std::string& name, std::optional<double>& target,
                       const std::string& help, NumberRange range) {
  const std::string flag = FlagName(name);
  return command
      .add_option_function<std::string>(
          name, [&target, flag, range](const std::string& text) { target = ParseNumberArgument(text, flag, range); },
          help + " (in " + FormatRange(range) + ")")
      ->type_name("NUMBER");
}

CLI::Option* AddNumber(CLI::App& command, const std::string& name, std::vector<double>& target, const std::string& help,
                       NumberRange range) {
  const std::string flag = FlagName(name);
  return command
      .add_option_function<std::vector<std::string>>(
          name,
          [&target, flag, range](const std::vector<std::string>& texts) {
            target.clear();
            for (const std::string& text : texts) target.push_back(ParseNumberArgument(text, flag, range));
          },
          help + " (each in " + FormatRange(range) + ")")
      ->type_name("NUMBER");
}

std::vector<int> ParseIntegerList(const std::string& text, const std::string& flag, NumberRange range) {
  std::vector<int> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(static_cast<int>(ParseIntegerArgument(item, flag, range)));
  if (out.empty()) Fail(flag, "a comma-separated list of integers", range, text);
  return out;
}

}  // namespace gesture::cli
