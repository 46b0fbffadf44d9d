#include "pipeline/render_resources.h"

#include <chrono>
#include <cstdio>
#include <set>

#include "animation/clip.h"
#include "core/error.h"
#include "core/file_stamp.h"
#include "core/paths.h"
#include "sim/scene_files.h"

namespace gesture::pipeline {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// Each file's modification time (ns) and size (core/file_stamp.h); "-" for one that is missing. A change of either
// is a change.
std::string Fingerprint(const std::vector<std::string>& files) {
  std::string out;
  for (const std::string& file : files) {
    const FileStamp stamp = StampOf(file);
    out += file + '\t';
    out += stamp.exists ? std::to_string(stamp.mtime_ns) + ' ' + std::to_string(stamp.size) : std::string("-");
    out += '\n';
  }
  return out;
}

// Numbers in keys as hexadecimal floats: exact, so two parameter sets share a key only when they are equal.
std::string Exact(double value) {
  char text[40];
  std::snprintf(text, sizeof text, "%a;", value);
  return text;
}

std::string CalibrationKey(const check::CalibrationParams& p) {
  return "clip " + Exact(p.lead_in_s) + Exact(p.tail_s) + Exact(p.search_after_s) + Exact(p.top_share) + "\n";
}

std::string BeatKey(const animation::BeatStyle& style, const check::BeatLagParams& p) {
  std::string key = "beat " + std::to_string(p.beats) + ";" + Exact(p.spacing_factor) + Exact(p.lead_in_s) +
                    Exact(p.tail_s) + "\n" + Exact(style.min_spacing_ms) + Exact(style.min_strength) +
                    Exact(style.rebound) + Exact(style.min_scale) + Exact(style.settle_ms) + Exact(style.max_gap_ms);
  for (const animation::BeatJoint& j : style.joints) key += "\n" + j.joint + "=" + Exact(j.amplitude);
  return key;
}

std::string DefaultIndexPath() { return DataPath("animations/library.json"); }
std::string DefaultUrdfPath() { return RobotUrdfPath(DataPath("robots/haru")); }

// Pixel witnesses kept per scene: a studio session edits clips, each edit a new witness.
constexpr size_t kMaxWitnesses = 8;

bool IsBaselineSpec(const std::string& resolved) { return resolved == "baseline" || resolved == "lexical"; }

// The files a resolved predictor spec reads that say whether it changed (not the word vectors a config names:
// large, and regenerated only with the same contents).
std::vector<std::string> PredictorFiles(const std::string& resolved) {
  if (IsBaselineSpec(resolved)) return {DataPath("models/lexicon/empath/categories.tsv")};
  return {resolved + "/config.json", resolved + "/model.safetensors"};
}

void AddOnce(std::vector<std::string>& files, std::set<std::string>& seen, const std::string& file) {
  if (!file.empty() && seen.insert(file).second) files.push_back(file);
}

}  // namespace

SharedPredictor::SharedPredictor(std::unique_ptr<predictor::Predictor> predictor)
    : predictor_(std::move(predictor)), name_(predictor_->name()), meaningful_(predictor_->meaningful()) {}

std::vector<WordPrediction> SharedPredictor::Predict(std::string_view text, Emotion emotion,
                                                     std::span<const WordTiming> timings) {
  std::lock_guard lock(mutex_);
  return predictor_->Predict(text, emotion, timings);
}

int RenderResourcesStats::hits() const {
  return models.hits + libraries.hits + predictors.hits + clip_lags.hits + beat_lags.hits + renderers.hits +
         pixel_witnesses.hits;
}

int RenderResourcesStats::misses() const {
  return models.misses + libraries.misses + predictors.misses + clip_lags.misses + beat_lags.misses + renderers.misses +
         pixel_witnesses.misses;
}

std::string DescribeResourcesStats(const RenderResourcesStats& s) {
  auto counts = [](const char* name, const RenderResourcesStats::Counts& c) {
    return std::string(name) + " " + std::to_string(c.hits) + "/" + std::to_string(c.misses);
  };
  char seconds[80];
  std::snprintf(seconds, sizeof seconds, "; %.2f s loading, %.2f s calibrating", s.load_seconds, s.calibrate_seconds);
  return "resources: " + std::to_string(s.hits()) + " hits, " + std::to_string(s.misses()) +
         " misses (hits/misses: " + counts("scenes", s.models) + ", " + counts("libraries", s.libraries) + ", " +
         counts("predictors", s.predictors) + ", " + counts("clip lags", s.clip_lags) + ", " +
         counts("beat lags", s.beat_lags) + ", " + counts("renderers", s.renderers) + ", " +
         counts("pixel witnesses", s.pixel_witnesses) + seconds + ")";
}

struct RenderResources::State {
  struct Scene {
    std::shared_ptr<const sim::SimModel> value;
    std::vector<std::string> files;
    std::string fingerprint;                  // of `files`, taken before loading
    std::map<std::string, double> clip_lags;  // CalibrationKey + the clip's JSON -> ms
    std::map<std::string, double> beat_lags;  // BeatKey -> ms
    // WitnessKey -> witness; at most kMaxWitnesses, the oldest dropped first (`witness_order`).
    std::map<std::string, std::shared_ptr<const check::PixelWitness>> pixel_witnesses;
    std::vector<std::string> witness_order;
  };
  struct Library {
    std::shared_ptr<const animation::Library> value;
    std::vector<std::string> files;  // the library's files, then the URDF
    std::string fingerprint;         // taken right after loading (the clip files are known only then)
  };
  struct Predictor {
    std::shared_ptr<SharedPredictor> value;
    std::vector<std::string> files;
    std::string fingerprint;  // taken before loading
  };

  mutable std::mutex mutex;                     // the maps and the stats
  std::mutex load_mutex;                        // one load at a time; taken before `mutex`, never while holding it
  std::map<std::string, Scene> scenes;          // by scene path
  std::map<std::string, Library> libraries;     // by index path + "\n" + URDF path
  std::map<std::string, Predictor> predictors;  // by resolved spec
  RenderResourcesStats stats;
  std::shared_ptr<RendererPool> renderers = std::make_shared<RendererPool>();

  // The entry for `key`, loaded by `load` unless a fresh one is cached; `counts` gets the hit or the miss.
  template <typename Entry, typename Load>
  decltype(Entry::value) Get(std::map<std::string, Entry>& map, const std::string& key,
                             RenderResourcesStats::Counts RenderResourcesStats::*counts, Load&& load) {
    auto cached = [&]() -> decltype(Entry::value) {  // under `mutex`
      auto it = map.find(key);
      if (it == map.end() || Fingerprint(it->second.files) != it->second.fingerprint) return nullptr;
      ++(stats.*counts).hits;
      return it->second.value;
    };
    {
      std::lock_guard lock(mutex);
      if (auto value = cached()) return value;
    }
    std::lock_guard loading(load_mutex);
    {
      std::lock_guard lock(mutex);
      if (auto value = cached()) return value;  // another thread loaded it meanwhile
    }
    const Clock::time_point start = Clock::now();
    Entry entry = load();  // on an error nothing is cached
    std::lock_guard lock(mutex);
    stats.load_seconds += SecondsSince(start);
    ++(stats.*counts).misses;
    Entry& slot = map[key];
    slot = std::move(entry);
    return slot.value;
  }

  // The cached scene that holds `model`; nullptr for a model this object did not hand out or has since reloaded.
  Scene* SceneOf(const std::shared_ptr<const sim::SimModel>& model) {  // under `mutex`
    auto it = scenes.find(model->path());
    return it != scenes.end() && it->second.value == model ? &it->second : nullptr;
  }
};

RenderResources::RenderResources() : state_(std::make_unique<State>()) {}
RenderResources::~RenderResources() = default;

std::shared_ptr<const sim::SimModel> RenderResources::Model(const std::string& scene_path) {
  std::shared_ptr<const sim::SimModel> model =
      state_->Get(state_->scenes, scene_path, &RenderResourcesStats::models, [&] {
        State::Scene scene;
        scene.files = sim::SceneFiles(scene_path);
        scene.fingerprint = Fingerprint(scene.files);
        scene.value = std::make_shared<const sim::SimModel>(sim::SimModel::Load(scene_path));
        return scene;
      });
  state_->renderers->SetCurrent(model);  // a reloaded scene's pooled renderers are dropped
  return model;
}

std::shared_ptr<const animation::Library> RenderResources::LibraryFor(const animation::LibrarySource& source) {
  const animation::LibrarySource resolved{
      .index_path = source.index_path.empty() ? DefaultIndexPath() : source.index_path,
      .urdf_path = source.urdf_path.empty() ? DefaultUrdfPath() : source.urdf_path};
  return state_->Get(state_->libraries, resolved.index_path + "\n" + resolved.urdf_path,
                     &RenderResourcesStats::libraries, [&] {
                       State::Library library;
                       library.value = std::make_shared<const animation::Library>(animation::LoadLibrary(resolved));
                       library.files = library.value->files();
                       library.files.push_back(resolved.urdf_path);
                       library.fingerprint = Fingerprint(library.files);
                       return library;
                     });
}

std::shared_ptr<SharedPredictor> RenderResources::PredictorFor(const std::string& spec) {
  const std::string resolved = spec.empty() ? predictor::DefaultModelSpec() : spec;
  return state_->Get(state_->predictors, resolved, &RenderResourcesStats::predictors, [&] {
    State::Predictor entry;
    entry.files = PredictorFiles(resolved);
    entry.fingerprint = Fingerprint(entry.files);
    entry.value = std::make_shared<SharedPredictor>(predictor::LoadPredictor(resolved));
    return entry;
  });
}

std::map<std::string, double> RenderResources::ClipLags(const std::shared_ptr<const sim::SimModel>& model,
                                                        const std::vector<animation::ClipPtr>& clips,
                                                        const LagCalibrationParams& params) {
  const std::string params_key = CalibrationKey(params.calibration);
  std::vector<std::string> keys;
  for (const animation::ClipPtr& clip : clips) keys.push_back(params_key + animation::ClipToJson(*clip).dump());
  std::vector<double> lag(clips.size(), 0.0);
  std::vector<size_t> missing;
  {
    std::lock_guard lock(state_->mutex);
    const State::Scene* scene = state_->SceneOf(model);
    for (size_t i = 0; i < clips.size(); ++i) {
      auto it = scene ? scene->clip_lags.find(keys[i]) : std::map<std::string, double>::const_iterator();
      if (scene && it != scene->clip_lags.end()) {
        lag[i] = it->second;
        ++state_->stats.clip_lags.hits;
      } else {
        missing.push_back(i);
      }
    }
  }
  if (!missing.empty()) {
    std::vector<animation::ClipPtr> to_measure;
    for (size_t i : missing) to_measure.push_back(clips[i]);
    const Clock::time_point start = Clock::now();
    const std::vector<double> measured = MeasureClipLags(*model, to_measure, params);
    std::lock_guard lock(state_->mutex);
    state_->stats.calibrate_seconds += SecondsSince(start);
    state_->stats.clip_lags.misses += static_cast<int>(missing.size());
    State::Scene* scene = state_->SceneOf(model);
    for (size_t k = 0; k < missing.size(); ++k) {
      lag[missing[k]] = measured[k];
      if (scene) scene->clip_lags[keys[missing[k]]] = measured[k];
    }
  }
  std::map<std::string, double> out;
  for (size_t i = 0; i < clips.size(); ++i) out[clips[i]->name()] = lag[i];
  return out;
}

double RenderResources::BeatLag(const std::shared_ptr<const sim::SimModel>& model, const animation::BeatStyle& style,
                                const check::BeatLagParams& params) {
  const std::string key = BeatKey(style, params);
  {
    std::lock_guard lock(state_->mutex);
    if (const State::Scene* scene = state_->SceneOf(model)) {
      if (auto it = scene->beat_lags.find(key); it != scene->beat_lags.end()) {
        ++state_->stats.beat_lags.hits;
        return it->second;
      }
    }
  }
  const Clock::time_point start = Clock::now();
  const double lag = check::MeasureBeatLag(*model, style, params);
  std::lock_guard lock(state_->mutex);
  state_->stats.calibrate_seconds += SecondsSince(start);
  ++state_->stats.beat_lags.misses;
  if (State::Scene* scene = state_->SceneOf(model)) scene->beat_lags[key] = lag;
  return lag;
}

RendererLease RenderResources::AcquireRenderer(const std::shared_ptr<const sim::SimModel>& model,
                                               const render::RenderParams& params) {
  bool handed_out = false;
  {
    std::lock_guard lock(state_->mutex);
    handed_out = state_->SceneOf(model) != nullptr;
  }
  const Clock::time_point start = Clock::now();
  RendererLease lease = handed_out ? state_->renderers->Acquire(model, params)
                                   : RendererLease(std::make_unique<render::Renderer>(*model, params));
  std::lock_guard lock(state_->mutex);
  if (lease.fresh()) {
    ++state_->stats.renderers.misses;
    state_->stats.load_seconds += SecondsSince(start);
  } else {
    ++state_->stats.renderers.hits;
  }
  return lease;
}

std::shared_ptr<const check::PixelWitness> RenderResources::PixelWitnessFor(
    const std::shared_ptr<const sim::SimModel>& model, const std::vector<animation::ClipPtr>& clips,
    render::Renderer& renderer, int thumbnail_factor) {
  std::string key = RenderParamsKey(renderer.params()) + "factor " + std::to_string(thumbnail_factor);
  for (const animation::ClipPtr& clip : clips) {
    key += '\n';
    key += animation::ClipToJson(*clip).dump();
  }
  {
    std::lock_guard lock(state_->mutex);
    if (const State::Scene* scene = state_->SceneOf(model)) {
      if (auto it = scene->pixel_witnesses.find(key); it != scene->pixel_witnesses.end()) {
        ++state_->stats.pixel_witnesses.hits;
        return it->second;
      }
    }
  }
  const Clock::time_point start = Clock::now();
  auto witness = std::make_shared<const check::PixelWitness>(check::CalibratePixelWitness(
      *model, clips, [&](sim::SimState& state) { return renderer.RenderLabels(state, thumbnail_factor); }));
  std::lock_guard lock(state_->mutex);
  state_->stats.calibrate_seconds += SecondsSince(start);
  ++state_->stats.pixel_witnesses.misses;
  if (State::Scene* scene = state_->SceneOf(model); scene && scene->pixel_witnesses.emplace(key, witness).second) {
    scene->witness_order.push_back(key);
    if (scene->witness_order.size() > kMaxWitnesses) {
      scene->pixel_witnesses.erase(scene->witness_order.front());
      scene->witness_order.erase(scene->witness_order.begin());
    }
  }
  return witness;
}

std::vector<std::string> RenderResources::WatchedFiles(const RenderJob& job) {
  std::vector<std::string> files;
  std::set<std::string> seen;
  AddOnce(files, seen, job.timings_path);
  AddOnce(files, seen, job.audio_path);
  const animation::LibrarySource source{.index_path = job.mapping.empty() ? DefaultIndexPath() : job.mapping,
                                        .urdf_path = JobUrdfPath(job)};
  AddOnce(files, seen, source.index_path);
  try {
    for (const std::string& file : LibraryFor(source)->files()) AddOnce(files, seen, file);
  } catch (const Error&) {
    // A library that does not load: the clip files its index names, so that fixing one is noticed.
    try {
      const animation::LibraryReport report =
          animation::LintLibrary(source.index_path, animation::LoadRobotLimits(source.urdf_path));
      for (const std::string& file : report.clip_files) AddOnce(files, seen, file);
    } catch (const Error&) {  // the URDF does not load either: it is listed below
    }
  }
  AddOnce(files, seen, source.urdf_path);
  for (const std::string& file : sim::SceneFiles(JobRobotPath(job))) AddOnce(files, seen, file);
  if (job.model.empty()) AddOnce(files, seen, DataPath("models/default.json"));
  std::string resolved = job.model;
  try {
    if (resolved.empty()) resolved = predictor::DefaultModelSpec();
  } catch (const Error&) {  // a malformed models/default.json: listed above
  }
  if (!resolved.empty()) {
    for (const std::string& file : PredictorFiles(resolved)) AddOnce(files, seen, file);
  }
  return files;
}

RenderResourcesStats RenderResources::stats() const {
  std::lock_guard lock(state_->mutex);
  return state_->stats;
}

std::shared_ptr<const sim::SimModel> JobModel(const RenderJob& job) {
  if (job.resources) return job.resources->Model(JobRobotPath(job));
  return std::make_shared<const sim::SimModel>(sim::SimModel::Load(JobRobotPath(job)));
}

std::shared_ptr<const animation::Library> JobLibrary(const RenderJob& job) {
  if (job.resources) return job.resources->LibraryFor({.index_path = job.mapping, .urdf_path = JobUrdfPath(job)});
  return std::make_shared<const animation::Library>(LoadJobLibrary(job));
}

std::shared_ptr<SharedPredictor> JobPredictor(const RenderJob& job) {
  if (job.resources) return job.resources->PredictorFor(job.model);
  return std::make_shared<SharedPredictor>(predictor::LoadPredictor(job.model));
}

std::map<std::string, double> JobClipLags(const RenderJob& job, const std::shared_ptr<const sim::SimModel>& model,
                                          const animation::Library& library,
                                          const std::vector<text::WordOverride>& overrides) {
  if (job.resources) return job.resources->ClipLags(model, JobClips(library, job.emotion, overrides));
  return CalibrateJobClips(*model, library, job.emotion, overrides);
}

double JobBeatLag(const RenderJob& job, const std::shared_ptr<const sim::SimModel>& model,
                  const animation::BeatStyle& style) {
  if (job.resources) return job.resources->BeatLag(model, style);
  return check::MeasureBeatLag(*model, style);
}

WarmRenderer JobRenderer(const RenderJob& job, const std::shared_ptr<const sim::SimModel>& model,
                         const std::vector<animation::ClipPtr>& clips, int thumbnail_factor) {
  WarmRenderer out;
  if (!job.resources) {
    auto renderer = std::make_unique<render::Renderer>(*model, job.render);
    out.pixel_witness = std::make_shared<const check::PixelWitness>(check::CalibratePixelWitness(
        *model, clips, [&](sim::SimState& state) { return renderer->RenderLabels(state, thumbnail_factor); }));
    renderer->WarmUpAndRelease();
    out.renderer = RendererLease(std::move(renderer));
    return out;
  }
  out.renderer = job.resources->AcquireRenderer(model, job.render);
  out.pixel_witness = job.resources->PixelWitnessFor(model, clips, *out.renderer, thumbnail_factor);
  if (out.renderer.fresh()) {
    out.renderer->WarmUpAndRelease();
  } else {
    out.renderer->Release();  // the witness's label renders made it current here
  }
  return out;
}

}  // namespace gesture::pipeline
