#include "cli/usage_error.h"

#include <filesystem>
#include <map>
#include <mutex>
#include <sstream>

#include "core/emotion.h"

namespace gesture::cli {
namespace {

// The subcommands the command line selected, outermost first (the program's app, then e.g. batch, merge): the
// last is the command whose flags were being parsed. CLI11 lists a subcommand as parsed before it parses its
// arguments, so the chain is complete when an exception leaves app.parse.
std::vector<const CLI::App*> SelectedChain(const CLI::App& app) {
  std::vector<const CLI::App*> chain = {&app};
  while (true) {
    const std::vector<CLI::App*> selected = chain.back()->get_subcommands();
    if (selected.empty()) break;
    chain.push_back(selected.back());
  }
  return chain;
}

// "gesture batch merge": the program's own name is argv[0], so it is written as "gesture".
std::string CommandName(const CLI::App* command) {
  std::vector<std::string> names;
  for (const CLI::App* at = command; at != nullptr; at = at->get_parent()) {
    names.insert(names.begin(), at->get_parent() == nullptr ? "gesture" : at->get_name());
  }
  std::string out;
  for (const std::string& name : names) out += (out.empty() ? "" : " ") + name;
  return out;
}

std::string Join(const std::vector<std::string>& items, const std::string& separator = ", ") {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : separator) + item;
  return out;
}

std::string Quoted(const std::vector<std::string>& items) {
  std::vector<std::string> quoted;
  for (const std::string& item : items) quoted.push_back("'" + item + "'");
  return Join(quoted);
}

std::vector<std::string> SubcommandNames(const CLI::App* command) {
  std::vector<std::string> names;
  for (const CLI::App* sub : command->get_subcommands([](const CLI::App*) { return true; })) {
    names.push_back(sub->get_name());
  }
  return names;
}

std::vector<std::string> FlagNames(const CLI::App* command) {
  std::vector<std::string> names;
  for (const CLI::Option* option : command->get_options()) {
    if (option->nonpositional() && !option->get_name().empty()) names.push_back(option->get_name());
  }
  return names;
}

std::string SeeHelp(const CLI::App* command) { return "see " + CommandName(command) + " --help"; }

// The allowed values of every RequireOneOf option, for the message of a value left out.
std::mutex choices_mutex;
std::map<const CLI::Option*, std::vector<std::string>>& Choices() {
  static std::map<const CLI::Option*, std::vector<std::string>> choices;
  return choices;
}

std::string ExpectedValue(const CLI::Option* option) {
  {
    const std::lock_guard lock(choices_mutex);
    const auto it = Choices().find(option);
    if (it != Choices().end()) return "one of " + Join(it->second);
  }
  const std::string type = option->get_type_name();
  return type.empty() ? "a value" : "a value (" + type + ")";
}

// The option `name` (as CLI11 names it: "--band", "DIR") of the innermost command of `chain` that has one.
const CLI::Option* FindOption(const std::vector<const CLI::App*>& chain, const std::string& name) {
  if (name.empty()) return nullptr;
  for (auto at = chain.rbegin(); at != chain.rend(); ++at) {
    if (const CLI::Option* option = (*at)->get_option_no_throw(name)) return option;
  }
  return nullptr;
}

// The option a CLI11 message is about: its text starts with the option's name ("--band: ...", "DIR is ..."), or,
// failing that, names it as a word. Only names of the selected commands' options are matched.
const CLI::Option* OptionOfMessage(const std::vector<const CLI::App*>& chain, const std::string& message) {
  const size_t end = message.find_first_of(": =");
  if (const CLI::Option* option = FindOption(chain, message.substr(0, end))) return option;
  for (auto at = chain.rbegin(); at != chain.rend(); ++at) {
    for (const CLI::Option* option : (*at)->get_options()) {
      const std::string name = option->get_name();
      if (name.empty()) continue;
      for (size_t pos = message.find(name); pos != std::string::npos; pos = message.find(name, pos + 1)) {
        const size_t after = pos + name.size();
        const bool starts = pos == 0 || message[pos - 1] == ' ';
        const bool ends = after == message.size() || message[after] == ' ' || message[after] == ':';
        if (starts && ends) return option;
      }
    }
  }
  return nullptr;
}

Error Usage(const std::string& id, const std::string& message, const std::string& field = "") {
  return Error(id, message, {.field = field});
}

// An argument nobody took: an unknown flag or subcommand, or one positional argument too many.
Error Unexpected(const CLI::App* command, const std::string& argument) {
  const std::vector<std::string> subcommands = SubcommandNames(command);
  if (!argument.empty() && argument.front() == '-' && argument != "-") {
    const std::string flag = argument.substr(0, argument.find('='));
    return Usage("cli.unknown_flag",
                 CommandName(command) + " has no such flag; its flags: " + Join(FlagNames(command)) + " (" +
                     SeeHelp(command) + ")",
                 flag);
  }
  if (!subcommands.empty() && command->get_require_subcommand_min() > 0 && command->get_subcommands().empty()) {
    return Usage("cli.unknown_command", "unknown subcommand '" + argument + "' of " + CommandName(command) +
                                            "; expected one of " + Join(subcommands));
  }
  std::vector<std::string> positionals;
  for (const CLI::Option* option : command->get_options()) {
    if (option->get_positional() && !option->nonpositional()) positionals.push_back(option->get_name(true));
  }
  return Usage("cli.extra_argument",
               "unexpected argument '" + argument + "'; " + CommandName(command) + " takes " +
                   (positionals.empty() ? "no arguments besides its flags"
                                        : "the arguments " + Join(positionals) + " besides its flags") +
                   (subcommands.empty() ? "" : " (subcommands: " + Join(subcommands) + ")") + " (" + SeeHelp(command) +
                   ")");
}

Error Missing(const std::vector<const CLI::App*>& chain) {
  for (auto at = chain.rbegin(); at != chain.rend(); ++at) {
    const CLI::App* command = *at;
    for (const CLI::Option* option : command->get_options()) {
      if (!option->get_required() || option->count() > 0) continue;
      const std::string what = option->nonpositional() ? "flag" : "argument";
      const std::string name = option->nonpositional() ? option->get_name() : option->get_name(true);
      return Usage(
          "cli.required",
          "not given; " + CommandName(command) + " needs this " + what + " (" + option->get_description() + ")", name);
    }
    if (command->get_require_subcommand_min() > 0 && command->get_subcommands().empty()) {
      const std::vector<std::string> extra = command->remaining();
      if (!extra.empty()) return Unexpected(command, extra.front());
      return Usage("cli.required", CommandName(command) + " needs a subcommand: " + Join(SubcommandNames(command)) +
                                       " (" + SeeHelp(command) + ")");
    }
  }
  return Usage("cli.required", "a required flag or argument is missing (" + SeeHelp(chain.back()) + ")");
}

Error Mismatch(const std::vector<const CLI::App*>& chain, const std::string& message) {
  const CLI::Option* option = OptionOfMessage(chain, message);
  if (option == nullptr) {
    return Usage("cli.missing_value", "a flag has the wrong number of values (" + SeeHelp(chain.back()) + ")");
  }
  const std::string name = option->get_name();
  const int most = option->get_items_expected_max();
  if (most >= 1 && option->count() > static_cast<size_t>(most)) {
    return Usage("cli.repeated_flag",
                 "given " + std::to_string(option->count()) + " times (" + Quoted(option->results()) + "); it takes " +
                     (most == 1 ? "one value" : std::to_string(most) + " values") + ", give it once",
                 name);
  }
  return Usage("cli.missing_value", "expected " + ExpectedValue(option) + " after " + name, name);
}

Error BadValue(const std::vector<const CLI::App*>& chain, const std::string& message) {
  const CLI::Option* option = OptionOfMessage(chain, message);
  if (option == nullptr) {
    return Usage("cli.bad_value", "a flag's value is not accepted (" + SeeHelp(chain.back()) + ")");
  }
  const std::string name = option->nonpositional() ? option->get_name() : option->get_name(true);
  if (option->get_items_expected_max() == 0) {
    return Usage("cli.bad_value", "is a switch: give it alone (or =true, =false), got " + Quoted(option->results()),
                 name);
  }
  return Usage("cli.bad_value", "expected " + ExpectedValue(option) + ", got " + Quoted(option->results()), name);
}

// A flag given with one it excludes, or without one it needs.
Error Conflict(const std::vector<const CLI::App*>& chain, bool excludes) {
  for (auto at = chain.rbegin(); at != chain.rend(); ++at) {
    for (const CLI::Option* option : (*at)->get_options()) {
      if (option->count() == 0) continue;
      for (const CLI::Option* other : excludes ? option->get_excludes() : option->get_needs()) {
        if (excludes && other->count() > 0) {
          return Usage("cli.conflict", "cannot be combined with " + other->get_name() + "; give one of them",
                       option->get_name());
        }
        if (!excludes && other->count() == 0) {
          return Usage("cli.required", "not given; " + option->get_name() + " needs it", other->get_name());
        }
      }
    }
  }
  return Usage(excludes ? "cli.conflict" : "cli.required",
               "these flags do not go together (" + SeeHelp(chain.back()) + ")");
}

}  // namespace

Error UsageErrorOf(const CLI::ParseError& error, const CLI::App& app) {
  const std::vector<const CLI::App*> chain = SelectedChain(app);
  const std::string message = error.what();
  if (dynamic_cast<const CLI::ExtrasError*>(&error) != nullptr) {
    const CLI::App* command = chain.back();
    for (const CLI::App* at : chain) {
      if (at->get_name() == error.get_name()) command = at;
    }
    const std::vector<std::string> extra = command->remaining();
    return Unexpected(command, extra.empty() ? std::string() : extra.front());
  }
  if (dynamic_cast<const CLI::RequiredError*>(&error) != nullptr) return Missing(chain);
  if (dynamic_cast<const CLI::ArgumentMismatch*>(&error) != nullptr) return Mismatch(chain, message);
  if (dynamic_cast<const CLI::ConversionError*>(&error) != nullptr ||
      dynamic_cast<const CLI::ValidationError*>(&error) != nullptr) {
    return BadValue(chain, message);
  }
  if (dynamic_cast<const CLI::ExcludesError*>(&error) != nullptr) return Conflict(chain, true);
  if (dynamic_cast<const CLI::RequiresError*>(&error) != nullptr) return Conflict(chain, false);
  return Usage("cli.usage", "the command line cannot be read (" + SeeHelp(chain.back()) + ")");
}

bool IsUsageError(const Error& error) { return error.id().rfind("cli.", 0) == 0; }

CLI::Option* RequireOneOf(CLI::Option* option, std::vector<std::string> allowed) {
  {
    const std::lock_guard lock(choices_mutex);
    Choices()[option] = allowed;
  }
  const std::string flag = option->get_name();
  std::string shown;
  for (const std::string& value : allowed) shown += (shown.empty() ? "" : ",") + value;
  return option->check(CLI::Validator(
      [flag, allowed](std::string& value) -> std::string {
        for (const std::string& candidate : allowed) {
          if (value == candidate) return {};
        }
        throw Error("cli.bad_value", "expected one of " + Join(allowed) + ", got '" + value + "'", {.field = flag});
      },
      "{" + shown + "}"));
}

namespace {

CLI::Option* RequireExisting(CLI::Option* option, bool folder) {
  const std::string flag = option->nonpositional() ? option->get_name() : option->get_name(true);
  return option->check(CLI::Validator(
      [flag, folder](std::string& path) -> std::string {
        std::error_code ec;
        const std::filesystem::file_status status = std::filesystem::status(path, ec);
        const bool exists = std::filesystem::exists(status);
        const bool is_folder = std::filesystem::is_directory(status);
        if (exists && is_folder == folder) return {};
        const std::string kind = folder ? "folder" : "file";
        if (!exists) {
          throw Error("cli.missing_file", "no such " + kind + ": '" + path + "' (expected an existing " + kind + ")",
                      {.field = flag});
        }
        throw Error("cli.missing_file",
                    "'" + path + "' is " + (is_folder ? "a folder" : "not a folder") + "; expected an existing " + kind,
                    {.field = flag});
      },
      folder ? "DIR" : "FILE"));
}

}  // namespace

std::vector<Emotion> ParseEmotionList(const std::string& list) {
  std::vector<Emotion> emotions;
  std::stringstream entries(list);
  for (std::string name; std::getline(entries, name, ',');) {
    if (!name.empty()) emotions.push_back(ParseEmotion(name));
  }
  return emotions;
}

CLI::Option* RequireEmotion(CLI::Option* option, bool list) {
  const std::string flag = option->get_name();
  return option->check(CLI::Validator(
      [flag, list](std::string& value) -> std::string {
        try {
          if (list) {
            (void)ParseEmotionList(value);
          } else {
            (void)ParseEmotion(value);
          }
        } catch (const Error& e) {
          throw Error("cli.bad_value", e.message(), {.field = flag});
        }
        return {};
      },
      list ? "EMOTION,..." : "EMOTION"));
}

CLI::Option* RequireExistingFile(CLI::Option* option) { return RequireExisting(option, false); }

CLI::Option* RequireExistingFolder(CLI::Option* option) { return RequireExisting(option, true); }

}  // namespace gesture::cli
