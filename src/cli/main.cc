#include <algorithm>
#include <iostream>

#include "cli/command.h"
#include "core/error.h"
#include "core/interrupt.h"

namespace gesture::cli {
std::vector<CommandEntry>& Commands() {
  static std::vector<CommandEntry> commands;
  return commands;
}
}  // namespace gesture::cli

int main(int argc, char** argv) {
  CLI::App app{
      "gesture: simulation-backed gesture playback testbed for emotion-aware robot co-speech.\n"
      "Run 'gesture <subcommand> --help' for the options of each subcommand."};
  app.require_subcommand(1);
  gesture::InstallInterruptHandlers();
  auto commands = gesture::cli::Commands();
  std::sort(commands.begin(), commands.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  for (const auto& command : commands) command.register_fn(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const gesture::cli::ExitCode& e) {
    if (!e.message.empty()) std::cerr << e.message << "\n";
    return e.code;
  } catch (const gesture::Error& e) {
    std::cerr << "error: " << e.what() << "\n";
    // Interrupted: whatever the signal broke (a pipe write, a wait) reports it; the status says why.
    if (gesture::InterruptSignal() != 0) return 128 + gesture::InterruptSignal();
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    if (gesture::InterruptSignal() != 0) return 128 + gesture::InterruptSignal();
    return 1;
  }
  return 0;
}
