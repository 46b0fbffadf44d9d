// Manifest parsing: defaults, path resolution, and errors that name the file, the line and the field.
#include "batch/manifest.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <vector>

#include "core/error.h"
#include "support/temp_dir.h"

namespace gesture::batch {
namespace {

// The Error a manifest text raises (fails the test when it parses).
Error ErrorOf(const std::string& text, const std::string& path = "m/renders.jsonl") {
  try {
    ParseManifest(text, path);
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "no error for: " << text;
  return Error("none", "");
}

TEST(ManifestTest, ParsesItemsWithDefaultsSkippingBlankLinesAndComments) {
  const Manifest m = ParseManifest(
      "# renders for the review\n"
      "{\"id\": \"wave\", \"text\": \"The huge wave.\", \"emotion\": \"happiness\"}\n"
      "\n"
      "   # indented comment\n"
      "{\"id\": \"calm-2\", \"text\": \"All calm.\", \"emotion\": \"sadness\", \"model\": \"baseline\","
      " \"quality\": \"draft\", \"size\": \"160x120\", \"camera\": \"front\", \"fps\": 25, \"lead_ms\": -60,"
      " \"video\": false, \"beats\": false}\r\n",
      "renders.jsonl");
  ASSERT_EQ(m.items.size(), 2u);
  const BatchItem& a = m.items[0];
  EXPECT_EQ(a.index, 0);
  EXPECT_EQ(a.line, 2);
  EXPECT_EQ(a.id, "wave");
  EXPECT_EQ(a.emotion, "joy");
  EXPECT_EQ(a.quality, "review");
  EXPECT_EQ(a.width, 640);
  EXPECT_EQ(a.height, 480);
  EXPECT_EQ(a.camera, "three_quarter");
  EXPECT_EQ(a.fps, 30.0);
  EXPECT_EQ(a.lead_ms, -80.0);
  EXPECT_TRUE(a.video);
  EXPECT_TRUE(a.beats);
  EXPECT_EQ(a.model, "");
  const BatchItem& b = m.items[1];
  EXPECT_EQ(b.index, 1);
  EXPECT_EQ(b.line, 5);
  EXPECT_EQ(b.model, "baseline");
  EXPECT_EQ(b.quality, "draft");
  EXPECT_EQ(b.width, 160);
  EXPECT_EQ(b.height, 120);
  EXPECT_EQ(b.camera, "front");
  EXPECT_EQ(b.fps, 25.0);
  EXPECT_EQ(b.lead_ms, -60.0);
  EXPECT_FALSE(b.video);
  EXPECT_FALSE(b.beats);
  EXPECT_EQ(b.Spec()["size"], "160x120");
  // "beats" is recorded only when off: a default item's record is what it was before the setting existed.
  EXPECT_FALSE(a.Spec().contains("beats"));
  EXPECT_EQ(b.Spec()["beats"], false);
  BatchItem with_beats = b;
  with_beats.beats = true;
  EXPECT_NE(with_beats.Spec(), b.Spec());
  EXPECT_EQ(a.Spec().size(), 13u);
  EXPECT_NE(a.Spec(), b.Spec());
  EXPECT_EQ(m.fingerprint.rfind("fnv1a64:", 0), 0u);
  EXPECT_EQ(m.fingerprint.size(), 8u + 16u);
}

TEST(ManifestTest, ResolvesRelativePathsAgainstTheManifestsFolder) {
  const std::string dir = testing::TempDir("batch");
  std::filesystem::create_directories(dir + "/data/model");
  testing::WriteBytes(dir + "/data/words.TextGrid", "x");
  testing::WriteBytes(dir + "/data/speech.wav", "x");
  testing::WriteBytes(dir + "/lib.json", "{}");
  testing::WriteBytes(dir + "/abs.json", "{}");
  const Manifest m = ParseManifest(
      "{\"id\": \"a\", \"timings\": \"data/words.TextGrid\", \"audio\": \"data/speech.wav\", \"emotion\": \"joy\","
      " \"mapping\": \"lib.json\", \"model\": \"data/model\"}\n"
      "{\"id\": \"b\", \"text\": \"Hi.\", \"emotion\": \"joy\", \"mapping\": \"" +
          dir + "/abs.json\"}\n",
      dir + "/renders.jsonl");
  EXPECT_EQ(m.items[0].timings, dir + "/data/words.TextGrid");
  EXPECT_EQ(m.items[0].audio, dir + "/data/speech.wav");
  EXPECT_EQ(m.items[0].mapping, dir + "/lib.json");
  EXPECT_EQ(m.items[0].model, dir + "/data/model");
  EXPECT_EQ(m.items[1].mapping, dir + "/abs.json");
}

TEST(ManifestTest, ErrorsNameFileLineAndField) {
  const std::string ok = "{\"id\": \"a\", \"text\": \"Hi.\", \"emotion\": \"joy\"}\n";
  struct Case {
    std::string text;
    int line;
    std::string field;
    std::string says;
  };
  const std::vector<Case> cases = {
      {ok + "# c\n{\"id\": \"b\", \"text\": \"Hi.\", \"emotion\": \"joy\", \"colour\": 1}\n", 3, "colour",
       "unknown field"},
      {ok + "{\"id\": \"a\", \"text\": \"Again.\", \"emotion\": \"joy\"}\n", 2, "id",
       "duplicate id 'a' (first used on line 1)"},
      {"{\"text\": \"Hi.\", \"emotion\": \"joy\"}\n", 1, "id", "missing"},
      {"{\"id\": \"../up\", \"text\": \"Hi.\", \"emotion\": \"joy\"}\n", 1, "id", "not safe as a folder name"},
      {"{\"id\": \"a b\", \"text\": \"Hi.\", \"emotion\": \"joy\"}\n", 1, "id", "not safe as a folder name"},
      {"{\"id\": 7, \"text\": \"Hi.\", \"emotion\": \"joy\"}\n", 1, "id", "expected a string, got number"},
      {"{\"id\": \"a\", \"emotion\": \"joy\"}\n", 1, "text", "give \"text\" or \"timings\""},
      {"{\"id\": \"a\", \"text\": \"Hi.\"}\n", 1, "emotion", "missing"},
      {"{\"id\": \"a\", \"text\": \"Hi.\", \"emotion\": \"glee\"}\n", 1, "emotion", "glee"},
      {"{\"id\": \"a\", \"text\": \"Hi.\", \"emotion\": \"joy\", \"quality\": \"best\"}\n", 1, "quality", "draft"},
      {"{\"id\": \"a\", \"text\": \"Hi.\", \"emotion\": \"joy\", \"size\": \"160x121\"}\n", 1, "size", "even"},
      {"{\"id\": \"a\", \"text\": \"Hi.\", \"emotion\": \"joy\", \"size\": \"big\"}\n", 1, "size", "WIDTHxHEIGHT"},
      {"{\"id\": \"a\", \"text\": \"Hi.\", \"emotion\": \"joy\", \"fps\": 0}\n", 1, "fps", "[1, 240]"},
      {"{\"id\": \"a\", \"text\": \"Hi.\", \"emotion\": \"joy\", \"fps\": \"30\"}\n", 1, "fps", "expected a number"},
      {"{\"id\": \"a\", \"text\": \"Hi.\", \"emotion\": \"joy\", \"video\": 1}\n", 1, "video", "true or false"},
      {"{\"id\": \"a\", \"text\": \"Hi.\", \"emotion\": \"joy\", \"beats\": \"off\"}\n", 1, "beats",
       "expected true or false, got string"},
      {ok + "{\"id\": \"b\", \"text\": \"Hi.\", \"emotion\": \"joy\", \"beats\": null}\n", 2, "beats",
       "expected true or false, got null"},
      {"{\"id\": \"a\", \"text\": \"Hi.\", \"emotion\": \"joy\", \"audio\": \"x.wav\"}\n", 1, "audio",
       "needs \"timings\""},
      {"{\"id\": \"a\", \"timings\": \"nope.TextGrid\", \"emotion\": \"joy\"}\n", 1, "timings",
       "file not found: m/nope.TextGrid"},
      {"{\"id\": \"a\", \"text\": \"Hi.\", \"emotion\": \"joy\", \"model\": \"no_model_dir\"}\n", 1, "model",
       "not found"},
      {"{\"id\": \"a\", \"text\": \"Hi.\", \"emotion\": \"joy\", \"mapping\": \"none.json\"}\n", 1, "mapping",
       "not found"},
  };
  for (const Case& c : cases) {
    const Error e = ErrorOf(c.text);
    EXPECT_EQ(e.id(), "batch.manifest") << c.text;
    EXPECT_EQ(e.where().file, "m/renders.jsonl") << c.text;
    EXPECT_EQ(e.where().line, c.line) << c.text;
    EXPECT_EQ(e.where().field, c.field) << c.text;
    EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("m/renders.jsonl:" + std::to_string(c.line) + ": " + c.field),
              std::string::npos)
        << e.what();
  }
}

TEST(ManifestTest, AnOverlongTextIsRefusedWhenTheManifestIsRead) {
  // a 200,000-word item used to be prepared (4.5 GB) before its render refused it
  std::string words;
  for (int i = 0; i < 10001; ++i) words += "word ";
  const Error e = ErrorOf("{\"id\": \"long\", \"text\": \"" + words + "\", \"emotion\": \"joy\"}\n");
  EXPECT_EQ(e.id(), "batch.manifest");
  EXPECT_EQ(e.where().line, 1);
  EXPECT_EQ(e.where().field, "text");
  EXPECT_NE(e.message().find("10001 words"), std::string::npos) << e.message();
}

TEST(ManifestTest, DuplicateKeysInAnItemAreRefused) {
  const Error e = ErrorOf("{\"id\": \"a\", \"text\": \"Hi.\", \"emotion\": \"joy\", \"emotion\": \"anger\"}\n");
  EXPECT_EQ(e.id(), "batch.manifest");
  EXPECT_EQ(e.where().line, 1);
  EXPECT_EQ(e.where().field, "emotion");
  EXPECT_NE(e.message().find("duplicate key \"emotion\""), std::string::npos) << e.message();
}

TEST(ManifestTest, TheUnknownFieldMessageListsEveryKey) {
  const Error e = ErrorOf("{\"id\": \"a\", \"text\": \"Hi.\", \"emotion\": \"joy\", \"beat\": false}\n");
  EXPECT_EQ(e.where().field, "beat");
  EXPECT_EQ(e.message(),
            "unknown field; expected one of audio, beats, camera, emotion, fps, id, lead_ms, mapping, model, quality, "
            "size, text, timings, video");
}

TEST(ManifestTest, RejectsLinesThatAreNotJsonObjectsAndEmptyManifests) {
  Error e = ErrorOf("{\"id\": \"a\", \"text\": \"Hi.\", \"emotion\": \"joy\"}\n{\"id\": \"b\",\n");
  EXPECT_EQ(e.where().line, 2);
  EXPECT_NE(std::string(e.what()).find("not valid JSON"), std::string::npos) << e.what();
  e = ErrorOf("[1, 2]\n");
  EXPECT_EQ(e.where().line, 1);
  EXPECT_NE(std::string(e.what()).find("expected a JSON object, got array"), std::string::npos) << e.what();
  e = ErrorOf("# only a comment\n\n");
  EXPECT_NE(std::string(e.what()).find("no items"), std::string::npos) << e.what();
}

// A line that is not JSON names the manifest line and the column on it, in the project's words: no
// "[json.exception...]" text of the JSON library reaches the user.
TEST(ManifestTest, InvalidJsonNamesLineAndColumnWithoutLibraryText) {
  const std::string good = "{\"id\": \"a\", \"text\": \"Hi.\", \"emotion\": \"joy\"}\n";
  struct Case {
    std::string line;
    int column;
  };
  for (const Case& c : std::vector<Case>{{"{\"id\": \"b\", \"text\": }", 21},
                                         {"not json at all", 2},  // nlohmann reads "no" before it knows
                                         {"   {\"id\": \"b\"", 14},
                                         {"{\"id\": \"b\"} trailing", 15}}) {
    const Error e = ErrorOf(good + "# comment\n\n" + c.line + "\n");
    EXPECT_EQ(e.id(), "batch.manifest");
    EXPECT_EQ(e.where().file, "m/renders.jsonl");
    EXPECT_EQ(e.where().line, 4) << c.line;
    EXPECT_EQ(e.where().column, c.column) << c.line << ": " << e.what();
    const std::string what = e.what();
    EXPECT_EQ(what.find("json.exception"), std::string::npos) << what;
    EXPECT_EQ(what.find("parse error at line"), std::string::npos) << what;
    EXPECT_NE(what.find("m/renders.jsonl:4:" + std::to_string(c.column) + ": not valid JSON"), std::string::npos)
        << what;
  }
  // A number too large for a double is refused with its place, not nlohmann's out_of_range text.
  const Error big = ErrorOf(good + "{\"id\": \"b\", \"text\": \"Hi.\", \"emotion\": \"joy\", \"fps\": 1e999}\n");
  EXPECT_EQ(big.where().line, 2);
  EXPECT_EQ(std::string(big.what()).find("json.exception"), std::string::npos) << big.what();
  EXPECT_NE(big.message().find("1e999"), std::string::npos) << big.what();
}

TEST(ManifestTest, SafeIds) {
  for (const char* id : {"a", "wave_01", "A.b-c", "0"}) EXPECT_TRUE(IsSafeId(id)) << id;
  for (const char* id : {"", ".", "..", ".hidden", "-x", "a/b", "a b", "a\\b", "\xC3\xA9"})
    EXPECT_FALSE(IsSafeId(id)) << id;
  EXPECT_FALSE(IsSafeId(std::string(101, 'a')));
  EXPECT_TRUE(IsSafeId(std::string(100, 'a')));
  EXPECT_FALSE(IsSafeId(std::string(10'000'000, 'a')));
}

TEST(ManifestTest, FingerprintIsFnv1a64) {
  EXPECT_EQ(Fingerprint(""), "fnv1a64:cbf29ce484222325");
  EXPECT_EQ(Fingerprint("a"), "fnv1a64:af63dc4c8601ec8c");
}

}  // namespace
}  // namespace gesture::batch
