#include "studio/render_request.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/paths.h"
#include "support/error_id.h"
#include "support/temp_dir.h"

namespace gesture::studio {
namespace {

using nlohmann::json;

std::string FieldOf(const json& body, const PathPolicy& paths) {
  try {
    ParseRenderRequest(body, paths);
  } catch (const Error& e) {
    return e.id() + " " + e.where().field;
  }
  return "(no error)";
}

TEST(RenderRequestTest, ParsesEveryFieldAndKeepsDefaults) {
  const PathPolicy paths({DataRoot()});
  const RenderRequest plain = ParseRenderRequest({{"text", "Hello there."}}, paths);
  EXPECT_EQ(plain.kind, JobKind::kRender);
  EXPECT_EQ(plain.emotion, Emotion::kNeutral);
  EXPECT_EQ(plain.quality, "draft");
  EXPECT_EQ(plain.width, 320);
  EXPECT_FALSE(plain.intensity);
  const RenderRequest full = ParseRenderRequest({{"kind", "compare"},
                                                 {"text", "Hello there."},
                                                 {"emotion", "happiness"},
                                                 {"intensity", 0.9},
                                                 {"model", "baseline"},
                                                 {"mapping", "animations/library.json"},
                                                 {"mapping_b", "animations/library.json"},
                                                 {"quality", "review"},
                                                 {"size", "640x480"},
                                                 {"beats", false}},
                                                paths);
  EXPECT_EQ(full.kind, JobKind::kCompare);
  EXPECT_EQ(full.emotion, Emotion::kJoy);
  EXPECT_DOUBLE_EQ(*full.intensity, 0.9);
  EXPECT_EQ(full.model, "baseline");
  EXPECT_EQ(full.mapping_b, full.mapping);
  EXPECT_EQ(full.width, 640);
  EXPECT_FALSE(full.beats);
  const json back = RenderRequestToJson(full);
  EXPECT_EQ(back["emotion"], "joy");
  EXPECT_EQ(back["size"], "640x480");
  const pipeline::RenderJob job = ToRenderJob(full, "/tmp/x");
  EXPECT_EQ(job.output_dir, "/tmp/x");
  EXPECT_EQ(job.render.height, 480);
  EXPECT_FALSE(job.progress);
}

TEST(RenderRequestTest, NamesTheFieldOfEachProblem) {
  const PathPolicy paths({DataRoot()});
  EXPECT_EQ(FieldOf(json::array(), paths), "studio.request ");
  EXPECT_EQ(FieldOf({{"emotion", "joy"}}, paths), "studio.request text");
  EXPECT_EQ(FieldOf({{"text", "  "}}, paths), "studio.request text");
  EXPECT_EQ(FieldOf({{"text", std::string(kMaxTextBytes + 1, 'a')}}, paths), "studio.request text");
  EXPECT_EQ(FieldOf({{"text", 5}}, paths), "studio.request text");
  EXPECT_EQ(FieldOf({{"text", "Hi."}, {"emotion", "glee"}}, paths), "studio.request emotion");
  EXPECT_EQ(FieldOf({{"text", "Hi."}, {"intensity", 1.5}}, paths), "studio.request intensity");
  EXPECT_EQ(FieldOf({{"text", "Hi."}, {"quality", "ultra"}}, paths), "studio.request quality");
  EXPECT_EQ(FieldOf({{"text", "Hi."}, {"size", "641x480"}}, paths), "studio.request size");
  EXPECT_EQ(FieldOf({{"text", "Hi."}, {"size", "big"}}, paths), "studio.request size");
  EXPECT_EQ(FieldOf({{"text", "Hi."}, {"video", "yes"}}, paths), "studio.request video");
  EXPECT_EQ(FieldOf({{"text", "Hi."}, {"kind", "movie"}}, paths), "studio.request kind");
  EXPECT_EQ(FieldOf({{"text", "Hi."}, {"kind", "compare"}}, paths), "studio.request mapping_b");
  EXPECT_EQ(FieldOf({{"text", "Hi."}, {"kind", "grid"}, {"video", false}}, paths), "studio.request video");
  EXPECT_EQ(FieldOf({{"text", "Hi."}, {"colour", "red"}}, paths), "studio.request colour");
  EXPECT_EQ(FieldOf({{"text", "Hi."}, {"emotions", {"joy"}}}, paths), "studio.request emotions");
  EXPECT_EQ(FieldOf({{"text", "Hi."}, {"kind", "grid"}, {"emotions", {"joy", "glee"}}}, paths),
            "studio.request emotions[1]");
  EXPECT_EQ(
      ParseRenderRequest({{"text", "Hi."}, {"kind", "grid"}, {"emotions", {"joy", "anger"}}}, paths).grid_emotions,
      (std::vector<Emotion>{Emotion::kJoy, Emotion::kAnger}));
  EXPECT_EQ(FieldOf({{"text", "Hi."}, {"mapping", "/etc/passwd"}}, paths), "studio.path mapping");
  EXPECT_EQ(FieldOf({{"text", "Hi."}, {"model", "../../etc"}}, paths), "studio.path model");
}

}  // namespace
}  // namespace gesture::studio
