// batch.json: one record per item (status, timing.json's summary, wall time, error) plus totals; reading it back,
// joining shard reports (`gesture batch merge`), and the resume check of a render folder. GL-free.
// Format: docs/batch.md.
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "batch/manifest.h"
#include "batch/shard.h"

namespace gesture::batch {

// Item statuses as written in batch.json.
inline constexpr const char* kPassed = "passed";                     // rendered; every stroke within lenient
inline constexpr const char* kFailedTiming = "failed_timing";        // rendered; a stroke missed the lenient band
inline constexpr const char* kError = "error";                       // not rendered: see "error"
inline constexpr const char* kSkippedComplete = "skipped_complete";  // resume: complete outputs found, not rerun

// The file a batch writes into each item folder after the pipeline committed its outputs: the item's settings
// (BatchItem::Spec) and the files the render wrote.
inline constexpr const char* kItemRecord = "batch_item.json";

struct ItemResult {
  int index = 0;
  std::string id;
  std::string status = kError;
  bool pass = false;      // passed, or skipped_complete whose timing summary passes
  nlohmann::json timing;  // timing.json's "summary" object, or null
  double wall_s = 0.0;
  std::string error;  // for status error (and stage: "prepare", "render", "worker")
};

struct BatchReport {
  std::string manifest;  // manifest path as given
  std::string manifest_fingerprint;
  int manifest_items = 0;
  std::optional<Shard> shard;            // the shard this run covered; empty for a merged report
  std::vector<std::string> merged_from;  // reports joined by merge
  std::vector<ItemResult> items;         // manifest order
  bool AllPassed() const;
};

nlohmann::json ItemResultToJson(const ItemResult& r);
// Throws Error "batch.report" naming `file` and the field.
ItemResult ItemResultFromJson(const nlohmann::json& j, const std::string& file);

nlohmann::json ReportToJson(const BatchReport& report);
BatchReport ReportFromJson(const nlohmann::json& j, const std::string& file);
// Reads DIR/batch.json (or the file itself when `path` names a .json file). Throws "io.read", "batch.report".
BatchReport ReadReport(const std::string& path);

// Joins shard reports of one manifest into one, items in manifest order. Throws Error "batch.merge" when the
// reports come from different manifests, a shard is missing or given twice, or an item is missing/duplicated.
BatchReport MergeReports(const std::vector<BatchReport>& shards, const std::vector<std::string>& sources);

// gesture batch merge: joins shard reports (folders holding batch.json, or batch.json files) into
// merged_dir/batch.json and, with link_items, gives merged_dir a folder per item: hard links to the shard folder's
// files (copies where linking fails, e.g. across filesystems); an item folder already at its place is left as is.
// Returns the merged report. Throws the errors of ReadReport and MergeReports, and "io.write".
BatchReport MergeBatch(const std::vector<std::string>& reports, const std::string& merged_dir, bool link_items = true);

// Resume: the item folder holds batch_item.json with the same settings, every file it lists, and timing.json.
// Returns the skipped_complete result (timing summary read back from timing.json), or nothing.
std::optional<ItemResult> CompleteResult(const BatchItem& item, const std::string& item_dir);

// Writes item_dir/batch_item.json (after the pipeline committed `files`).
void WriteItemRecord(const BatchItem& item, const std::string& item_dir, const std::vector<std::string>& files);

// One progress line: "passed   wave: 3 gestures, 2 tight, 1 lenient, 0 miss (2.1 s)".
std::string DescribeResult(const ItemResult& r);

}  // namespace gesture::batch
