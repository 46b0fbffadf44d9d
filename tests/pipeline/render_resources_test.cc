// Shared render resources: hits on a second use, reloads and recalibration after a file changed, the same outputs
// with and without them, and two threads at once. On the shipped robot and library with the lexical baseline.
#include "pipeline/render_resources.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <thread>

#include "core/file_util.h"
#include "core/paths.h"
#include "image/image.h"
#include "render/renderer.h"
#include "sim/sim.h"
#include "support/temp_dir.h"

namespace gesture::pipeline {
namespace {

namespace fs = std::filesystem;

const std::string kScene = std::string(GESTURE_SOURCE_ROOT) + "/robots/haru/scene.xml";
const std::string kUrdf = std::string(GESTURE_SOURCE_ROOT) + "/robots/haru/haru.urdf";

RenderJob SmallJob(const std::string& out, bool video = false) {
  RenderJob job;
  job.text = video ? "The huge wave crashed." : "The huge wave crashed on the tiny boat near the harbour.";
  job.emotion = Emotion::kJoy;
  job.model = "baseline";
  job.video = video;
  job.render.width = 160;
  job.render.height = 120;
  job.render.quality = render::Quality::kDraft;
  job.progress = false;
  job.output_dir = out;
  return job;
}

// A copy of the shipped animations/ folder, for edits.
std::string CopyOfAnimations(const std::string& dir) {
  fs::copy(std::string(GESTURE_SOURCE_ROOT) + "/animations", dir + "/animations", fs::copy_options::recursive);
  return dir + "/animations/library.json";
}

// Scales one clip's first track (its motion, so its lag, changes) and moves its modification time on, so a
// rewrite within the file system's time resolution still counts.
void EditClip(const std::string& path, double scale) {
  nlohmann::json clip = nlohmann::json::parse(ReadFile(path));
  for (nlohmann::json& key : clip["tracks"][0]["keys"]) key["value"] = key["value"].get<double>() * scale;
  const fs::file_time_type before = fs::last_write_time(path);
  WriteFileAtomic(path, clip.dump(2) + "\n");
  fs::last_write_time(path, before + std::chrono::seconds(2));
}

void ExpectSameFile(const std::string& a, const std::string& b) {
  ASSERT_TRUE(fs::exists(a)) << a;
  ASSERT_TRUE(fs::exists(b)) << b;
  EXPECT_TRUE(ReadFile(a) == ReadFile(b)) << a << " differs from " << b;
}

TEST(RenderResourcesTest, SecondUseIsAHitAndHandsOutTheSameObjects) {
  RenderResources resources;
  const auto model = resources.Model(kScene);
  const auto library = resources.LibraryFor({.urdf_path = kUrdf});
  const auto predictor = resources.PredictorFor("baseline");
  EXPECT_EQ(resources.Model(kScene), model);
  EXPECT_EQ(resources.LibraryFor({.urdf_path = kUrdf}), library);
  EXPECT_EQ(resources.PredictorFor("baseline"), predictor);
  const RenderResourcesStats stats = resources.stats();
  EXPECT_EQ(stats.models.misses, 1);
  EXPECT_EQ(stats.models.hits, 1);
  EXPECT_EQ(stats.libraries.misses, 1);
  EXPECT_EQ(stats.libraries.hits, 1);
  EXPECT_EQ(stats.predictors.misses, 1);
  EXPECT_EQ(stats.predictors.hits, 1);
  EXPECT_GT(stats.load_seconds, 0.0);
  EXPECT_EQ(predictor->name(), "lexical-baseline");
  EXPECT_NE(DescribeResourcesStats(stats).find("3 hits, 3 misses"), std::string::npos) << DescribeResourcesStats(stats);
}

TEST(RenderResourcesTest, ReloadsTheLibraryAfterAClipFileIsRewritten) {
  const std::string dir = testing::TempDir("resources");
  const std::string index = CopyOfAnimations(dir);
  RenderResources resources;
  const auto before = resources.LibraryFor({.index_path = index, .urdf_path = kUrdf});
  EXPECT_EQ(resources.LibraryFor({.index_path = index, .urdf_path = kUrdf}), before);
  EditClip(dir + "/animations/joy_high.json", 0.8);
  const auto after = resources.LibraryFor({.index_path = index, .urdf_path = kUrdf});
  EXPECT_NE(after, before);
  EXPECT_EQ(resources.stats().libraries.misses, 2);
  EXPECT_EQ(resources.stats().libraries.hits, 1);
  // The old library is untouched (renders still holding it keep what they loaded).
  auto first_value = [](const animation::Library& lib) {
    for (const animation::ClipPtr& clip : lib.all_clips())
      if (clip->name() == "joy_high") return clip->tracks()[0].keys[1].value;
    return 0.0;
  };
  EXPECT_DOUBLE_EQ(first_value(*after), 0.8 * first_value(*before));
  // Touching the URDF reloads too.
  const std::string urdf = dir + "/haru.urdf";
  fs::copy_file(kUrdf, urdf);
  const auto with_copy = resources.LibraryFor({.index_path = index, .urdf_path = urdf});
  fs::last_write_time(urdf, fs::last_write_time(urdf) + std::chrono::seconds(2));
  EXPECT_NE(resources.LibraryFor({.index_path = index, .urdf_path = urdf}), with_copy);
}

TEST(RenderResourcesTest, ReloadsTheSceneWhenAFileItIncludesChanges) {
  const std::string dir = testing::TempDir("resources");
  fs::copy(std::string(GESTURE_SOURCE_ROOT) + "/robots/haru", dir + "/haru", fs::copy_options::recursive);
  const std::string scene = dir + "/haru/scene.xml";
  RenderResources resources;
  const auto before = resources.Model(scene);
  EXPECT_EQ(resources.Model(scene), before);
  const std::string robot = dir + "/haru/haru.xml";
  fs::last_write_time(robot, fs::last_write_time(robot) + std::chrono::seconds(2));
  EXPECT_NE(resources.Model(scene), before);
  EXPECT_EQ(resources.stats().models.misses, 2);
}

TEST(RenderResourcesTest, RecalibratesOnlyTheEditedClip) {
  const std::string dir = testing::TempDir("resources");
  const std::string index = CopyOfAnimations(dir);
  RenderResources resources;
  const auto model = resources.Model(kScene);
  const auto library = resources.LibraryFor({.index_path = index, .urdf_path = kUrdf});
  const std::vector<animation::ClipPtr> clips = JobClips(*library, Emotion::kJoy, {});
  const int n = static_cast<int>(clips.size());
  ASSERT_GE(n, 2);
  const std::map<std::string, double> first = resources.ClipLags(model, clips);
  EXPECT_EQ(first, CalibrateJobClips(*model, *library, Emotion::kJoy, {}));
  EXPECT_EQ(resources.stats().clip_lags.misses, n);
  EXPECT_EQ(resources.ClipLags(model, clips), first);
  EXPECT_EQ(resources.stats().clip_lags.hits, n);
  EXPECT_EQ(resources.stats().clip_lags.misses, n);

  EditClip(dir + "/animations/joy_high.json", 0.5);
  const auto edited = resources.LibraryFor({.index_path = index, .urdf_path = kUrdf});
  const std::map<std::string, double> second = resources.ClipLags(model, JobClips(*edited, Emotion::kJoy, {}));
  EXPECT_EQ(resources.stats().clip_lags.misses, n + 1);
  EXPECT_EQ(resources.stats().clip_lags.hits, 2 * n - 1);
  EXPECT_EQ(second, CalibrateJobClips(*model, *edited, Emotion::kJoy, {}));
  EXPECT_NE(second.at("joy_high"), first.at("joy_high"));
  for (const auto& [name, lag] : first) {
    if (name == "joy_high") continue;
    EXPECT_EQ(second.at(name), lag) << name;
  }

  // A beat style: measured once.
  const animation::BeatStyle* style = library->BeatStyleFor(Emotion::kJoy);
  ASSERT_NE(style, nullptr);
  const double lag = resources.BeatLag(model, *style);
  EXPECT_EQ(lag, check::MeasureBeatLag(*model, *style));
  EXPECT_EQ(resources.BeatLag(model, *style), lag);
  EXPECT_EQ(resources.stats().beat_lags.misses, 1);
  EXPECT_EQ(resources.stats().beat_lags.hits, 1);
  EXPECT_GT(resources.stats().calibrate_seconds, 0.0);

  // A model it did not hand out is measured, never cached.
  const auto other = std::make_shared<const sim::SimModel>(sim::SimModel::Load(kScene));
  EXPECT_EQ(resources.ClipLags(other, clips), first);
  EXPECT_EQ(resources.ClipLags(other, clips), first);
  EXPECT_EQ(resources.stats().clip_lags.misses, 3 * n + 1);
}

// The GL-free outputs with video = false: fresh, then twice through one RenderResources (a miss, then all hits).
TEST(RenderResourcesTest, OutputsAreByteIdenticalWithAndWithoutResources) {
  const std::string dir = testing::TempDir("resources");
  RunRenderJob(SmallJob(dir + "/fresh"));
  auto resources = std::make_shared<RenderResources>();
  for (const char* name : {"/first", "/second"}) {
    RenderJob job = SmallJob(dir + name);
    job.resources = resources;
    RunRenderJob(job);
  }
  const RenderResourcesStats stats = resources->stats();
  EXPECT_EQ(stats.models.misses, 1);
  EXPECT_EQ(stats.models.hits, 1);
  EXPECT_EQ(stats.predictors.misses, 1);
  EXPECT_GT(stats.clip_lags.hits, 0);
  EXPECT_EQ(stats.clip_lags.hits, stats.clip_lags.misses);  // the second render measured nothing
  for (const char* run : {"/first", "/second"}) {
    for (const char* file : {"/timing.json", "/timeline.json", "/trajectory.csv", "/prediction.json", "/words.json",
                             "/timeline.bml", "/captions.vtt", "/trajectory.bvh", "/trajectory.json", "/speech.wav"})
      ExpectSameFile(dir + "/fresh" + file, dir + run + file);
  }
}

// Three video renders through one RenderResources: the second and third reuse the first's renderer (after other
// eye colours and poses), the third also the first's pixel witness (the same emotion's clips); each video is that of
// a fresh render.
TEST(RenderResourcesTest, VideoIsByteIdenticalThroughAReusedRenderer) {
  const std::string dir = testing::TempDir("resources");
  std::vector<RenderJob> jobs = {SmallJob(dir + "/joy", true), SmallJob(dir + "/anger", true),
                                 SmallJob(dir + "/joy_again", true)};
  jobs[1].emotion = Emotion::kAnger;
  jobs[1].text = "No, stop that right now.";
  jobs[2].text = "What a lovely day.";
  for (RenderJob job : jobs) {
    job.output_dir += "_fresh";
    RunRenderJob(job);
  }
  auto resources = std::make_shared<RenderResources>();
  for (RenderJob& job : jobs) {
    job.resources = resources;
    RunRenderJob(job);
  }
  const RenderResourcesStats stats = resources->stats();
  EXPECT_EQ(stats.renderers.misses, 1);
  EXPECT_EQ(stats.renderers.hits, 2);
  EXPECT_EQ(stats.pixel_witnesses.misses, 2);
  EXPECT_EQ(stats.pixel_witnesses.hits, 1);
  EXPECT_NE(DescribeResourcesStats(stats).find("renderers 2/1, pixel witnesses 1/2"), std::string::npos)
      << DescribeResourcesStats(stats);
  for (const RenderJob& job : jobs) {
    for (const char* file : {"/video.mp4", "/contact_sheet.png", "/timing.json", "/timeline.json", "/trajectory.csv"})
      ExpectSameFile(job.output_dir + "_fresh" + file, job.output_dir + file);
  }
}

// A renderer returned on one thread renders on another as a fresh one does (its eye colours cleared), and is
// destroyed with the RenderResources on a third.
TEST(RenderResourcesTest, APooledRendererMovesBetweenThreads) {
  const render::RenderParams params{.width = 160, .height = 120, .quality = render::Quality::kDraft};
  image::Image fresh, reused, coloured;
  {
    RenderResources resources;
    const auto model = resources.Model(kScene);
    std::thread([&] {
      RendererLease lease = resources.AcquireRenderer(model, params);
      EXPECT_TRUE(lease.fresh());
      lease->WarmUpAndRelease();
      sim::SimState state(*model);
      state.ResetToKeyframe("home");
      lease->SetGeomColor("left_eye_screen", {1.0f, 0.0f, 0.0f, 1.0f});
      coloured = lease->Render(state);
    }).join();
    std::thread([&] {
      RendererLease lease = resources.AcquireRenderer(model, params);
      EXPECT_FALSE(lease.fresh());
      EXPECT_EQ(lease->times().frames, 0);
      sim::SimState state(*model);
      state.ResetToKeyframe("home");
      reused = lease->Render(state);
    }).join();
    render::Renderer renderer(*model, params);
    sim::SimState state(*model);
    state.ResetToKeyframe("home");
    fresh = renderer.Render(state);
    EXPECT_EQ(resources.stats().renderers.misses, 1);
    EXPECT_EQ(resources.stats().renderers.hits, 1);
  }
  ASSERT_EQ(reused.width, fresh.width);
  EXPECT_TRUE(reused.rgb == fresh.rgb);
  EXPECT_FALSE(coloured.rgb == fresh.rgb);  // the override shows, so the reset is seen
}

// Two renders at once each get a renderer; both go back to the pool, which keeps two of a kind.
TEST(RenderResourcesTest, TwoThreadsRenderingAtOnceGetTheirOwnRenderers) {
  const std::string dir = testing::TempDir("resources");
  auto resources = std::make_shared<RenderResources>();
  RenderJob joy = SmallJob(dir + "/joy", true);
  RenderJob anger = SmallJob(dir + "/anger", true);
  anger.emotion = Emotion::kAnger;
  joy.resources = anger.resources = resources;
  const PreparedInputs joy_inputs = PrepareSpeechAndPrediction(joy);
  const PreparedInputs anger_inputs = PrepareSpeechAndPrediction(anger);
  std::thread other([&] { RenderPrepared(anger, anger_inputs); });
  RenderPrepared(joy, joy_inputs);
  other.join();
  EXPECT_EQ(resources->stats().renderers.misses, 2);
  EXPECT_EQ(resources->stats().renderers.hits, 0);
  const auto model = resources->Model(JobRobotPath(joy));
  {
    RendererLease first = resources->AcquireRenderer(model, joy.render);
    RendererLease second = resources->AcquireRenderer(model, joy.render);
    RendererLease third = resources->AcquireRenderer(model, joy.render);
    EXPECT_NE(first.get(), second.get());
    EXPECT_FALSE(first.fresh());
    EXPECT_FALSE(second.fresh());
    EXPECT_TRUE(third.fresh());
  }
  EXPECT_EQ(resources->stats().renderers.hits, 2);
  EXPECT_EQ(resources->stats().renderers.misses, 3);
  RunRenderJob(SmallJob(dir + "/joy_fresh", true));
  for (const char* file : {"/video.mp4", "/contact_sheet.png", "/timing.json"})
    ExpectSameFile(dir + "/joy_fresh" + file, dir + "/joy" + file);
}

// A reloaded scene's renderers are not handed out again: neither the idle ones nor one in use at the reload.
TEST(RenderResourcesTest, ASceneReloadDropsItsPooledRenderers) {
  const std::string dir = testing::TempDir("resources");
  fs::copy(std::string(GESTURE_SOURCE_ROOT) + "/robots/haru", dir + "/haru", fs::copy_options::recursive);
  const std::string scene = dir + "/haru/scene.xml";
  const render::RenderParams params{.width = 160, .height = 120, .quality = render::Quality::kDraft};
  RenderResources resources;
  const auto before = resources.Model(scene);
  { RendererLease idle = resources.AcquireRenderer(before, params); }
  RendererLease in_use = resources.AcquireRenderer(before, params);
  RendererLease second = resources.AcquireRenderer(before, params);
  EXPECT_EQ(resources.stats().renderers.hits, 1);
  EXPECT_EQ(resources.stats().renderers.misses, 2);
  second = RendererLease();  // back to the pool
  const std::string robot = dir + "/haru/haru.xml";
  fs::last_write_time(robot, fs::last_write_time(robot) + std::chrono::seconds(2));
  const auto after = resources.Model(scene);
  ASSERT_NE(after, before);
  in_use = RendererLease();  // its scene was reloaded meanwhile: destroyed, not kept
  RendererLease a = resources.AcquireRenderer(after, params);
  RendererLease b = resources.AcquireRenderer(after, params);
  EXPECT_TRUE(a.fresh());
  EXPECT_TRUE(b.fresh());
  // The old model is no longer one this object hands out: its renderers are of no pool.
  { RendererLease old = resources.AcquireRenderer(before, params); }
  RendererLease old_again = resources.AcquireRenderer(before, params);
  EXPECT_TRUE(old_again.fresh());
  EXPECT_EQ(resources.stats().renderers.hits, 1);
  EXPECT_EQ(resources.stats().renderers.misses, 6);
}

TEST(RenderResourcesTest, TwoThreadsShareOneObject) {
  const std::string dir = testing::TempDir("resources");
  auto resources = std::make_shared<RenderResources>();
  RenderJob joy = SmallJob(dir + "/joy");
  RenderJob anger = SmallJob(dir + "/anger");
  anger.emotion = Emotion::kAnger;
  joy.resources = anger.resources = resources;
  // Stage 1 on this thread (speech forks a child), then both renders at once, each also predicting again.
  const PreparedInputs joy_inputs = PrepareSpeechAndPrediction(joy);
  const PreparedInputs anger_inputs = PrepareSpeechAndPrediction(anger);
  std::vector<WordPrediction> joy_again, anger_again;
  std::thread other([&] {
    anger_again = JobPredictor(anger)->Predict(anger_inputs.speech.text, anger.emotion, anger_inputs.speech.words);
    RenderPrepared(anger, anger_inputs);
  });
  joy_again = JobPredictor(joy)->Predict(joy_inputs.speech.text, joy.emotion, joy_inputs.speech.words);
  RenderPrepared(joy, joy_inputs);
  other.join();
  EXPECT_EQ(joy_again.size(), joy_inputs.predictions.size());
  EXPECT_EQ(anger_again.size(), anger_inputs.predictions.size());
  EXPECT_EQ(resources->stats().predictors.misses, 1);
  EXPECT_EQ(resources->stats().models.misses, 1);  // loads are made once, also when both miss at once
  EXPECT_EQ(resources->stats().libraries.misses, 1);
  RunRenderJob(SmallJob(dir + "/joy_fresh"));
  for (const char* file : {"/timing.json", "/timeline.json", "/trajectory.csv"})
    ExpectSameFile(dir + "/joy_fresh" + file, dir + "/joy" + file);
}

TEST(RenderResourcesTest, WatchedFilesNameEveryInputOfTheJob) {
  RenderResources resources;
  RenderJob job = SmallJob("");
  job.model = "";
  job.robot = kScene;
  const std::vector<std::string> files = resources.WatchedFiles(job);
  auto has = [&](const std::string& file) { return std::find(files.begin(), files.end(), file) != files.end(); };
  EXPECT_TRUE(has(DataPath("animations/library.json")));
  EXPECT_TRUE(has(DataPath("animations/joy_high.json")));
  EXPECT_TRUE(has(DataPath("animations/idle_breathing.json")));
  EXPECT_TRUE(has(kUrdf));
  EXPECT_TRUE(has(kScene));
  EXPECT_TRUE(has(std::string(GESTURE_SOURCE_ROOT) + "/robots/haru/haru.xml"));
  EXPECT_TRUE(has(DataPath("models/default.json")));
  const std::string spec = predictor::DefaultModelSpec();
  EXPECT_TRUE(has(spec == "baseline" ? DataPath("models/lexicon/empath/categories.tsv") : spec + "/config.json"));
  EXPECT_EQ(std::set<std::string>(files.begin(), files.end()).size(), files.size());
  // A library that does not load still names its clip files.
  const std::string dir = testing::TempDir("resources");
  job.mapping = CopyOfAnimations(dir);
  WriteFileAtomic(dir + "/animations/joy_low.json", "{ not json");
  const std::vector<std::string> broken = resources.WatchedFiles(job);
  EXPECT_NE(std::find(broken.begin(), broken.end(), dir + "/animations/joy_low.json"), broken.end());
  EXPECT_NE(std::find(broken.begin(), broken.end(), dir + "/animations/joy_high.json"), broken.end());
}

}  // namespace
}  // namespace gesture::pipeline
