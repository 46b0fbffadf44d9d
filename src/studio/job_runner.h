// Runs one studio job through the pipeline: a render (with the request's intensity applied to every placed
// word), an A/B comparison (mapping::CompareMappings) or an emotion x bin grid (mapping::RenderGrid), into the
// job's folder, and fills the record the API returns: "timing" (timing.json), and for a comparison "timing_b" and
// "changes" (changes.json), for a grid "grid" (grid.json); "files" lists what was written, relative to the folder.
#pragma once

#include <string>
#include <vector>

#include "pipeline/render_resources.h"
#include "studio/render_queue.h"

namespace gesture::studio {

// The scene, library, predictor and lag calibration come from `resources`, loaded once for the studio's renders
// and reloaded when their files change.
void RunStudioJob(JobRecord& record, const std::shared_ptr<pipeline::RenderResources>& resources);

// The files under `folder`, relative to it, sorted; hidden ones (".staging-*") left out.
std::vector<std::string> ListFiles(const std::string& folder);

// The files whose change makes a new render of this request differ (RenderResources::WatchedFiles): the mapping's
// index and clips, the URDF, the scene and what it includes, the predictor's files.
std::vector<std::string> WatchedFilesOf(const RenderRequest& request, pipeline::RenderResources& resources);

}  // namespace gesture::studio
