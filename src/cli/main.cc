#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <optional>

#include "cli/command.h"
#include "cli/flag_wording.h"
#include "cli/usage_error.h"
#include "core/error.h"
#include "core/interrupt.h"

namespace gesture::cli {

std::vector<CommandEntry>& Commands() {
  static std::vector<CommandEntry> commands;
  return commands;
}

namespace {

constexpr const char* kAbout = "gesture: simulation-backed gesture playback testbed for emotion-aware robot co-speech.";

// What `gesture` alone prints: usage, then every subcommand with its one-line summary.
void PrintCommandList(const std::vector<CommandEntry>& commands, std::ostream& out) {
  size_t width = 0;
  for (const auto& command : commands) width = std::max(width, command.name.size());
  out << kAbout << "\nUsage: gesture <subcommand> [options]   ('gesture <subcommand> --help' for its options)\n"
      << "       gesture --help | --version\n\nSubcommands:\n";
  for (const auto& command : commands) {
    out << "  " << command.name << std::string(width - command.name.size() + 2, ' ') << command.summary << "\n";
  }
}

// Standard output carries data (predict --json, eval --json, check's report): a write that failed (a full disk,
// /dev/full) fails the command instead of exiting 0 with the output lost. The streams are flushed here, once, for
// every command; both are checked (std::cout writes through C stdio).
std::optional<Error> StdoutWriteError() {
  errno = 0;
  std::cout.flush();  // flushes stdout too: the first failed write sets errno here
  int err = errno;
  const bool flushed = std::fflush(stdout) == 0;
  if (err == 0) err = errno;
  if (flushed && std::ferror(stdout) == 0 && std::cout.good()) return std::nullopt;
  const std::string reason = err != 0 ? std::strerror(err) : "a write failed";
  return Error("io.write", "cannot write the command's output: " + reason, {.file = "standard output"});
}

}  // namespace
}  // namespace gesture::cli

int main(int argc, char** argv) {
  CLI::App app{std::string(gesture::cli::kAbout) +
               "\nRun 'gesture <subcommand> --help' for the options of each subcommand."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "gesture " GESTURE_VERSION, "Print the version and exit");
  gesture::InstallInterruptHandlers();
  auto commands = gesture::cli::Commands();
  std::sort(commands.begin(), commands.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  if (argc <= 1) {
    gesture::cli::PrintCommandList(commands, std::cerr);
    return gesture::cli::kUsageExitCode;
  }
  for (const auto& command : commands) command.register_fn(app);
  try {
    app.parse(argc, argv);
    if (const auto error = gesture::cli::StdoutWriteError()) throw *error;
  } catch (const CLI::Success& e) {
    return app.exit(e);  // --help, --version: printed on stdout, exit 0
  } catch (const CLI::ParseError& e) {
    // Every command's usage errors, in the project's words (never CLI11's), with one exit status.
    std::cerr << "error: " << gesture::cli::UsageErrorOf(e, app).what() << "\n";
    return gesture::cli::kUsageExitCode;
  } catch (const gesture::cli::ExitCode& e) {
    if (!e.message.empty()) std::cerr << e.message << "\n";
    if (const auto error = gesture::cli::StdoutWriteError()) std::cerr << "error: " << error->what() << "\n";
    return e.code;
  } catch (const gesture::Error& e) {
    std::cerr << "error: " << gesture::cli::FlagWording(e) << "\n";
    if (gesture::cli::IsUsageError(e)) return gesture::cli::kUsageExitCode;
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
