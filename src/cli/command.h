// Module cli: the gesture executable: the subcommand registry and one cmd_<name>.cc per subcommand.
// Subcommand registry of the gesture executable. Each src/cli/cmd_*.cc file registers its subcommand once, with
// the one-line summary that `gesture` alone lists:
//
//   void AddPredictOptions(CLI::App& command, PredictOptions& o) {  // its --help: description, then the flags
//     command.description("Predict, for every word of a text, ...");
//     command.add_option("--text", o.text, "...");
//   }
//   void RunPredict(const PredictOptions& o) { ... one call into a module, then printing ... }
//   const Registrar kRegistrar("predict", "per-word gesture placement and intensity", &AddPredictOptions, &RunPredict);
//
// A command with subcommands of its own registers a plain function instead: Registrar(name, summary, fn).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace gesture::cli {

using RegisterFn = std::function<void(CLI::App& app)>;

struct CommandEntry {
  std::string name;
  std::string summary;  // one line, lower case, no full stop
  RegisterFn register_fn;
};

std::vector<CommandEntry>& Commands();

// Adds subcommand `name` whose flags fill one Options object: the object lives as long as the app, `add_options`
// gives the subcommand its description and flags, `run` is its callback once parsing is done.
template <typename Options>
CLI::App* AddCommand(CLI::App& app, const std::string& name, void (*add_options)(CLI::App&, Options&),
                     void (*run)(const Options&)) {
  auto options = std::make_shared<Options>();
  CLI::App* command = app.add_subcommand(name);
  add_options(*command, *options);
  command->callback([options, run] { run(*options); });
  return command;
}

// Thrown by a subcommand to end the program with a given exit status (check and regress: 1 = a check failed,
// 2 = unreadable input). main() prints `message` on stderr when it is not empty.
struct ExitCode {
  int code = 1;
  std::string message;
};

struct Registrar {
  Registrar(std::string name, std::string summary, RegisterFn fn) {
    Commands().push_back({std::move(name), std::move(summary), std::move(fn)});
  }
  template <typename Options>
  Registrar(const std::string& name, std::string summary, void (*add_options)(CLI::App&, Options&),
            void (*run)(const Options&))
      : Registrar(name, std::move(summary), [=](CLI::App& app) { AddCommand(app, name, add_options, run); }) {}
};

}  // namespace gesture::cli
