// Module cli: the gesture executable: the subcommand registry and one cmd_<name>.cc per subcommand.
// Subcommand registry of the gesture executable. Each src/cli/cmd_*.cc file registers its subcommand with
//   static const gesture::cli::Registrar kRegistrar("predict", &RegisterPredict);
// where RegisterPredict adds a CLI11 subcommand (with its own --help) and its callback to the app.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace gesture::cli {

using RegisterFn = void (*)(CLI::App& app);

struct CommandEntry {
  std::string name;
  RegisterFn register_fn;
};

std::vector<CommandEntry>& Commands();

// Thrown by a subcommand to end the program with a given exit status (check and regress: 1 = a check failed,
// 2 = unreadable input). main() prints `message` on stderr when it is not empty.
struct ExitCode {
  int code = 1;
  std::string message;
};

struct Registrar {
  Registrar(std::string name, RegisterFn fn) { Commands().push_back({std::move(name), fn}); }
};

}  // namespace gesture::cli
