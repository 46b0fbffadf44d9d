// Module errors name their params field; the CLI's table (src/cli/flag_wording.cc, compiled in) prints the flag.
#include "cli/flag_wording.h"

#include <gtest/gtest.h>

namespace gesture::cli {
namespace {

TEST(FlagWordingTest, ATabledFieldBecomesItsFlag) {
  const Error e("render.params", "no output folder given", {.field = "output_dir"});
  EXPECT_EQ(std::string(e.what()), "[gesture.render.params] output_dir: no output folder given");
  EXPECT_EQ(FlagWording(e), "[gesture.render.params] --output: no output folder given");
  const Error in_flags = InFlagWording(e);
  EXPECT_EQ(in_flags.id(), "render.params");
  EXPECT_EQ(in_flags.message(), "no output folder given");
  EXPECT_EQ(in_flags.where().field, "--output");
}

TEST(FlagWordingTest, TheFileAndLineStay) {
  const Error e("regress.case", "the suite has no case 'x'", {.file = "suite.json", .field = "cases"});
  EXPECT_EQ(FlagWording(e), "[gesture.regress.case] suite.json: --case: the suite has no case 'x'");
}

// Only (id, field) pairs of the table: the same field name read from a file keeps its name.
TEST(FlagWordingTest, OtherErrorsAreUnchanged) {
  const Error manifest("batch.manifest", "expected a string", {.file = "m.jsonl", .line = 3, .field = "text"});
  EXPECT_EQ(FlagWording(manifest), manifest.what());
  const Error untabled("render.params", "x", {.field = "speech.voice"});
  EXPECT_EQ(FlagWording(untabled), untabled.what());
  EXPECT_EQ(FlagOfField("batch.params", "jobs"), "--jobs");
  EXPECT_EQ(FlagOfField("golden.params", "tolerance_ms"), "--tolerance-ms");
  EXPECT_EQ(FlagOfField("batch.params", "text"), "");
}

TEST(FlagWordingTest, EveryTabledFlagIsALongFlag) {
  for (const auto& [id, field] :
       std::vector<std::pair<std::string, std::string>>{{"render.params", "text"},
                                                        {"render.params", "audio_path"},
                                                        {"grid.params", "word_index"},
                                                        {"batch.shard", "shard"},
                                                        {"bench.params", "text"},
                                                        {"bench.section", "only"},
                                                        {"beat2.positive_classes", "positive_classes"},
                                                        {"train.device", "device"},
                                                        {"lint.usage", "animations_dir"},
                                                        {"predictor.threads", "threads"}}) {
    const std::string_view flag = FlagOfField(id, field);
    EXPECT_EQ(flag.substr(0, 2), "--") << id << " " << field;
  }
}

}  // namespace
}  // namespace gesture::cli
