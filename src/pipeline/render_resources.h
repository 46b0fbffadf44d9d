// What every render of a job loads, loaded once for many renders: the MuJoCo scene, the animation library, the
// predictor, and the actuator lags of the clips and beat styles. A grid of 24 cells, an A/B comparison, a
// regression suite, a batch (in each worker process) and the studio's renders share one RenderResources; a render
// without one (RenderJob::resources null) loads everything itself, and its outputs are byte-identical (tested).
//
//   auto resources = std::make_shared<gesture::pipeline::RenderResources>();
//   job.resources = resources;   // job and its copies share it
//   RunRenderJob(job);           // loads the scene, library and predictor; calibrates the clips
//   RunRenderJob(job);           // loads and calibrates nothing; a clip file edited in between is recalibrated
//   resources->stats();          // hits and misses, for a progress line
//   resources->WatchedFiles(job);
//
// With video, a render also takes a warmed renderer from a pool (RendererPool: per scene and render parameters, at
// most 2 idle of each) and the pixel witness calibrated for its clips (kept by their content, like the lags).
//
// Each object is handed out shared and immutable, and reloaded only when one of its files changed (modification
// time or size, checked on every request): a scene when it or a file it includes changed (sim::SceneFiles), a
// library when its index, a clip file it read or the URDF changed, a predictor when its directory's config.json or
// model.safetensors (or the baseline's lexicon) changed. Lags are kept per clip, keyed by the clip's content (its
// ClipToJson) and the calibration parameters, for each loaded scene (a reloaded scene is calibrated again): an
// edited clip is measured again, the others are not.
//
// Thread-safe: renders on several threads may share it. A SimModel is read-only during playback (each playback
// steps its own SimState, as the lag calibration's threads already do), so it is shared as is. Predictor::Predict
// is not thread-safe (its workspace), so each cached predictor comes with its own mutex (SharedPredictor::Predict
// holds it); predicting is a small part of a render. Loads are made one at a time (MuJoCo's XML loader and the
// predictor's file reads need no second thread, and two threads missing the same key load it once); lags are
// measured outside any lock (two threads missing the same clip at once both measure it, with the same result).
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "animation/library.h"
#include "check/calibrate.h"
#include "check/pixel_pose.h"
#include "pipeline/lag_calibration.h"
#include "pipeline/render_job.h"
#include "pipeline/renderer_pool.h"
#include "predictor/predictor.h"
#include "render/renderer.h"
#include "sim/sim.h"

namespace gesture::pipeline {

// A predictor that several threads may use: Predict runs one call at a time.
class SharedPredictor {
 public:
  explicit SharedPredictor(std::unique_ptr<predictor::Predictor> predictor);
  std::string name() const { return name_; }
  bool meaningful() const { return meaningful_; }
  std::vector<WordPrediction> Predict(std::string_view text, Emotion emotion, std::span<const WordTiming> timings = {});

 private:
  std::mutex mutex_;
  std::unique_ptr<predictor::Predictor> predictor_;
  std::string name_;
  bool meaningful_ = true;
};

struct RenderResourcesStats {
  struct Counts {
    int hits = 0;
    int misses = 0;  // loaded, or measured
  };
  Counts models, libraries, predictors;
  Counts clip_lags;  // one per clip a render looked up
  Counts beat_lags;
  Counts renderers;                // a pooled renderer handed out, or one made
  Counts pixel_witnesses;          // a cached witness, or one calibrated
  double load_seconds = 0.0;       // loading scenes, libraries and predictors, making renderers
  double calibrate_seconds = 0.0;  // measuring lags, calibrating pixel witnesses
  int hits() const;
  int misses() const;
};

// "resources: 40 hits, 9 misses (scenes 1/0 ...)": hits/misses by kind, and the seconds spent on misses.
std::string DescribeResourcesStats(const RenderResourcesStats& stats);

class RenderResources {
 public:
  RenderResources();
  ~RenderResources();
  RenderResources(const RenderResources&) = delete;
  RenderResources& operator=(const RenderResources&) = delete;

  // sim::SimModel::Load(scene_path), and its errors.
  std::shared_ptr<const sim::SimModel> Model(const std::string& scene_path);
  // animation::LoadLibrary(source) (defaults resolved first), and its errors.
  std::shared_ptr<const animation::Library> LibraryFor(const animation::LibrarySource& source);
  // predictor::LoadPredictor(spec), and its errors; "" is predictor::DefaultModelSpec() at the time of the call.
  std::shared_ptr<SharedPredictor> PredictorFor(const std::string& spec);

  // pipeline::MeasureClipLags of `clips` on `model` (one this object handed out; another is measured without
  // caching), by clip name; only the clips not measured before are measured. Throws what MeasureClipLags throws.
  std::map<std::string, double> ClipLags(const std::shared_ptr<const sim::SimModel>& model,
                                         const std::vector<animation::ClipPtr>& clips,
                                         const LagCalibrationParams& params = {});
  // check::MeasureBeatLag, kept by the style's content and the parameters.
  double BeatLag(const std::shared_ptr<const sim::SimModel>& model, const animation::BeatStyle& style,
                 const check::BeatLagParams& params = {});

  // A renderer for `params` on `model` (one this object handed out; another gets a renderer of no pool): a pooled
  // one when one is idle (reset, its context released; RendererPool), else a new one (lease.fresh(): not warmed up
  // yet). When the lease ends the renderer goes back to the pool. Throws what render::Renderer's constructor throws.
  RendererLease AcquireRenderer(const std::shared_ptr<const sim::SimModel>& model, const render::RenderParams& params);
  // check::CalibratePixelWitness of `clips` on `model` through `renderer`'s label renders at `thumbnail_factor`,
  // kept by the render parameters, the factor and the clips' content (their ClipToJson), for each loaded scene:
  // an edited clip is calibrated again. Throws what CalibratePixelWitness throws.
  std::shared_ptr<const check::PixelWitness> PixelWitnessFor(const std::shared_ptr<const sim::SimModel>& model,
                                                             const std::vector<animation::ClipPtr>& clips,
                                                             render::Renderer& renderer, int thumbnail_factor);

  // The files whose change changes a render of `job`, each once: its imported timings and audio, the library's
  // index and clip files (those the index names, when it does not load), the URDF, the scene and the files it reads,
  // the predictor's files (models/default.json for the default, a directory's config.json and model.safetensors,
  // the baseline's lexicon). Loads the library through this object when needed.
  std::vector<std::string> WatchedFiles(const RenderJob& job);

  RenderResourcesStats stats() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// The job's scene, library and predictor, and the lags of its clips and beat style: through job.resources when it
// is set, else loaded or measured for this call alone (as RenderPrepared did before RenderResources).
std::shared_ptr<const sim::SimModel> JobModel(const RenderJob& job);
std::shared_ptr<const animation::Library> JobLibrary(const RenderJob& job);
std::shared_ptr<SharedPredictor> JobPredictor(const RenderJob& job);
// CalibrateJobClips(model, library, job.emotion, overrides).
std::map<std::string, double> JobClipLags(const RenderJob& job, const std::shared_ptr<const sim::SimModel>& model,
                                          const animation::Library& library,
                                          const std::vector<text::WordOverride>& overrides);
double JobBeatLag(const RenderJob& job, const std::shared_ptr<const sim::SimModel>& model,
                  const animation::BeatStyle& style);

// A renderer for job.render, warmed up, with the pixel witness of `clips` (label renders at `thumbnail_factor`),
// its context released from the calling thread so that another renders with it: through job.resources when it is
// set (a pooled renderer, warmed up only when new, and a cached witness), else made and calibrated for this call.
struct WarmRenderer {
  RendererLease renderer;
  std::shared_ptr<const check::PixelWitness> pixel_witness;
};
WarmRenderer JobRenderer(const RenderJob& job, const std::shared_ptr<const sim::SimModel>& model,
                         const std::vector<animation::ClipPtr>& clips, int thumbnail_factor);

}  // namespace gesture::pipeline
