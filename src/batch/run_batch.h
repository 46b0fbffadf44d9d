// Module batch: batch runs: JSONL manifests, shards, batch.json, merge, resume; rendering in forked workers.
// gesture batch: render every item of a manifest (or of one shard of it) into OUT/<id>/ and write OUT/batch.json.
// Format and behaviour: docs/batch.md.
//
//   gesture::batch::BatchParams params{.manifest_path = "renders.jsonl", .output_dir = "out", .jobs = 2};
//   gesture::batch::BatchReport report = gesture::batch::RunBatch(params);
//   report.AllPassed();
//
// Order of work, because speech must be synthesized before a process holds GL contexts (espeak-ng runs in a
// forked child, see speech/espeak_synthesizer.h):
//   1. resume: items whose folder is complete are skipped (their timing summary is read back);
//   2. prepare: speech + predictions of every remaining item of this shard, in this process (GL-free);
//   3. render: with jobs = 1 in this process; with jobs > 1 in that many worker processes forked now, before any
//      GL context exists (this process never creates one). Workers take items one at a time from the parent
//      and send each result back over a pipe; an item's failure is recorded and the rest go on.
// Before 1, the output folder is locked (batch/output_folder.h) and what killed runs left there is removed.
// SIGINT/SIGTERM (core/interrupt.h) stop the run at any stage: no item starts after it, running renders unwind
// (the signal is forwarded to busy render processes, which are waited for), the items not rendered are errors
// that say so, batch.json is written, and RunBatch returns; the caller exits 128 + InterruptSignal().
#pragma once

#include <string>

#include "batch/manifest.h"
#include "batch/report.h"
#include "batch/shard.h"
#include "pipeline/render_job.h"

namespace gesture::batch {

struct BatchParams {
  std::string manifest_path;
  std::string output_dir;
  int jobs = 1;          // render processes (>= 1)
  Shard shard;           // which items (item k belongs to shard k mod count)
  bool resume = true;    // skip items whose outputs are complete
  bool progress = true;  // one line per item on stderr
  bool verbose = false;  // also the pipeline's own progress lines ([speech], [render], ...)
};

// The render job of an item: its settings (speech, emotion, mapping, model, size, quality, camera, fps, lead,
// video, beats) into <output_dir>/<item id>; `verbose` keeps the pipeline's progress lines.
pipeline::RenderJob ItemJob(const BatchItem& item, const std::string& output_dir, bool verbose = false);

// Throws Error "batch.manifest" (bad manifest), "batch.params", "io.write"; item failures are results, not throws.
BatchReport RunBatch(const BatchParams& params);

}  // namespace gesture::batch
