// gesture check: a render folder's timing.json judged against a band and, optionally, a golden timing.json.
// Exit 0 pass, 1 a gesture outside the band, a failed video check or a golden finding, 2 unreadable or invalid input
// (docs/regression.md).
#include <cstdio>
#include <optional>
#include <string>

#include "cli/command.h"
#include "cli/flag_wording.h"
#include "cli/number_option.h"
#include "cli/usage_error.h"
#include "core/error.h"
#include "golden/check.h"
#include "report/bands.h"

namespace gesture::cli {
namespace {

struct CheckOptions {
  std::string input;
  std::string band = "lenient";
  std::string golden;
  std::optional<double> tolerance_ms;
  std::optional<double> max_disagreement_ms;
};

void RunCheckCommand(const CheckOptions& o) {
  golden::CheckResult result;
  try {
    result = golden::RunCheck({.input = o.input,
                               .band = report::RequiredBandFromName(o.band).value(),  // CLI11 checked it
                               .golden = o.golden,
                               .tolerance_ms = o.tolerance_ms,
                               .max_disagreement_ms = o.max_disagreement_ms});
  } catch (const Error& e) {
    throw ExitCode{2, "error: " + FlagWording(e)};
  }
  std::fputs(golden::FormatCheck(result).c_str(), stdout);
  std::fflush(stdout);
  if (!result.pass()) throw ExitCode{1, ""};
}

void AddCheckOptions(CLI::App& command, CheckOptions& o) {
  command.description(
      "Check a render's timing: print every gesture (word, onset, planned, simulated and frame stroke, delta,\n"
      "band), the summary and the delivered video's check. Exit 1 when a gesture is outside the band, when its\n"
      "frame and simulated strokes are further apart than --max-disagreement-ms, when the video failed its\n"
      "check (audio/video offset, frames, stroke frames, audio), or when against --golden a stroke moved by\n"
      "more than the tolerance, a gesture appeared or vanished or changed clip; exit 2 on unreadable input.\n"
      "Format and exit codes: docs/regression.md.");
  command.add_option("DIR", o.input, "Render folder (its timing.json) or a timing.json file")->required();
  RequireOneOf(command.add_option("--band", o.band, "Band every gesture must reach")->capture_default_str(),
               {"tight", "lenient"});
  command.add_option("--golden", o.golden, "Golden timing.json to compare with");
  AddNumber(command, "--tolerance-ms", o.tolerance_ms,
            "How far a time may move from the golden (default: one frame period of the golden)", {0, 10000});
  AddNumber(command, "--max-disagreement-ms", o.max_disagreement_ms,
            "How far apart the frame and simulated strokes may be (default: one frame period of the render)",
            {0, 10000});
}

const Registrar kRegistrar("check", "judge a render's timing.json against a band and, optionally, a golden timing.json",
                           &AddCheckOptions, &RunCheckCommand);

}  // namespace
}  // namespace gesture::cli
