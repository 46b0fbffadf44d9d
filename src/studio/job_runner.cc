#include "studio/job_runner.h"

#include <algorithm>
#include <filesystem>

#include "core/file_util.h"
#include "core/json_util.h"
#include "mapping/compare.h"
#include "mapping/grid.h"
#include "pipeline/render_job.h"
#include "report/timing_report.h"

namespace gesture::studio {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

json ReadJson(const std::string& path) { return ParseJsonText(ReadFile(path), path, "report.input"); }

}  // namespace

std::vector<std::string> ListFiles(const std::string& folder) {
  std::vector<std::string> out;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(folder, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (!name.empty() && name[0] == '.') {
      if (it->is_directory()) it.disable_recursion_pending();
      continue;
    }
    if (it->is_regular_file()) out.push_back(fs::relative(it->path(), folder).string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

void RunStudioJob(JobRecord& record, const std::shared_ptr<pipeline::RenderResources>& resources) {
  const RenderRequest& request = record.request;
  pipeline::RenderJob job = ToRenderJob(request, record.folder);
  job.resources = resources;
  switch (request.kind) {
    case JobKind::kRender: {
      pipeline::PreparedInputs prepared = pipeline::PrepareSpeechAndPrediction(job);
      if (request.intensity)
        for (WordPrediction& p : prepared.predictions)
          if (p.placement) p.intensity = *request.intensity;
      const pipeline::RenderOutputs out = pipeline::RenderPrepared(job, prepared);
      record.result["timing"] = report::TimingReportToJson(out.report);
      record.result["library"] = out.library_name;
      record.result["stages"] = {{"speech_s", out.stages.speech},
                                 {"predict_s", out.stages.predict},
                                 {"calibrate_s", out.stages.calibrate},
                                 {"total_s", out.total_seconds},
                                 {"frames", out.frames}};
      record.files = out.files;
      return;
    }
    case JobKind::kCompare: {
      const mapping::ComparisonResult r = mapping::CompareMappings(job, request.mapping_b, record.folder);
      record.result["timing"] = ReadJson(record.folder + "/A/timing.json");
      record.result["timing_b"] = ReadJson(record.folder + "/B/timing.json");
      record.result["changes"] = ReadJson(record.folder + "/changes.json");
      record.result["changed"] = r.changed;
      break;
    }
    case JobKind::kGrid: {
      const mapping::GridResult grid =
          mapping::RenderGrid(job, {.emotions = request.grid_emotions, .output_dir = record.folder});
      record.result["grid"] = ReadJson(record.folder + "/grid.json");
      record.result["all_pass"] = grid.all_pass;
      break;
    }
  }
  record.files = ListFiles(record.folder);
}

std::vector<std::string> WatchedFilesOf(const RenderRequest& request, pipeline::RenderResources& resources) {
  return resources.WatchedFiles(ToRenderJob(request, ""));
}

}  // namespace gesture::studio
