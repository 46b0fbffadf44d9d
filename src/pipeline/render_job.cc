#include "pipeline/render_job.h"

#include "pipeline/verified_timeline.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <future>
#include <memory>
#include <optional>

#include "animation/kinematics.h"
#include "animation/library.h"
#include "check/calibrate.h"
#include "check/stroke_meter.h"
#include "check/video_check.h"
#include "core/error.h"
#include "core/file_util.h"
#include "core/format.h"
#include "core/interrupt.h"
#include "core/paths.h"
#include "interchange/bvh.h"
#include "interchange/joint_trajectory_json.h"
#include "pipeline/lag_calibration.h"
#include "pipeline/render_resources.h"
#include "pipeline/speech_beats.h"
#include "pipeline/staging.h"
#include "pipeline/trajectory_streams.h"
#include "pipeline/verified_timeline.h"
#include "predictor/prediction_json.h"
#include "render/playback.h"
#include "review/review.h"
#include "schedule/export.h"
#include "schedule/overrides.h"
#include "schedule/timeline.h"
#include "speech/timings_json.h"
#include "speech/wav.h"
#include "sync_metrics/scores.h"

namespace gesture::pipeline {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Seconds since the previous Lap (or construction), for adding each part of a job to its stage.
class LapTimer {
 public:
  double Lap() {
    const Clock::time_point now = Clock::now();
    const double seconds = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    return seconds;
  }

 private:
  Clock::time_point last_ = Clock::now();
};

// Every file a render can write; a successful run removes those it did not write this time (a --no-video run
// must not leave the previous run's video beside its new timing.json).
const std::vector<std::string> kKnownOutputs = {
    "speech.wav",     "words.json",      "prediction.json",   "timeline.json", "timeline.bml",
    "captions.vtt",   "video.mp4",       "contact_sheet.png", "timing.json",   "trajectory.csv",
    "trajectory.bvh", "trajectory.json", "review.html",       "timeline.png"};

// BEAT/EMAGE Beat Consistency and AIST++ BeatAlign of the speech against the simulated motion of the revolute
// joints, with their chance level (docs/timing-checks.md, "Synchrony metrics"); reported, not judged. `motion` is the
// revolute joints at 60 fps (TrajectoryStreams), which the scores resample at their 30 and 60 fps as they would every
// step.
report::SyncSummary MeasureSync(const MonoAudio& audio, const SampledPositions& motion, bool progress) {
  const auto start = std::chrono::steady_clock::now();
  const sync::SyncScores scores =
      sync::ComputeSyncScores(audio.samples, audio.sample_rate, motion.names, motion.time_s, motion.position);
  report::SyncSummary out{.beat_consistency = scores.beat_consistency,
                          .beat_align = scores.beat_align,
                          .beat_consistency_control = scores.beat_consistency_control,
                          .beat_align_control = scores.beat_align_control,
                          .audio_onsets = static_cast<int>(scores.audio_onsets_s.size()),
                          .bc_motion_beats = scores.bc_motion_beats,
                          .beat_align_motion_beats = static_cast<int>(scores.kinetic_beats_s.size()),
                          .joints = static_cast<int>(scores.joints.size())};
  if (progress) {
    auto fmt = [](const std::optional<double>& v) { return v ? FormatFixed(*v, 3) : std::string("n/a"); };
    std::fprintf(stderr, "[sync] BC %s (chance %s), BeatAlign %s (chance %s) (%d onsets, %d joints) %.1f ms\n",
                 fmt(out.beat_consistency).c_str(), fmt(out.beat_consistency_control).c_str(),
                 fmt(out.beat_align).c_str(), fmt(out.beat_align_control).c_str(), out.audio_onsets, out.joints,
                 std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  }
  return out;
}

// The stroke thumbnails and the pixel witness's label images are the frame downscaled by this: about 160 px wide.
int ThumbnailFactor(const RenderJob& job) { return std::max(1, job.render.width / kThumbnailWidth); }

// The delivered video.mp4 read back (check/video_check.h) against speech.wav, the playback's frame count and the
// stroke thumbnails the meter kept.
report::VideoCheck CheckVideo(const RenderJob& job, const std::string& dir, const check::StrokeMeter& meter,
                              size_t gestures, int frames, check::DeliveredVideoCheck& video_check) {
  const auto start = Clock::now();
  check::VideoCheckInput input{.video_path = dir + "video.mp4",
                               .speech_wav_path = dir + "speech.wav",
                               .fps = job.fps,
                               .width = job.render.width,
                               .height = job.render.height,
                               .expected_frames = frames,
                               .thumbnail_factor = ThumbnailFactor(job)};
  for (size_t i = 0; i < gestures; ++i) {
    if (const image::Image* frame = meter.stroke_frame(i)) {
      input.stroke_frames.push_back(
          {.gesture = static_cast<int>(i), .time_s = meter.stroke_frame_time_s(i), .image = frame});
    }
  }
  const report::VideoCheck v = video_check.Run(input);
  if (job.progress) {
    auto ms = [](const std::optional<double>& x) {
      return x ? FormatSignedFixed(std::round(*x * 10.0) / 10.0 + 0.0, 1) + " ms" : std::string("n/a");
    };
    std::fprintf(stderr,
                 "[video] av offset %s, audio lag %s, %d/%d frames, %d stroke frames (worst diff %.2f), %d/%d onsets: "
                 "%s %.1f ms\n",
                 ms(v.av_offset_ms).c_str(), ms(v.audio_lag_ms).c_str(), v.frames, v.expected_frames, v.stroke_frames,
                 v.max_stroke_frame_diff, v.matched_onsets, v.speech_onsets, v.pass ? "PASS" : "FAIL",
                 std::chrono::duration<double, std::milli>(Clock::now() - start).count());
    for (const std::string& failure : v.failures) std::fprintf(stderr, "[video] FAIL %s\n", failure.c_str());
  }
  return v;
}

}  // namespace

std::string JobRobotPath(const RenderJob& job) {
  return job.robot.empty() ? DataPath("robots/haru/scene.xml") : job.robot;
}

std::string JobUrdfPath(const RenderJob& job) {
  return job.urdf.empty() ? RobotUrdfPath(fs::path(JobRobotPath(job)).parent_path().string()) : job.urdf;
}

animation::Library LoadJobLibrary(const RenderJob& job) {
  return animation::LoadLibrary({.index_path = job.mapping, .urdf_path = JobUrdfPath(job)});
}

PreparedInputs PrepareSpeechAndPrediction(const RenderJob& job) {
  if (job.text.empty() && job.timings_path.empty()) {
    throw Error("render.params", "give a text to speak, or word timings (with an optional text to check them against)",
                {.field = "text"});
  }
  PreparedInputs prepared;
  LapTimer lap;
  // Marks are removed before anything else reads the text: speech, the predictor and words.json get the plain
  // text (so its timings are those of the unmarked text), and the overrides refer to its words.
  const text::MarkedText marked = text::ParseMarkup(job.text);
  if (!job.timings_path.empty()) {
    prepared.speech = speech::ResolveTimings(speech::ReadTimingsFile(job.timings_path), marked.text);
    if (!job.audio_path.empty()) {
      const speech::WavInfo info = speech::ReadWavInfo(job.audio_path);
      prepared.speech.duration_ms = std::max(prepared.speech.duration_ms, info.duration_ms());
      prepared.wav_bytes = ReadFile(job.audio_path, kMaxDataFileBytes);
      prepared.speech_source = "timings " + job.timings_path + ", audio " + job.audio_path;
    } else {
      prepared.wav_bytes = speech::EncodeWav(speech::MakeSilence(prepared.speech.duration_ms, 22050), 22050);
      prepared.speech_source = "timings " + job.timings_path + ", silent audio";
    }
  } else {
    if (!job.audio_path.empty()) {
      throw Error("render.params", "a recording needs the word timings of that recording", {.field = "audio_path"});
    }
    const auto synthesizer = speech::MakeEspeakSynthesizer(job.speech);
    const speech::Utterance utterance = synthesizer->Synthesize(marked.text);
    prepared.wav_bytes = speech::EncodeWav(utterance.samples, utterance.sample_rate);
    prepared.speech_source = synthesizer->Describe();
    prepared.speech = {utterance.text, utterance.words, utterance.duration_ms()};
    for (const speech::StressedSyllable& s : utterance.stressed_syllables)
      prepared.stresses.push_back({.word_index = s.word_index, .time_ms = s.time_ms, .level = s.level});
  }
  prepared.speech_seconds = lap.Lap();
  if (job.progress) {
    std::fprintf(stderr, "[speech] %zu words, %.0f ms (%s)\n", prepared.speech.words.size(),
                 prepared.speech.duration_ms, prepared.speech_source.c_str());
  }
  lap.Lap();

  const std::shared_ptr<SharedPredictor> predictor = JobPredictor(job);
  prepared.predictions = predictor->Predict(prepared.speech.text, job.emotion, prepared.speech.words);
  prepared.predictor_name = predictor->name();
  prepared.predictor_meaningful = predictor->meaningful();
  if (!marked.overrides.empty()) {
    prepared.overrides = marked.overrides;
    prepared.predictions =
        schedule::ApplyOverrides(std::move(prepared.predictions), prepared.overrides, job.emotion, *JobLibrary(job));
    if (job.progress) {
      std::string line;
      for (const text::WordOverride& o : prepared.overrides) {
        line += (line.empty() ? " " : ", ") + std::to_string(o.word_index) + " '" + o.word + "'";
        if (o.action != text::GestureAction::kPredicted) line += std::string(" ") + text::GestureActionName(o.action);
        if (!o.clip.empty()) line += " clip=" + o.clip;
        if (!o.bin.empty()) line += " bin=" + o.bin;
        if (o.lead_ms) line += " lead=" + std::to_string(*o.lead_ms);
      }
      std::fprintf(stderr, "[markup] %zu marked words:%s\n", prepared.overrides.size(), line.c_str());
    }
  }
  prepared.predict_seconds = lap.Lap();
  if (job.progress) {
    int placed = 0;
    for (const auto& p : prepared.predictions) placed += p.placement ? 1 : 0;
    std::fprintf(stderr, "[predict] %s: %d of %zu words get a gesture\n", prepared.predictor_name.c_str(), placed,
                 prepared.predictions.size());
  }
  return prepared;
}

RenderOutputs RenderPrepared(const RenderJob& job, const PreparedInputs& prepared) {
  const auto wall_start = Clock::now();
  LapTimer lap;
  if (job.output_dir.empty()) throw Error("render.params", "no output folder given", {.field = "output_dir"});
  if (!(job.fps >= 1.0 && job.fps <= 240.0)) {
    throw Error("render.params", "fps must be in [1, 240], got " + FormatNumber(job.fps), {.field = "fps"});
  }
  StagingDir staging(job.output_dir);
  const std::string dir = staging.path() + "/";
  RenderOutputs out;
  out.output_dir = job.output_dir;
  StageSeconds& stages = out.stages;
  stages.speech = prepared.speech_seconds;
  stages.predict = prepared.predict_seconds;
  out.audio_seconds = prepared.speech.duration_ms / 1000.0;
  auto write = [&](const std::string& name, const std::string& contents) {
    WriteFileAtomic(dir + name, contents);
    out.files.push_back(name);
  };

  write("speech.wav", prepared.wav_bytes);
  write("words.json", speech::EncodeTimingsJson({prepared.speech.text, prepared.speech.words,
                                                 prepared.speech.duration_ms, prepared.speech_source}));
  write("prediction.json",
        predictor::PredictionsToJson(prepared.predictor_name, prepared.predictor_meaningful, job.emotion,
                                     prepared.speech.text, prepared.predictions, prepared.overrides)
                .dump(2) +
            "\n");
  stages.output += lap.Lap();

  const std::string urdf = JobUrdfPath(job);
  const std::shared_ptr<const animation::Library> shared_library = JobLibrary(job);
  const animation::Library& library = *shared_library;
  out.library_name = library.name();
  out.remaps = library.remaps();
  const std::shared_ptr<const sim::SimModel> shared_model = JobModel(job);
  const sim::SimModel& model = *shared_model;
  schedule::ScheduleParams schedule_params;
  schedule_params.lead_ms = job.lead_ms;
  schedule_params.coarticulate = job.coarticulate;
  schedule_params.audio_end_ms = prepared.speech.duration_ms;
  schedule_params.overrides = prepared.overrides;
  schedule_params.beats = job.beats;
  // The samples are not kept through the playback (docs/rendering.md, "Memory"): decoded again for the scores.
  if (job.beats)
    schedule_params.beat_events =
        SpeechBeatEvents(DecodeMono(prepared.wav_bytes), prepared.speech.words, prepared.stresses);
  // The GL context, MuJoCo's render context, the static background and llvmpipe's shaders (the first frame) are
  // made on another thread while this one calibrates and schedules (espeak-ng forked in stage 1, before any GL
  // thread exists). The job waits for it before the playback; that wait counts in `setup`.
  // The pixel witness's calibration (check/pixel_pose.h) renders there too: the rest pose and the stroke pose of
  // every clip the schedule can choose, each with its joints probed.
  const int thumbnail_factor = ThumbnailFactor(job);
  // With job.resources the renderer may be a pooled one (warmed up before) and the witness a cached one.
  std::future<WarmRenderer> renderer_ready;
  if (job.video) {
    renderer_ready = std::async(std::launch::async, [&shared_model, &job, thumbnail_factor,
                                                     clips = JobClips(library, job.emotion, prepared.overrides)] {
      return JobRenderer(job, shared_model, clips, thumbnail_factor);
    });
  }
  stages.setup += lap.Lap();
  // The lags of the clips this emotion and these marks can play (the timeline is that of the whole library's).
  if (job.lag_compensation) {
    schedule_params.stroke_lag_ms = JobClipLags(job, shared_model, library, prepared.overrides);
    if (const animation::BeatStyle* style = library.BeatStyleFor(job.emotion); style && job.beats)
      schedule_params.beat_lag_ms = JobBeatLag(job, shared_model, *style);
  }
  stages.calibrate += lap.Lap();
  const VerifiedTimeline verified =
      BuildVerifiedTimeline(model, prepared.predictions, prepared.speech.words, job.emotion, library, schedule_params);
  const schedule::Timeline& timeline = verified.timeline;
  write("timeline.json", schedule::TimelineToJsonText(timeline));
  write("timeline.bml", schedule::TimelineToBml(timeline));
  write("captions.vtt", schedule::TimelineToWebVtt(timeline));
  if (job.progress) {
    std::fprintf(stderr, "[schedule] %zu gestures, %zu dropped (%zu after %d blend check%s in the simulation)\n",
                 timeline.gestures().size(), timeline.dropped().size(), verified.unreachable.size(), verified.rounds,
                 verified.rounds == 1 ? "" : "s");
    const schedule::BeatLayer& beats = timeline.beat_layer();
    if (!job.beats) std::fprintf(stderr, "[beats] off (--no-beats)\n");
    else if (!library.BeatStyleFor(job.emotion))
      std::fprintf(stderr, "[beats] none: the mapping has no beat style for %s\n",
                   std::string(EmotionName(job.emotion)).c_str());
    else
      std::fprintf(stderr,
                   "[beats] %zu beats on %zu speech events (%d inside iconic gestures, %d too fast on a gesture), "
                   "lag %.1f ms\n",
                   beats.beats().size(), schedule_params.beat_events.size(), beats.suppressed(), beats.too_fast(),
                   beats.lag_ms());
  }
  stages.schedule += lap.Lap();

  render::PlaybackParams playback;
  playback.duration_s = timeline.duration_s();
  playback.fps = job.fps;
  playback.render = job.video;
  playback.audio_path = dir + "speech.wav";
  if (job.video) {
    playback.video_path = dir + "video.mp4";
    playback.contact_sheet_path = dir + "contact_sheet.png";
  }
  playback.progress = job.progress;
  playback.encoding = render::EncodingOf(job.render.quality);
  // Ends on this thread, the one that renders with it (RendererLease).
  WarmRenderer renderer;
  if (renderer_ready.valid()) {
    stages.schedule += lap.Lap();
    renderer = renderer_ready.get();
    playback.renderer = renderer.renderer.get();
    stages.setup += lap.Lap();
  }
  const std::shared_ptr<const check::PixelWitness>& pixel_witness = renderer.pixel_witness;
  // Nothing that grows with the clip is kept (docs/rendering.md, "Memory"): the strokes are measured as the
  // playback runs, and the trajectory is written and resampled step by step.
  playback.record_trajectory = false;
  const std::vector<report::PlannedStroke> planned = PlannedStrokes(timeline);
  // Pixel timing works on label images about 160 px wide: enough to see the eyes move, cheap to render.
  check::StrokeMeter meter(planned, model,
                           {.pixel_witness = pixel_witness,
                            .thumbnail_factor = thumbnail_factor,
                            .keep_stroke_frames = job.keep_stroke_frames || job.video});  // the video check's
  if (job.video) playback.label_factor = thumbnail_factor;
  TrajectoryStreams streams(model, dir + "trajectory.csv", job.fps);
  // Its ffmpeg starts now and waits, so its start-up overlaps the playback.
  std::optional<check::DeliveredVideoCheck> video_check;
  if (job.video) video_check.emplace(speech::ReadWavInfo(dir + "speech.wav").sample_rate);
  const render::PlaybackResult result = PlayTimeline(model, timeline, playback, job.render, {&meter, &streams});
  if (job.video) {
    out.files.push_back("video.mp4");
    out.files.push_back("contact_sheet.png");
  }
  out.frames = result.frames;
  out.render_seconds = result.render_seconds;
  const render::PlaybackTimes& played = result.times;
  stages.setup += played.setup_s;
  stages.simulate += played.simulate_s;
  stages.render += played.render_s;
  stages.readback += played.readback_s;
  stages.measure += played.observe_s + played.labels_s;  // the pixel witness's segmentation renders too
  stages.output += played.write_s;
  stages.encode_wait += played.encode_wait_s;
  stages.encode += played.encode_cpu_s;
  // The rest of the playback (the loop itself, progress lines) stays in `other`.
  lap.Lap();

  out.report = meter.Report(job.fps);
  out.report.summary.sync = MeasureSync(DecodeMono(prepared.wav_bytes), streams.sync_positions(), job.progress);
  if (job.beats) {  // the beat layer's beats, count and rate; absent with --no-beats, as in renders made before it
    const schedule::BeatLayer& layer = timeline.beat_layer();
    out.report.beats.emplace();
    for (const schedule::ScheduledBeat& b : layer.beats())
      out.report.beats->push_back({.time_ms = b.time_ms,
                                   .amplitude = layer.PrimaryValue(b),
                                   .joint = layer.primary_joint(),
                                   .source = b.source,
                                   .word_index = b.word_index});
    const size_t beats = layer.beats().size();
    out.report.summary.sync->beats = static_cast<int>(beats);
    out.report.summary.sync->beats_per_second =
        timeline.duration_s() > 0.0 ? static_cast<double>(beats) / timeline.duration_s() : 0.0;
  }
  if (video_check) {
    out.report.video = CheckVideo(job, dir, meter, out.report.gestures.size(), result.frames, *video_check);
    out.report.summary.pass = report::TimingReportPasses(out.report);
  }
  stages.measure += lap.Lap();
  write("timing.json", report::TimingReportToJson(out.report).dump(2) + "\n");
  out.files.push_back("trajectory.csv");  // written by `streams` as the simulation ran
  stages.output += lap.Lap();
  // The same motion at the video rate for other tools: BVH (Blender, GENEA) and ROS 2 JointTrajectory JSON.
  out.motion = streams.TakeVideoMotion();
  write("trajectory.bvh", interchange::MotionToBvh(animation::LoadRobotKinematics(urdf), out.motion));
  write("trajectory.json", interchange::MotionToJointTrajectory(out.motion).dump(1) + "\n");
  // The review page and still are built from the files just written (docs/review-page.md).
  const review::ReviewFiles review_files = review::WriteReview(staging.path(), {.mapping = library.name()});
  out.files.insert(out.files.end(), review_files.names.begin(), review_files.names.end());
  stages.measure += lap.Lap();
  if (job.progress) {
    std::fprintf(stderr, "[review] review.html %.1f ms, timeline.png %.1f ms\n", review_files.html_ms,
                 review_files.png_ms);
  }

  for (size_t i = 0; job.keep_stroke_frames && i < out.report.gestures.size(); ++i) {
    if (const image::Image* frame = meter.stroke_frame(i)) {
      out.stroke_frames.push_back(*frame);
      out.stroke_frame_times_ms.push_back(meter.stroke_frame_time_s(i) * 1000.0);
    }
  }

  ThrowIfInterrupted();  // a signal during the last steps still means "discard this run"
  staging.Commit(out.files, kKnownOutputs);
  stages.output += lap.Lap();
  out.wall_seconds = std::chrono::duration<double>(Clock::now() - wall_start).count();
  out.total_seconds = out.wall_seconds + stages.speech + stages.predict;
  stages.other = std::max(
      0.0, out.total_seconds -
               (stages.speech + stages.predict + stages.setup + stages.calibrate + stages.schedule + stages.simulate +
                stages.render + stages.readback + stages.encode_wait + stages.measure + stages.output));
  return out;
}

RenderOutputs RunRenderJob(const RenderJob& job) { return RenderPrepared(job, PrepareSpeechAndPrediction(job)); }

}  // namespace gesture::pipeline
