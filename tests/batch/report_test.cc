// batch.json round trip, merging shard reports, and the resume check of an item folder.
#include "batch/report.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.h"
#include "core/file_util.h"
#include "report/test_timing.h"
#include "support/temp_dir.h"

namespace gesture::batch {
namespace {

namespace fs = std::filesystem;

ItemResult Item(int index, const std::string& status, bool pass) {
  ItemResult r;
  r.index = index;
  r.id = "item" + std::to_string(index);
  r.status = status;
  r.pass = pass;
  r.timing = {{"gestures", 2}, {"tight", 1}, {"lenient", 1}, {"miss", pass ? 0 : 1}, {"pass", pass}};
  r.wall_s = 1.25 + index;
  if (status == kError) {
    r.timing = nullptr;
    r.error = "prepare: broken";
  }
  return r;
}

// Shard `s` of `n` over `items` items, all passed.
BatchReport ShardReport(int s, int n, int items) {
  BatchReport r;
  r.manifest = "m.jsonl";
  r.manifest_fingerprint = "fnv1a64:0123456789abcdef";
  r.manifest_items = items;
  r.shard = Shard{s, n};
  for (int k = s; k < items; k += n) r.items.push_back(Item(k, kPassed, true));
  return r;
}

TEST(ReportTest, RoundTripsAndCountsTotals) {
  BatchReport r = ShardReport(0, 1, 0);
  r.manifest_items = 3;
  r.items = {Item(0, kPassed, true), Item(1, kFailedTiming, false), Item(2, kError, false)};
  const nlohmann::json j = ReportToJson(r);
  EXPECT_EQ(j["totals"]["items"], 3);
  EXPECT_EQ(j["totals"]["passed"], 1);
  EXPECT_EQ(j["totals"]["failed_timing"], 1);
  EXPECT_EQ(j["totals"]["error"], 1);
  EXPECT_EQ(j["totals"]["gestures"], 4);
  EXPECT_EQ(j["totals"]["miss"], 1);
  EXPECT_FALSE(j["totals"]["all_passed"].get<bool>());
  EXPECT_EQ(j["items"][2]["error"], "prepare: broken");
  EXPECT_FALSE(j["items"][0].contains("error"));
  EXPECT_EQ(j["shard"]["count"], 1);
  const BatchReport back = ReportFromJson(j, "batch.json");
  EXPECT_EQ(ReportToJson(back), j);
  nlohmann::json bad = j;
  bad["items"][1]["status"] = "fine";
  try {
    ReportFromJson(bad, "out/batch.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "batch.report");
    EXPECT_NE(std::string(e.what()).find("out/batch.json: items[\"item1\"].status"), std::string::npos) << e.what();
  }
}

TEST(ReportTest, MergeListsEveryItemInManifestOrder) {
  const BatchReport merged =
      MergeReports({ShardReport(2, 3, 7), ShardReport(0, 3, 7), ShardReport(1, 3, 7)}, {"s2", "s0", "s1"});
  ASSERT_EQ(merged.items.size(), 7u);
  for (int k = 0; k < 7; ++k) EXPECT_EQ(merged.items[static_cast<size_t>(k)].index, k);
  EXPECT_FALSE(merged.shard.has_value());
  EXPECT_EQ(merged.merged_from, (std::vector<std::string>{"s2", "s0", "s1"}));
  EXPECT_TRUE(merged.AllPassed());
}

TEST(ReportTest, MergeRefusesMissingDuplicateOrForeignShards) {
  auto merge_error = [](const std::vector<BatchReport>& parts) -> std::string {
    try {
      MergeReports(parts, {"a", "b", "c"});
    } catch (const Error& e) {
      EXPECT_EQ(e.id(), "batch.merge");
      return e.what();
    }
    ADD_FAILURE() << "merged";
    return "";
  };
  EXPECT_NE(merge_error({ShardReport(0, 3, 7), ShardReport(2, 3, 7)}).find("missing shards: 1/3"), std::string::npos);
  EXPECT_NE(merge_error({ShardReport(0, 2, 7), ShardReport(0, 2, 7)}).find("given twice"), std::string::npos);
  EXPECT_NE(merge_error({ShardReport(0, 2, 7), ShardReport(1, 3, 7)}).find("shards"), std::string::npos);
  BatchReport other = ShardReport(1, 2, 7);
  other.manifest_fingerprint = "fnv1a64:ffffffffffffffff";
  EXPECT_NE(merge_error({ShardReport(0, 2, 7), other}).find("different manifest"), std::string::npos);
}

TEST(ReportTest, ResumeNeedsTheRecordItsFilesAndTheSameSettings) {
  const std::string dir = testing::TempDir("batch");
  BatchItem item;
  item.index = 4;
  item.id = "wave";
  item.text = "The wave.";
  item.emotion = "joy";
  EXPECT_FALSE(CompleteResult(item, dir));  // empty folder
  WriteFileAtomic(dir + "/timing.json", report::fixture::ThreeGestures().dump(2));
  testing::WriteBytes(dir + "/speech.wav", "RIFF");
  EXPECT_FALSE(CompleteResult(item, dir));  // no record: the batch never finished this item
  WriteItemRecord(item, dir, {"speech.wav", "timing.json"});
  std::optional<ItemResult> r = CompleteResult(item, dir);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, kSkippedComplete);
  EXPECT_EQ(r->index, 4);
  EXPECT_TRUE(r->pass);
  EXPECT_EQ(r->timing["gestures"], 3);
  // A timing.json its reader refuses (here: no bands) is not a finished render.
  WriteFileAtomic(dir + "/timing.json", R"({"gestures": [], "summary": {"gestures": 0, "pass": true}})");
  EXPECT_FALSE(CompleteResult(item, dir));
  WriteFileAtomic(dir + "/timing.json", report::fixture::ThreeGestures().dump(2));
  BatchItem changed = item;
  changed.fps = 25.0;
  EXPECT_FALSE(CompleteResult(changed, dir));  // settings changed: render again
  changed = item;
  changed.beats = false;
  EXPECT_FALSE(CompleteResult(changed, dir)) << "rendered with beats, asked without";
  fs::remove(dir + "/speech.wav");
  EXPECT_FALSE(CompleteResult(item, dir));  // a listed file is missing
}

// An item record cut short (kill -9 or a full disk while it was written) or otherwise not what the batch
// writes means "not done": the item renders again, nothing is thrown.
TEST(ReportTest, ADamagedItemRecordIsNotDone) {
  const std::string dir = testing::TempDir("batch");
  BatchItem item;
  item.id = "wave";
  item.text = "The wave.";
  item.emotion = "joy";
  WriteFileAtomic(dir + "/timing.json", report::fixture::ThreeGestures().dump(2));
  testing::WriteBytes(dir + "/speech.wav", "RIFF");
  WriteItemRecord(item, dir, {"speech.wav", "timing.json"});
  ASSERT_TRUE(CompleteResult(item, dir));
  const std::string record = ReadFile(dir + "/" + kItemRecord);
  for (const std::string& damaged :
       {record.substr(0, record.size() / 2), std::string(), std::string("\0\0\0\0", 4), std::string("[1, 2]"),
        std::string(R"({"spec": 1, "files": []})"), nlohmann::json({{"spec", item.Spec()}, {"files", {1}}}).dump(),
        nlohmann::json({{"spec", item.Spec()}, {"files", "speech.wav"}}).dump(),
        nlohmann::json({{"spec", item.Spec()}}).dump()}) {
    testing::WriteBytes(dir + "/" + kItemRecord, damaged);
    EXPECT_FALSE(CompleteResult(item, dir)) << damaged;
  }
}

// Every way a batch.json given to merge can be wrong is Error "batch.report" naming the file and the field, never
// a JSON library message (a "format" of another type, a huge index, a timing that totals cannot sum).
TEST(ReportTest, ABadReportIsAProjectErrorNamingItsFile) {
  const std::string dir = testing::TempDir("batch");
  const nlohmann::json good = ReportToJson(ShardReport(0, 1, 2));
  auto error_of = [&](const std::string& text) -> Error {
    testing::WriteBytes(dir + "/batch.json", text);
    try {
      ReadReport(dir);
    } catch (const Error& e) {
      EXPECT_EQ(e.id(), "batch.report") << e.what();
      EXPECT_EQ(e.where().file, dir + "/batch.json") << e.what();
      EXPECT_EQ(std::string(e.what()).find("json.exception"), std::string::npos) << e.what();
      return e;
    }
    ADD_FAILURE() << "read: " << text;
    return Error("none", "");
  };
  const std::string text = good.dump(2);
  EXPECT_GT(error_of(text.substr(0, text.size() / 2)).where().line, 1);  // cut short: where it ends
  nlohmann::json bad = good;
  bad["format"] = 1;
  EXPECT_EQ(error_of(bad.dump()).where().field, "format");
  bad = good;
  bad["version"] = "1";
  EXPECT_EQ(error_of(bad.dump()).where().field, "version");
  bad = good;
  bad["manifest_items"] = 4294967297u;
  EXPECT_EQ(error_of(bad.dump()).where().field, "manifest_items");
  bad = good;
  bad["items"][1]["index"] = 4294967297u;
  EXPECT_EQ(error_of(bad.dump()).where().field, "items[\"item1\"].index");
  bad = good;
  bad["items"][0]["timing"] = "fast";
  EXPECT_EQ(error_of(bad.dump()).where().field, "items[\"item0\"].timing");
  bad = good;
  bad["items"][0]["timing"]["gestures"] = "2";
  EXPECT_EQ(error_of(bad.dump()).where().field, "items[\"item0\"].timing.gestures");
  bad = good;
  bad["shard"]["count"] = -1;
  EXPECT_EQ(error_of(bad.dump()).where().field, "shard.count");
}

TEST(ReportTest, MergeBatchLinksItemFoldersAndWritesTheMergedReport) {
  const std::string root = testing::TempDir("batch");
  for (int s = 0; s < 2; ++s) {
    const std::string out = root + "/shard" + std::to_string(s);
    const BatchReport r = ShardReport(s, 2, 3);
    for (const ItemResult& item : r.items) {
      fs::create_directories(out + "/" + item.id);
      testing::WriteBytes(out + "/" + item.id + "/timing.json", item.id);
    }
    WriteFileAtomic(out + "/batch.json", ReportToJson(r).dump(2));
  }
  const BatchReport merged = MergeBatch({root + "/shard0", root + "/shard1/batch.json"}, root + "/all");
  EXPECT_EQ(merged.items.size(), 3u);
  const BatchReport read = ReadReport(root + "/all");
  ASSERT_EQ(read.items.size(), 3u);
  EXPECT_EQ(read.items[1].id, "item1");
  for (const char* id : {"item0", "item1", "item2"}) {
    EXPECT_EQ(ReadFile(root + "/all/" + id + "/timing.json"), id);
  }
}

}  // namespace
}  // namespace gesture::batch
