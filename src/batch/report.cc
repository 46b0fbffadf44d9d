#include "batch/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "core/error.h"
#include "core/file_util.h"
#include "core/format.h"
#include "core/json_util.h"
#include "report/timing_report.h"

namespace gesture::batch {
namespace {

namespace fs = std::filesystem;

double Round3(double v) { return std::round(v * 1000.0) / 1000.0; }

[[noreturn]] void Bad(const std::string& file, const std::string& field, const std::string& message) {
  throw Error("batch.report", message, {.file = file, .field = field});
}

const nlohmann::json& Need(const nlohmann::json& j, const char* key, nlohmann::json::value_t type,
                           const std::string& file, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) Bad(file, where + key, "missing");
  const auto& v = j.at(key);
  const bool ok = type == nlohmann::json::value_t::number_integer ? v.is_number_integer()
                  : type == nlohmann::json::value_t::number_float ? v.is_number()
                                                                  : v.type() == type;
  if (!ok) Bad(file, where + key, std::string("unexpected type ") + v.type_name());
  return v;
}

nlohmann::json ShardToJson(const Shard& s) { return {{"index", s.index}, {"count", s.count}}; }

// An integer field in [0, max]: a number above INT_MAX is refused, not wrapped.
int NeedCount(const nlohmann::json& j, const char* key, const std::string& file, const std::string& where,
              int max = kMaxManifestItems) {
  return JsonInt(Need(j, key, nlohmann::json::value_t::number_integer, file, where), 0, max, "batch.report",
                 {.file = file, .field = where + key});
}

Shard ShardFromJson(const nlohmann::json& j, const std::string& file) {
  Shard s;
  s.index = NeedCount(j, "index", file, "shard.");
  s.count = NeedCount(j, "count", file, "shard.");
  if (s.count < 1 || s.index < 0 || s.index >= s.count) Bad(file, "shard", "index must be in [0, count)");
  return s;
}

}  // namespace

bool BatchReport::AllPassed() const {
  return std::all_of(items.begin(), items.end(), [](const ItemResult& r) { return r.pass; });
}

nlohmann::json ItemResultToJson(const ItemResult& r) {
  nlohmann::json j = {{"index", r.index}, {"id", r.id},         {"status", r.status},
                      {"pass", r.pass},   {"timing", r.timing}, {"wall_s", Round3(r.wall_s)}};
  if (!r.error.empty()) j["error"] = r.error;
  return j;
}

ItemResult ItemResultFromJson(const nlohmann::json& j, const std::string& file) {
  using T = nlohmann::json::value_t;
  ItemResult r;
  const std::string at = "items[" + (j.is_object() && j.contains("id") ? j["id"].dump() : std::string("?")) + "].";
  r.index = NeedCount(j, "index", file, at);
  r.id = Need(j, "id", T::string, file, at).get<std::string>();
  r.status = Need(j, "status", T::string, file, at).get<std::string>();
  if (r.status != kPassed && r.status != kFailedTiming && r.status != kError && r.status != kSkippedComplete) {
    Bad(file, at + "status", "unknown status '" + r.status + "'");
  }
  r.pass = Need(j, "pass", T::boolean, file, at).get<bool>();
  if (!j.contains("timing")) Bad(file, at + "timing", "missing");
  r.timing = j.at("timing");
  // totals and progress lines sum its counts: an object of integer counts, or null
  if (!r.timing.is_null() && !r.timing.is_object()) Bad(file, at + "timing", "expected an object or null");
  for (const char* count : {"gestures", "tight", "lenient", "miss"}) {
    if (r.timing.is_object() && r.timing.contains(count)) NeedCount(r.timing, count, file, at + "timing.");
  }
  r.wall_s = Need(j, "wall_s", T::number_float, file, at).get<double>();
  if (j.contains("error")) r.error = Need(j, "error", T::string, file, at).get<std::string>();
  return r;
}

nlohmann::json ReportToJson(const BatchReport& report) {
  nlohmann::json items = nlohmann::json::array();
  int passed = 0, failed = 0, errors = 0, skipped = 0, gestures = 0, tight = 0, lenient = 0, miss = 0;
  double wall = 0.0;
  for (const ItemResult& r : report.items) {
    items.push_back(ItemResultToJson(r));
    passed += r.status == kPassed;
    failed += r.status == kFailedTiming;
    errors += r.status == kError;
    skipped += r.status == kSkippedComplete;
    wall += r.wall_s;
    if (r.timing.is_object()) {
      gestures += r.timing.value("gestures", 0);
      tight += r.timing.value("tight", 0);
      lenient += r.timing.value("lenient", 0);
      miss += r.timing.value("miss", 0);
    }
  }
  nlohmann::json j = {{"format", "gesture-batch-report"},
                      {"version", 1},
                      {"manifest", report.manifest},
                      {"manifest_fingerprint", report.manifest_fingerprint},
                      {"manifest_items", report.manifest_items},
                      {"shard", report.shard ? ShardToJson(*report.shard) : nlohmann::json()},
                      {"items", std::move(items)},
                      {"totals",
                       {{"items", report.items.size()},
                        {"passed", passed},
                        {"failed_timing", failed},
                        {"error", errors},
                        {"skipped_complete", skipped},
                        {"all_passed", report.AllPassed()},
                        {"gestures", gestures},
                        {"tight", tight},
                        {"lenient", lenient},
                        {"miss", miss},
                        {"wall_s", Round3(wall)}}}};
  if (!report.merged_from.empty()) j["merged_from"] = report.merged_from;
  return j;
}

BatchReport ReportFromJson(const nlohmann::json& j, const std::string& file) {
  using T = nlohmann::json::value_t;
  if (!j.is_object() || !j.contains("format") || j["format"] != "gesture-batch-report") {
    Bad(file, "format", "not a batch report (expected \"format\": \"gesture-batch-report\")");
  }
  if (Need(j, "version", T::number_integer, file, "") != 1) Bad(file, "version", "expected version 1");
  BatchReport report;
  report.manifest = Need(j, "manifest", T::string, file, "").get<std::string>();
  report.manifest_fingerprint = Need(j, "manifest_fingerprint", T::string, file, "").get<std::string>();
  report.manifest_items = NeedCount(j, "manifest_items", file, "");
  if (!j.contains("shard")) Bad(file, "shard", "missing");
  if (!j["shard"].is_null()) report.shard = ShardFromJson(j["shard"], file);
  const nlohmann::json& items = Need(j, "items", T::array, file, "");
  if (items.size() > static_cast<size_t>(kMaxManifestItems)) {
    Bad(file, "items", "more than " + std::to_string(kMaxManifestItems) + " items (a manifest's limit)");
  }
  for (const auto& item : items) report.items.push_back(ItemResultFromJson(item, file));
  if (j.contains("merged_from")) {
    for (const auto& s : Need(j, "merged_from", T::array, file, "")) {
      if (!s.is_string()) Bad(file, "merged_from", "expected strings");
      report.merged_from.push_back(s.get<std::string>());
    }
  }
  return report;
}

BatchReport ReadReport(const std::string& path) {
  const std::string file = fs::is_directory(path) ? (fs::path(path) / "batch.json").string() : path;
  const std::string text = ReadFile(file);
  return ReportFromJson(ParseJsonText(text, file, "batch.report"), file);
}

BatchReport MergeReports(const std::vector<BatchReport>& shards, const std::vector<std::string>& sources) {
  if (shards.empty()) throw Error("batch.merge", "no reports to merge");
  auto source = [&](size_t i) { return i < sources.size() ? sources[i] : "report " + std::to_string(i); };
  const BatchReport& first = shards.front();
  BatchReport merged;
  merged.manifest = first.manifest;
  merged.manifest_fingerprint = first.manifest_fingerprint;
  merged.manifest_items = first.manifest_items;
  std::map<int, const ItemResult*> by_index;
  std::map<int, std::string> shard_source;  // shard index -> source (merged reports contribute no shard)
  int shard_count = 0;
  for (size_t i = 0; i < shards.size(); ++i) {
    const BatchReport& r = shards[i];
    if (r.manifest_fingerprint != first.manifest_fingerprint || r.manifest_items != first.manifest_items) {
      throw Error("batch.merge", source(i) + " comes from a different manifest (" + r.manifest + ", " +
                                     r.manifest_fingerprint + ") than " + source(0) + " (" + first.manifest + ", " +
                                     first.manifest_fingerprint + ")");
    }
    if (r.shard) {
      if (shard_count != 0 && r.shard->count != shard_count) {
        throw Error("batch.merge", source(i) + " is shard " + r.shard->Name() + " but earlier reports were cut into " +
                                       std::to_string(shard_count) + " shards");
      }
      shard_count = r.shard->count;
      if (const auto it = shard_source.find(r.shard->index); it != shard_source.end()) {
        throw Error("batch.merge", "shard " + r.shard->Name() + " is given twice: " + it->second + " and " + source(i));
      }
      shard_source[r.shard->index] = source(i);
    }
    for (const ItemResult& item : r.items) {
      if (item.index < 0 || item.index >= r.manifest_items) {
        throw Error("batch.merge", source(i) + ": item '" + item.id + "' has index " + std::to_string(item.index) +
                                       " outside the manifest's " + std::to_string(r.manifest_items) + " items");
      }
      if (const auto it = by_index.find(item.index); it != by_index.end()) {
        throw Error("batch.merge", "item " + std::to_string(item.index) + " ('" + item.id +
                                       "') is in more than one "
                                       "report (again in " +
                                       source(i) + ")");
      }
      by_index[item.index] = &item;
    }
    merged.merged_from.push_back(source(i));
  }
  for (int k = 0; k < merged.manifest_items; ++k) {
    if (!by_index.count(k)) {
      std::string missing;
      for (int s = 0; s < shard_count; ++s) {
        if (!shard_source.count(s))
          missing += (missing.empty() ? "" : ", ") + std::to_string(s) + "/" + std::to_string(shard_count);
      }
      throw Error("batch.merge", "item " + std::to_string(k) + " of " + first.manifest + " is in none of the reports" +
                                     (missing.empty() ? std::string() : " (missing shards: " + missing + ")"));
    }
    merged.items.push_back(*by_index[k]);
  }
  return merged;
}

std::optional<ItemResult> CompleteResult(const BatchItem& item, const std::string& item_dir) {
  const fs::path dir(item_dir);
  std::error_code ec;
  if (!fs::is_regular_file(dir / kItemRecord, ec) || !fs::is_regular_file(dir / "timing.json", ec)) return {};
  try {
    // written by us, but a kill -9 or a full disk can leave it damaged: then the item is simply not done
    const std::string record_file = (dir / kItemRecord).string();
    const nlohmann::json record = ParseJsonText(ReadFile(record_file), record_file, "batch.report");
    if (!record.is_object() || !record.contains("spec") || record["spec"] != item.Spec()) return {};
    if (!record.contains("files") || !record["files"].is_array()) return {};
    for (const auto& name : record["files"]) {
      if (!name.is_string() || !fs::is_regular_file(dir / name.get<std::string>(), ec)) return {};
    }
    const report::TimingReport timing = report::ReadTimingReport((dir / "timing.json").string());
    ItemResult r;
    r.index = item.index;
    r.id = item.id;
    r.status = kSkippedComplete;
    r.timing = report::TimingReportToJson(timing)["summary"];
    r.pass = timing.summary.pass;
    return r;
  } catch (const std::exception&) {
    return {};  // unreadable or from another version: render it again
  }
}

void WriteItemRecord(const BatchItem& item, const std::string& item_dir, const std::vector<std::string>& files) {
  const nlohmann::json record = {{"spec", item.Spec()}, {"files", files}};
  WriteFileAtomic((fs::path(item_dir) / kItemRecord).string(), record.dump(2) + "\n");
}

std::string DescribeResult(const ItemResult& r) {
  char buf[256];
  if (r.timing.is_object()) {
    std::snprintf(buf, sizeof buf, "%d gestures, %d tight, %d lenient, %d miss", r.timing.value("gestures", 0),
                  r.timing.value("tight", 0), r.timing.value("lenient", 0), r.timing.value("miss", 0));
  } else {
    buf[0] = '\0';
  }
  std::string out = r.status + " " + r.id + ": " + (r.error.empty() ? std::string(buf) : r.error);
  return out + " (" + FormatFixed(r.wall_s, 1) + " s)";
}

}  // namespace gesture::batch

namespace gesture::batch {

BatchReport MergeBatch(const std::vector<std::string>& reports, const std::string& merged_dir, bool link_items) {
  namespace fs = std::filesystem;
  std::vector<BatchReport> parts;
  std::vector<fs::path> dirs;
  for (const std::string& r : reports) {
    parts.push_back(ReadReport(r));
    dirs.push_back(fs::is_directory(r) ? fs::path(r) : fs::path(r).parent_path());
  }
  BatchReport merged = MergeReports(parts, reports);
  std::error_code ec;
  fs::create_directories(merged_dir, ec);
  if (ec) throw Error("io.write", "cannot create folder: " + ec.message(), {.file = merged_dir});
  if (link_items) {
    for (size_t i = 0; i < parts.size(); ++i) {
      for (const ItemResult& item : parts[i].items) {
        const fs::path from = dirs[i] / item.id;
        const fs::path to = fs::path(merged_dir) / item.id;
        if (!fs::is_directory(from, ec)) continue;  // an item that failed before writing anything
        if (fs::exists(to, ec) && fs::equivalent(from, to, ec)) continue;
        fs::remove_all(to, ec);
        fs::create_directories(to, ec);
        for (const fs::directory_entry& e : fs::directory_iterator(from)) {
          if (!e.is_regular_file()) continue;  // staging folders of running or killed renders
          const fs::path target = to / e.path().filename();
          fs::create_hard_link(e.path(), target, ec);
          if (ec) {
            ec.clear();
            fs::copy_file(e.path(), target, fs::copy_options::overwrite_existing, ec);
          }
          if (ec)
            throw Error("io.write", "cannot link or copy " + e.path().string() + ": " + ec.message(),
                        {.file = target.string()});
        }
      }
    }
  }
  WriteFileAtomic((fs::path(merged_dir) / "batch.json").string(), ReportToJson(merged).dump(2) + "\n");
  return merged;
}

}  // namespace gesture::batch
