// gesture regress: render the regression suite and compare every case with its goldens (timing.json and the
// stroke frames); --update rewrites the goldens. Exit 0 pass, 1 a regression, 2 a bad suite (docs/regression.md).
#include <string>
#include <vector>

#include "cli/command.h"
#include "cli/flag_wording.h"
#include "cli/usage_error.h"
#include "core/error.h"
#include "core/paths.h"
#include "regress/regress.h"

namespace gesture::cli {
namespace {

struct RegressOptions {
  std::string suite;
  std::string mapping;
  std::string output_dir = "renders/regress-run";
  std::vector<std::string> cases;
  bool update = false;
};

void RunRegressCommand(const RegressOptions& o) {
  regress::RegressResult result;
  try {
    result = regress::RunRegression({.suite_dir = o.suite.empty() ? DataPath("renders/regression") : o.suite,
                                     .mapping = o.mapping,
                                     .output_dir = o.output_dir,
                                     .update = o.update,
                                     .cases = o.cases});
  } catch (const Error& e) {
    throw ExitCode{2, "error: " + FlagWording(e)};
  }
  if (!result.pass()) {
    throw ExitCode{1, "regression: see the FAIL lines above; renders and diff PNGs are in " + o.output_dir +
                          " (docs/regression.md, \"Reading a failure\")"};
  }
}

void AddRegressOptions(CLI::App& command, RegressOptions& o) {
  command.description(
      "Render the regression suite (default renders/regression/suite.json) and compare every case with its\n"
      "goldens: strokes that moved by more than the tolerance, gestures that appeared, vanished or changed clip,\n"
      "strokes outside the lenient band, stroke frames that differ (diff PNGs in OUT/<case>/diff/).\n"
      "--update rewrites the goldens and prints what changed. Exit 1 on any regression, 2 on a bad suite.");
  command.add_option("--suite", o.suite,
                     "Suite folder holding suite.json and the goldens (default renders/regression)");
  RequireExistingFile(command.add_option("--mapping", o.mapping,
                                         "Animation library index for every case (default animations/library.json)"));
  command.add_option("-o,--output", o.output_dir, "Output folder of the run: OUT/<case>/, OUT/regress.json")
      ->capture_default_str();
  command.add_option("--case", o.cases, "Only this case id (repeatable)");
  command.add_flag("--update", o.update, "Rewrite the goldens from this run and print what changed");
}

const Registrar kRegistrar("regress", "render the regression suite and compare every case with its goldens",
                           &AddRegressOptions, &RunRegressCommand);

}  // namespace
}  // namespace gesture::cli
