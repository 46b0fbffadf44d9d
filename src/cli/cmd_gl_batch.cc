// gesture batch: render every item of a JSON Lines manifest into OUT/<id>/ plus OUT/batch.json, in --jobs render
// processes, optionally one shard of it (Slurm arrays, Kubernetes Indexed Jobs); `gesture batch merge` joins shard
// reports. Exit status: 0 every item passed, 1 an item failed its timing check or errored, 2 bad manifest/usage
// (or another batch running into the same folder), 130/143 stopped by SIGINT/SIGTERM.
// Format and behaviour: docs/batch.md.
#include <csignal>
#include <cstdio>

#include "batch/report.h"
#include "batch/run_batch.h"
#include "batch/shard.h"
#include "cli/command.h"
#include "cli/flag_wording.h"
#include "cli/number_option.h"
#include "core/error.h"
#include "core/interrupt.h"

namespace gesture::cli {
namespace {

struct BatchOptions {
  std::string manifest;
  std::string output_dir;
  int jobs = 1;
  std::string shard;
  bool no_resume = false;
  bool verbose = false;
  // merge
  std::string merged_dir;
  std::vector<std::string> reports;
  bool no_link = false;
  const CLI::App* merge_command = nullptr;
};

void PrintTotals(const batch::BatchReport& report, const std::string& where) {
  int passed = 0, failed = 0, errors = 0, skipped = 0;
  for (const batch::ItemResult& r : report.items) {
    passed += r.status == batch::kPassed;
    failed += r.status == batch::kFailedTiming;
    errors += r.status == batch::kError;
    skipped += r.status == batch::kSkippedComplete;
  }
  std::printf("wrote %s/batch.json: %zu items: %d passed, %d failed timing, %d errors, %d skipped (complete)\n",
              where.c_str(), report.items.size(), passed, failed, errors, skipped);
  for (const batch::ItemResult& r : report.items) {
    if (!r.pass) std::printf("  %s\n", batch::DescribeResult(r).c_str());
  }
  std::fflush(stdout);
}

void RunBatchCommand(const BatchOptions& o) {
  // Not CLI11 required(): `batch merge` has its own -o and folders, and the parent's requirements would apply.
  if (o.manifest.empty() || o.output_dir.empty()) {
    throw Error("cli.required",
                "not given; gesture batch needs a manifest and an output folder: gesture batch MANIFEST.jsonl -o OUT "
                "(or gesture batch merge -o MERGED OUT...; see gesture batch --help)",
                {.field = o.manifest.empty() ? "manifest" : "--output"});
  }
  batch::BatchParams params;
  params.manifest_path = o.manifest;
  params.output_dir = o.output_dir;
  params.jobs = o.jobs;
  params.resume = !o.no_resume;
  params.verbose = o.verbose;
  batch::BatchReport report;
  try {
    params.shard = batch::ResolveShard(o.shard);
    report = batch::RunBatch(params);
  } catch (const Error& e) {
    if (e.id() == "batch.manifest" || e.id() == "batch.shard" || e.id() == "batch.params" || e.id() == "io.read" ||
        e.id() == "batch.locked") {
      throw ExitCode{2, "error: " + FlagWording(e)};
    }
    throw;
  }
  PrintTotals(report, o.output_dir);
  if (const int signo = InterruptSignal(); signo != 0) {
    throw ExitCode{128 + signo, std::string("batch: stopped by ") + (signo == SIGINT ? "SIGINT" : "SIGTERM") +
                                    "; the same command resumes (complete items are kept)"};
  }
  if (!report.AllPassed()) throw ExitCode{1, "batch: not every item passed; see " + o.output_dir + "/batch.json"};
}

void RunMergeCommand(const BatchOptions& o) {
  batch::BatchReport merged;
  try {
    merged = batch::MergeBatch(o.reports, o.merged_dir, !o.no_link);
  } catch (const Error& e) {
    if (e.id() == "batch.merge" || e.id() == "batch.report" || e.id() == "io.read") {
      throw ExitCode{2, "error: " + FlagWording(e)};
    }
    throw;
  }
  PrintTotals(merged, o.merged_dir);
  if (!merged.AllPassed()) throw ExitCode{1, "batch merge: not every item passed; see " + o.merged_dir + "/batch.json"};
}

void AddBatchOptions(CLI::App& command, BatchOptions& o) {
  command.description(
      "Render every item of a JSON Lines manifest (one render per line: id, text or timings, emotion, ...;\n"
      "docs/batch.md) into OUT/<id>/ and write OUT/batch.json. Items whose outputs are complete are skipped\n"
      "(resume). Exit status: 0 every item passed, 1 an item failed its timing check or errored, 2 bad input.");
  command.add_option("manifest", o.manifest, "Manifest (JSON Lines; blank lines and # comments are skipped)");
  command.add_option("-o,--output", o.output_dir, "Output folder: OUT/<id>/ per item and OUT/batch.json");
  AddNumber(command, "-j,--jobs", o.jobs, "Render processes, forked after speech + prediction", {1, 256});
  command.add_option("--shard", o.shard,
                     "Render only shard I of N (item k belongs to shard k mod N): I/N, or 'auto' for a Slurm job "
                     "array (SLURM_ARRAY_TASK_*) or a Kubernetes Indexed Job (JOB_COMPLETION_INDEX + "
                     "GESTURE_SHARD_COUNT)");
  command.add_flag("--no-resume", o.no_resume, "Render every item again, even those whose outputs are complete");
  command.add_flag("-v,--verbose", o.verbose, "Also print each render's own progress lines");

  // `o` lives as long as the app (AddCommand), and so as long as this callback.
  CLI::App* merge = command.add_subcommand(
      "merge",
      "Join shard reports (OUT folders or their batch.json) into MERGED/batch.json, items in manifest\n"
      "order, and hard-link (or copy) each item's folder into MERGED/<id>/. Exit status as for batch.");
  merge->add_option("-o,--output", o.merged_dir, "Merged folder")->required();
  merge->add_option("reports", o.reports, "Shard output folders (or batch.json files)")->required();
  merge->add_flag("--no-link", o.no_link, "Write MERGED/batch.json only; do not link the item folders");
  merge->callback([&o] { RunMergeCommand(o); });
  o.merge_command = merge;
}

// The batch command's callback also runs after `batch merge`, which has done the work by then.
void RunBatchOrMerge(const BatchOptions& o) {
  if (o.merge_command->parsed()) return;
  RunBatchCommand(o);
}

const Registrar kRegistrar(
    "batch", "render every item of a JSON Lines manifest (optionally one shard of it); `batch merge` joins shards",
    &AddBatchOptions, &RunBatchOrMerge);

}  // namespace
}  // namespace gesture::cli
