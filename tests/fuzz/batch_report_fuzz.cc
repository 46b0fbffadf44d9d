// A batch report (batch/report.h, docs/batch.md): report.json read as `gesture batch merge` and resume read a
// shard's, then merged with itself as merge joins shards and written back.
#include "batch/report.h"
#include "core/json_util.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text = gesture::fuzz::Bytes(data, size);
  gesture::fuzz::RejectsCleanly([&] {
    const auto report =
        gesture::batch::ReportFromJson(gesture::ParseJsonText(text, "report.json", "batch.report"), "report.json");
    (void)gesture::batch::ReportToJson(report).dump();
    for (const auto& item : report.items) (void)gesture::batch::DescribeResult(item);
    gesture::fuzz::RejectsCleanly([&] {
      (void)gesture::batch::ReportToJson(gesture::batch::MergeReports({report}, {"report.json"})).dump();
    });
  });
  return 0;
}
