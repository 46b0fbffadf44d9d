// A render's timing.json (report/timing_report.h): read as `gesture check --golden` and the regression suite read
// their golden and actual reports, then compared against a real golden both ways (golden/timing_compare.h) and
// judged by its bands.
#include "core/file_util.h"
#include "core/paths.h"
#include "fuzz_support.h"
#include "golden/timing_compare.h"
#include "report/timing_report.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const gesture::report::TimingReport golden =
      gesture::report::ReadTimingReport(gesture::DataPath("renders/regression/beats_anger/timing.json"));
  const std::string text = gesture::fuzz::Bytes(data, size);
  gesture::fuzz::RejectsCleanly([&] {
    const auto report = gesture::report::ParseTimingReport(text, "timing.json");
    (void)gesture::report::TimingReportPasses(report);
    (void)gesture::report::TimingReportToJson(report).dump();
    (void)gesture::report::GesturesOutsideBand(report, gesture::report::RequiredBand::kTight);
    (void)gesture::report::GesturesDisagreeing(report, gesture::report::DefaultMaxDisagreementMs(report));
    gesture::fuzz::RejectsCleanly([&] { (void)gesture::golden::CompareTimings(report, golden); });
    gesture::fuzz::RejectsCleanly([&] { (void)gesture::golden::CompareTimings(golden, report); });
  });
  return 0;
}
