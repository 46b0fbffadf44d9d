#include "pipeline/render_job.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "animation/kinematics.h"
#include "animation/library.h"
#include "check/calibrate.h"
#include "core/error.h"
#include "core/file_util.h"
#include "core/interrupt.h"
#include "core/paths.h"
#include "interchange/bvh.h"
#include "interchange/joint_trajectory_json.h"
#include "pipeline/staging.h"
#include "predictor/prediction_json.h"
#include "predictor/predictor.h"
#include "review/review.h"
#include "render/playback.h"
#include "schedule/export.h"
#include "schedule/timeline.h"
#include "speech/timings_json.h"
#include "speech/wav.h"

namespace gesture::pipeline {
namespace {

namespace fs = std::filesystem;

// Every file a render can write; a successful run removes those it did not write this time (a --no-video run
// must not leave the previous run's video beside its new timing.json).
const std::vector<std::string> kKnownOutputs = {
    "speech.wav",  "words.json",     "prediction.json", "timeline.json",   "timeline.bml",   "captions.vtt",
    "video.mp4",   "contact_sheet.png", "timing.json",  "trajectory.csv",  "trajectory.bvh", "trajectory.json",
    "review.html", "timeline.png"};


size_t NearestFrame(const std::vector<double>& frame_times_s, double t_s) {
  const auto it = std::lower_bound(frame_times_s.begin(), frame_times_s.end(), t_s);
  if (it == frame_times_s.end()) return frame_times_s.size() - 1;
  const size_t i = static_cast<size_t>(it - frame_times_s.begin());
  if (i > 0 && t_s - frame_times_s[i - 1] < *it - t_s) return i - 1;
  return i;
}

}  // namespace

std::string JobRobotPath(const RenderJob& job) {
  return job.robot.empty() ? DataPath("robots/haru/scene.xml") : job.robot;
}

std::string JobUrdfPath(const RenderJob& job) {
  return job.urdf.empty() ? RobotUrdfPath(fs::path(JobRobotPath(job)).parent_path().string()) : job.urdf;
}

animation::Library LoadJobLibrary(const RenderJob& job) {
  return animation::LoadLibrary(job.mapping.empty() ? DataPath("animations/library.json") : job.mapping,
                                animation::LoadRobotLimits(JobUrdfPath(job)));
}

PreparedInputs PrepareSpeechAndPrediction(const RenderJob& job) {
  if (job.text.empty() && job.timings_path.empty()) {
    throw Error("cli.usage", "give --text, or --timings (with an optional --text to check it against)",
                {.field = "--text"});
  }
  PreparedInputs prepared;
  if (!job.timings_path.empty()) {
    prepared.speech = speech::ResolveTimings(speech::ReadTimingsFile(job.timings_path), job.text);
    if (!job.audio_path.empty()) {
      const speech::WavInfo info = speech::ReadWavInfo(job.audio_path);
      prepared.speech.duration_ms = std::max(prepared.speech.duration_ms, info.duration_ms());
      prepared.wav_bytes = ReadFile(job.audio_path);
      prepared.speech_source = "timings " + job.timings_path + ", audio " + job.audio_path;
    } else {
      prepared.wav_bytes = speech::EncodeWav(speech::MakeSilence(prepared.speech.duration_ms, 22050), 22050);
      prepared.speech_source = "timings " + job.timings_path + ", silent audio";
    }
  } else {
    if (!job.audio_path.empty()) {
      throw Error("cli.usage", "--audio needs --timings (the word timings of that recording)", {.field = "--audio"});
    }
    const auto synthesizer = speech::MakeEspeakSynthesizer(job.speech);
    const speech::Utterance utterance = synthesizer->Synthesize(job.text);
    prepared.wav_bytes = speech::EncodeWav(utterance.samples, utterance.sample_rate);
    prepared.speech_source = synthesizer->Describe();
    prepared.speech = {utterance.text, utterance.words, utterance.duration_ms()};
  }
  if (job.progress) {
    std::fprintf(stderr, "[speech] %zu words, %.0f ms (%s)\n", prepared.speech.words.size(),
                 prepared.speech.duration_ms, prepared.speech_source.c_str());
  }

  auto predictor = predictor::LoadPredictor(job.model);
  prepared.predictions = predictor->Predict(prepared.speech.text, job.emotion);
  prepared.predictor_name = predictor->name();
  prepared.predictor_meaningful = predictor->meaningful();
  if (job.progress) {
    int placed = 0;
    for (const auto& p : prepared.predictions) placed += p.placement ? 1 : 0;
    std::fprintf(stderr, "[predict] %s: %d of %zu words get a gesture\n", prepared.predictor_name.c_str(), placed,
                 prepared.predictions.size());
  }
  return prepared;
}

RenderOutputs RenderPrepared(const RenderJob& job, const PreparedInputs& prepared) {
  const auto wall_start = std::chrono::steady_clock::now();
  if (job.output_dir.empty()) throw Error("cli.usage", "no output folder given", {.field = "--output"});
  if (!(job.fps >= 1.0 && job.fps <= 240.0)) {
    throw Error("render.params", "fps must be in [1, 240], got " + std::to_string(job.fps), {.field = "fps"});
  }
  StagingDir staging(job.output_dir);
  const std::string dir = staging.path() + "/";
  RenderOutputs out;
  out.output_dir = job.output_dir;
  auto write = [&](const std::string& name, const std::string& contents) {
    WriteFileAtomic(dir + name, contents);
    out.files.push_back(name);
  };

  write("speech.wav", prepared.wav_bytes);
  write("words.json", speech::EncodeTimingsJson({prepared.speech.text, prepared.speech.words,
                                                 prepared.speech.duration_ms, prepared.speech_source}));
  write("prediction.json", predictor::PredictionsToJson(prepared.predictor_name, prepared.predictor_meaningful,
                                                        job.emotion, prepared.speech.text, prepared.predictions)
                                   .dump(2) +
                               "\n");

  const std::string urdf = JobUrdfPath(job);
  const animation::Library library = LoadJobLibrary(job);
  out.library_name = library.name();
  const sim::SimModel model = sim::SimModel::Load(JobRobotPath(job));
  schedule::ScheduleParams schedule_params;
  schedule_params.lead_ms = job.lead_ms;
  schedule_params.audio_end_ms = prepared.speech.duration_ms;
  if (job.lag_compensation) schedule_params.stroke_lag_ms = check::CalibrateStrokeLag(model, library);
  const schedule::Timeline timeline =
      schedule::BuildTimeline(prepared.predictions, prepared.speech.words, job.emotion, library, schedule_params);
  write("timeline.json", schedule::TimelineToJsonText(timeline));
  write("timeline.bml", schedule::TimelineToBml(timeline));
  write("captions.vtt", schedule::TimelineToWebVtt(timeline));
  if (job.progress) {
    std::fprintf(stderr, "[schedule] %zu gestures, %zu dropped\n", timeline.gestures().size(),
                 timeline.dropped().size());
  }

  std::vector<int> model_joint_of_timeline;
  for (const std::string& name : timeline.joint_names()) model_joint_of_timeline.push_back(model.JointIndex(name));

  render::PlaybackParams playback;
  playback.duration_s = timeline.duration_s();
  playback.fps = job.fps;
  playback.render = job.video;
  playback.audio_path = dir + "speech.wav";
  if (job.video) {
    playback.video_path = dir + "video.mp4";
    playback.contact_sheet_path = dir + "contact_sheet.png";
    // Pixel timing works on frames about 160 px wide: enough to see the eyes move, cheap to compare.
    playback.thumbnail_factor = std::max(1, job.render.width / kThumbnailWidth);
  }
  playback.progress = job.progress;
  schedule::TimelineSample pose;
  const render::PlaybackResult result =
      render::Play(model, playback, job.render, [&](double t, render::MotionCommand& command) {
        timeline.Sample(t, pose);
        for (size_t i = 0; i < pose.positions.size(); ++i) {
          command.targets[static_cast<size_t>(model_joint_of_timeline[i])] = pose.positions[i];
        }
        // Both eyes show one colour per frame (the renderer colours both screens); take the left eye's.
        command.eye_color = render::Rgba{static_cast<float>(pose.eyes.left.r), static_cast<float>(pose.eyes.left.g),
                                         static_cast<float>(pose.eyes.left.b), 1.0f};
      });
  if (job.video) {
    out.files.push_back("video.mp4");
    out.files.push_back("contact_sheet.png");
  }
  out.frames = result.frames;
  out.render_seconds = result.render_seconds;

  std::vector<check::PlannedStroke> planned;
  for (const schedule::ScheduledGesture& g : timeline.gestures()) {
    planned.push_back({.word = g.word, .word_index = g.word_index, .word_onset_ms = g.word_onset_ms, .clip = g.clip,
                       .stroke_joint = g.clip_ptr->stroke_joint(),
                       .stroke_direction = check::StrokeDirection(*g.clip_ptr), .start_ms = g.start_ms,
                       .planned_stroke_ms = g.planned_stroke_ms, .end_ms = g.end_ms});
  }
  out.report = check::MeasureTimings(planned, result, job.fps);
  write("timing.json", check::TimingReportToJson(out.report).dump(2) + "\n");
  write("trajectory.csv", result.trajectory.ToCsv());
  // The same motion at the video rate for other tools: BVH (Blender, GENEA) and ROS 2 JointTrajectory JSON.
  const interchange::JointMotion motion =
      interchange::ResampleAtFps(result.trajectory.joint_names, result.trajectory.time_s, result.trajectory.position,
                                 result.trajectory.velocity, job.fps);
  write("trajectory.bvh", interchange::MotionToBvh(animation::LoadRobotKinematics(urdf), motion));
  write("trajectory.json", interchange::MotionToJointTrajectory(motion).dump(1) + "\n");
  // The review page and still are built from the files just written (docs/review-page.md).
  const review::ReviewFiles review_files = review::WriteReview(staging.path(), {.mapping = library.name()});
  out.files.insert(out.files.end(), review_files.names.begin(), review_files.names.end());
  if (job.progress) {
    std::fprintf(stderr, "[review] review.html %.1f ms, timeline.png %.1f ms\n", review_files.html_ms,
                 review_files.png_ms);
  }

  if (!result.thumbnails.empty()) {
    for (const check::MeasuredStroke& g : out.report.gestures) {
      const double t_ms = g.frame_stroke_ms.value_or(g.sim_stroke_ms);
      const size_t i = NearestFrame(result.frame_times_s, t_ms / 1000.0);
      out.stroke_frames.push_back(result.thumbnails[i]);
      out.stroke_frame_times_ms.push_back(result.frame_times_s[i] * 1000.0);
    }
  }

  ThrowIfInterrupted();  // a signal during the last steps still means "discard this run"
  staging.Commit(out.files, kKnownOutputs);
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return out;
}

RenderOutputs RunRenderJob(const RenderJob& job) { return RenderPrepared(job, PrepareSpeechAndPrediction(job)); }

}  // namespace gesture::pipeline
