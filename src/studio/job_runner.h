// Runs one studio job through the pipeline: a render (with the request's intensity applied to every placed
// word), an A/B comparison (mapping::CompareMappings) or an emotion x bin grid (mapping::RenderGrid), into the
// job's folder, and fills the record the API returns: "timing" (timing.json), and for a comparison "timing_b" and
// "changes" (changes.json), for a grid "grid" (grid.json); "files" lists what was written, relative to the folder.
#pragma once

#include <string>
#include <vector>

#include "studio/render_queue.h"

namespace gesture::studio {

void RunStudioJob(JobRecord& record);

// The files under `folder`, relative to it, sorted; hidden ones (".staging-*") left out.
std::vector<std::string> ListFiles(const std::string& folder);

// The files whose change makes a new render of this request differ: the mapping's index, every clip it lists,
// its URDF. Throws the library's errors.
std::vector<std::string> WatchedFilesOf(const RenderRequest& request);

}  // namespace gesture::studio
