// gesture.check, CheckResult and Finding (what `gesture check` judges and prints) and gesture.load_timing (a
// render's timing.json, validated, as a dict).
#include <pybind11/stl.h>

#include <filesystem>

#include "golden/check.h"
#include "python/python_util.h"
#include "report/bands.h"
#include "report/timing_report.h"

namespace gesture::python {
namespace {

// A render folder, a timing.json, or anything with a `folder` attribute (a gesture.Render).
std::string CheckInput(const py::handle& value, const std::string& field) {
  if (!py::isinstance<py::str>(value) && py::hasattr(value, "folder") && !py::hasattr(value, "__fspath__"))
    return PathArgument(py::object(value.attr("folder")));
  try {
    return PathArgument(value);
  } catch (const py::error_already_set&) {
    ThrowParams(field, "expected a render folder, a timing.json path or a gesture.Render");
  }
}

std::string TimingPath(const std::string& input) {
  std::error_code ec;
  return std::filesystem::is_directory(input, ec) ? (std::filesystem::path(input) / "timing.json").string() : input;
}

}  // namespace

void BindCheck(py::module_& module) {
  py::class_<golden::CheckFinding>(module, "Finding", "One reason a check failed, as `gesture check` prints it.")
      .def_readonly("kind", &golden::CheckFinding::kind,
                    "\"outside_band\", \"disagreement\" (frame and simulated strokes too far apart), \"video\", or\n"
                    "against a golden \"moved\", \"appeared\", \"vanished\", \"clip_changed\", \"beat_appeared\",\n"
                    "\"beat_vanished\", \"beat_amplitude\".")
      .def_readonly("gesture", &golden::CheckFinding::gesture,
                    "Index into timing[\"gestures\"] for outside_band and disagreement; -1 otherwise.")
      .def_readonly("word", &golden::CheckFinding::word, "The word (\"\" for video findings and beats).")
      .def_readonly("word_index", &golden::CheckFinding::word_index, "The word's index (-1 for video findings).")
      .def_readonly("clip", &golden::CheckFinding::clip, "The clip (a beat's joint; \"\" for video findings).")
      .def_readonly("message", &golden::CheckFinding::message, "The line `gesture check` prints after \"FAIL \".")
      .def("__str__", [](const golden::CheckFinding& f) { return f.message; })
      .def("__repr__", [](const golden::CheckFinding& f) {
        return "Finding(" + f.kind + ": " + py::repr(py::str(f.message)).cast<std::string>() + ")";
      });

  py::class_<golden::CheckResult>(module, "CheckResult", "A timing report judged as `gesture check` judges it.")
      .def_property_readonly("passed", &golden::CheckResult::pass,
                             "True when every gesture is in the band, the witnesses agree, the video passed its\n"
                             "check, and nothing moved against the golden (what exits 0 at the command line).")
      .def_property_readonly("findings", &golden::CheckFindings, "Every reason it failed; empty when it passed.")
      .def_readonly("timing_path", &golden::CheckResult::timing_path, "The timing.json that was read.")
      .def_property_readonly(
          "timing", [](const golden::CheckResult& r) { return JsonToPython(report::TimingReportToJson(r.report)); },
          "The report that was checked, as the dict of its timing.json.")
      .def_readonly("outside_band", &golden::CheckResult::outside_band,
                    "Indices into timing[\"gestures\"] of the gestures outside the band.")
      .def_property_readonly("text", &golden::FormatCheck, "The report exactly as `gesture check` prints it.")
      .def("__bool__", &golden::CheckResult::pass)
      .def("__str__", &golden::FormatCheck)
      .def("__repr__", [](const golden::CheckResult& r) {
        return "<gesture.CheckResult " + r.timing_path + ": " + (r.pass() ? "PASS" : "FAIL") + ", " +
               std::to_string(r.report.gestures.size()) + " gestures, " +
               std::to_string(golden::CheckFindings(r).size()) + " findings>";
      });

  module.def(
      "check",
      [](const py::object& target, const std::optional<py::object>& golden, const std::string& band,
         std::optional<double> tolerance_ms, std::optional<double> max_disagreement_ms) {
        const std::optional<report::RequiredBand> required = report::RequiredBandFromName(band);
        if (!required) ThrowParams("band", "expected 'tight' or 'lenient', got '" + band + "'");
        const golden::CheckParams params{.input = CheckInput(target, "target"),
                                         .band = *required,
                                         .golden = golden ? TimingPath(CheckInput(*golden, "golden")) : "",
                                         .tolerance_ms = tolerance_ms,
                                         .max_disagreement_ms = max_disagreement_ms};
        return RunWithoutGil([&] { return golden::RunCheck(params); });
      },
      py::arg("target"), py::arg("golden") = py::none(), py::arg("band") = "tight",
      py::arg("tolerance_ms") = py::none(), py::arg("max_disagreement_ms") = py::none(),
      "Judges a render's timing as `gesture check` does: every gesture against the band (\"tight\": the\n"
      "default here, -160..0 ms; \"lenient\": the CLI's default, |delta| <= 500 ms), the frame against the\n"
      "simulated stroke (at most `max_disagreement_ms` apart, default one frame period), the delivered video's\n"
      "check, and, with `golden`, every time against the golden's (within `tolerance_ms`, default one frame\n"
      "period of the golden). `target` and `golden`: a render folder, a timing.json or a gesture.Render.\n"
      "Raises gesture.Error: report.read, report.input (unreadable input), golden.params, python.params.");

  module.def(
      "load_timing",
      [](const py::object& path) {
        const std::string file = TimingPath(PathArgument(path));
        const nlohmann::json doc =
            RunWithoutGil([&] { return report::TimingReportToJson(report::ReadTimingReport(file)); });
        return JsonToPython(doc);
      },
      py::arg("path"),
      "A timing.json (or a render folder's), validated as `gesture check` reads it, as the same dict as\n"
      "Render.timing. Raises gesture.Error report.read or report.input naming the file and field.");
}

}  // namespace gesture::python
