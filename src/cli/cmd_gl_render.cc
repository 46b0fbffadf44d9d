// gesture render: the main job. Text + emotion (or imported timings + recording) -> speech, word timings,
// per-word predictions, a timeline of gestures from the animation library, the simulated robot playing it,
// a review video with the speech audio, and timing.json measuring every stroke against its word.
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "animation/library.h"
#include "check/calibrate.h"
#include "check/timing_report.h"
#include "cli/command.h"
#include "cli/render_options.h"
#include "core/emotion.h"
#include "core/error.h"
#include "core/file_util.h"
#include "core/paths.h"
#include "predictor/prediction_json.h"
#include "predictor/predictor.h"
#include "render/playback.h"
#include "schedule/export.h"
#include "schedule/timeline.h"
#include "speech/synthesizer.h"
#include "speech/timings.h"
#include "speech/timings_json.h"
#include "speech/wav.h"
#include "text/words.h"

namespace gesture::cli {
namespace {

struct RenderJobOptions {
  std::string text;
  std::string emotion;
  std::string output_dir;
  std::string timings;
  std::string audio;
  std::string model;    // predictor spec: "" default, "baseline", or a model directory
  std::string mapping;  // library index
  std::string urdf;
  std::string voice = "en-us";
  int rate_wpm = 160;
  double lead_ms = -80.0;
  bool no_video = false;
  bool no_lag_compensation = false;
  RenderOptions render;
};

// Speech first: espeak-ng runs in a child process, which must be forked before any GL context exists.
speech::TimedText PrepareSpeech(const RenderJobOptions& o, const std::string& wav_path, std::string& source) {
  if (!o.timings.empty()) {
    speech::TimedText timed = speech::ResolveTimings(speech::ReadTimingsFile(o.timings), o.text);
    if (!o.audio.empty()) {
      const speech::WavInfo info = speech::ReadWavInfo(o.audio);
      timed.duration_ms = std::max(timed.duration_ms, info.duration_ms());
      WriteFileAtomic(wav_path, ReadFile(o.audio));
      source = "timings " + o.timings + ", audio " + o.audio;
    } else {
      speech::WriteSilentWav(wav_path, timed.duration_ms);
      source = "timings " + o.timings + ", silent audio";
    }
    return timed;
  }
  if (!o.audio.empty()) {
    throw Error("cli.usage", "--audio needs --timings (the word timings of that recording)", {.field = "--audio"});
  }
  speech::SpeechParams params;
  params.voice = o.voice;
  params.rate_wpm = o.rate_wpm;
  const auto synthesizer = speech::MakeEspeakSynthesizer(params);
  const speech::Utterance utterance = synthesizer->Synthesize(o.text);
  speech::WriteWav(wav_path, utterance.samples, utterance.sample_rate);
  source = synthesizer->Describe();
  return {utterance.text, utterance.words, utterance.duration_ms()};
}

void RunRender(const RenderJobOptions& o) {
  if (o.text.empty() && o.timings.empty()) {
    throw Error("cli.usage", "give --text, or --timings (with an optional --text to check it against)", {.field = "--text"});
  }
  const Emotion emotion = ParseEmotion(o.emotion);
  const render::RenderParams render_params = o.render.ToRenderParams();
  const std::string robot_path = o.render.RobotPath();
  EnsureDirectory(o.output_dir);
  const std::string dir = o.output_dir + "/";

  std::string speech_source;
  const speech::TimedText speech = PrepareSpeech(o, dir + "speech.wav", speech_source);
  speech::WriteTimingsJson(dir + "words.json", {speech.text, speech.words, speech.duration_ms, speech_source});
  std::fprintf(stderr, "[speech] %zu words, %.0f ms (%s)\n", speech.words.size(), speech.duration_ms,
               speech_source.c_str());

  auto predictor = predictor::LoadPredictor(o.model);
  const std::vector<WordPrediction> predictions = predictor->Predict(speech.text, emotion);
  WriteFileAtomic(dir + "prediction.json", predictor::PredictionsToJson(*predictor, emotion, speech.text, predictions).dump(2) + "\n");
  int placed = 0;
  for (const auto& p : predictions) placed += p.placement ? 1 : 0;
  std::fprintf(stderr, "[predict] %s: %d of %zu words get a gesture\n", predictor->name().c_str(), placed,
               predictions.size());

  const std::string urdf =
      o.urdf.empty() ? RobotUrdfPath(std::filesystem::path(robot_path).parent_path().string()) : o.urdf;
  const animation::RobotLimits limits = animation::LoadRobotLimits(urdf);
  const animation::Library library =
      animation::LoadLibrary(o.mapping.empty() ? DataPath("animations/library.json") : o.mapping, limits);
  const sim::SimModel model = sim::SimModel::Load(robot_path);
  schedule::ScheduleParams schedule_params;
  schedule_params.lead_ms = o.lead_ms;
  schedule_params.audio_end_ms = speech.duration_ms;
  if (!o.no_lag_compensation) schedule_params.stroke_lag_ms = check::CalibrateStrokeLag(model, library);
  const schedule::Timeline timeline = schedule::BuildTimeline(predictions, speech.words, emotion, library, schedule_params);
  WriteFileAtomic(dir + "timeline.json", schedule::TimelineToJsonText(timeline));
  WriteFileAtomic(dir + "timeline.bml", schedule::TimelineToBml(timeline));
  WriteFileAtomic(dir + "captions.vtt", schedule::TimelineToWebVtt(timeline));
  std::fprintf(stderr, "[schedule] %zu gestures, %zu dropped\n", timeline.gestures().size(), timeline.dropped().size());

  std::vector<int> model_joint_of_timeline;
  for (const std::string& name : timeline.joint_names()) model_joint_of_timeline.push_back(model.JointIndex(name));

  render::PlaybackParams playback;
  playback.duration_s = timeline.duration_s();
  playback.fps = o.render.fps;
  playback.render = !o.no_video;
  playback.audio_path = dir + "speech.wav";
  if (!o.no_video) {
    playback.video_path = dir + "video.mp4";
    playback.contact_sheet_path = dir + "contact_sheet.png";
    // Pixel timing works on frames about 160 px wide: enough to see the eyes move, cheap to compare.
    playback.thumbnail_factor = std::max(1, render_params.width / 160);
  }
  playback.progress = true;
  schedule::TimelineSample pose;
  const auto result = render::Play(model, playback, render_params, [&](double t, render::MotionCommand& command) {
    timeline.Sample(t, pose);
    for (size_t i = 0; i < pose.positions.size(); ++i) {
      command.targets[static_cast<size_t>(model_joint_of_timeline[i])] = pose.positions[i];
    }
    // Both eyes show one colour per frame (the renderer colours both screens); take the left eye's.
    command.eye_color = render::Rgba{static_cast<float>(pose.eyes.left.r), static_cast<float>(pose.eyes.left.g),
                                     static_cast<float>(pose.eyes.left.b), 1.0f};
  });

  std::vector<check::PlannedStroke> planned;
  for (const schedule::ScheduledGesture& g : timeline.gestures()) {
    planned.push_back({.word = g.word, .word_index = g.word_index, .word_onset_ms = g.word_onset_ms, .clip = g.clip,
                       .stroke_joint = g.clip_ptr->stroke_joint(),
                       .stroke_direction = check::StrokeDirection(*g.clip_ptr), .start_ms = g.start_ms,
                       .planned_stroke_ms = g.planned_stroke_ms, .end_ms = g.end_ms});
  }
  const check::TimingReport report = check::MeasureTimings(planned, result, o.render.fps);
  WriteFileAtomic(dir + "timing.json", check::TimingReportToJson(report).dump(2) + "\n");
  WriteFileAtomic(dir + "trajectory.csv", result.trajectory.ToCsv());

  const check::TimingSummary& s = report.summary;
  std::printf("wrote %s: speech.wav words.json prediction.json timeline.json timeline.bml captions.vtt%s timing.json "
              "trajectory.csv\n",
              o.output_dir.c_str(), o.no_video ? "" : " video.mp4 contact_sheet.png");
  std::printf("%d gestures: %d tight, %d lenient, %d miss (mean delta %.1f ms, mean actuator lag %.1f ms)%s\n",
              s.gestures, s.tight, s.lenient, s.miss, s.mean_delta_ms, s.mean_sim_lag_ms, s.pass ? "" : "  FAIL");
  if (!o.no_video) {
    std::printf("%d frames at %.0f fps, %.1f s rendering+encoding (%.1f fps)\n", result.frames, o.render.fps,
                result.render_seconds, result.frames / std::max(1e-9, result.render_seconds));
  }
}

void RegisterRender(CLI::App& app) {
  auto o = std::make_shared<RenderJobOptions>();
  CLI::App* command = app.add_subcommand(
      "render",
      "The main job: speak a text (or use imported timings), predict gestures per word for an emotion, schedule\n"
      "clips from the animation library so each stroke lands on its word, play them on the simulated robot and\n"
      "render a review video. Writes into OUT: speech.wav, words.json, prediction.json, timeline.json,\n"
      "timeline.bml, captions.vtt, video.mp4, contact_sheet.png, timing.json, trajectory.csv.");
  command->add_option("--text", o->text, "Utterance (UTF-8); with --timings, checked against the timed words");
  command->add_option("--emotion", o->emotion, "One of " + ValidEmotionList())->required();
  command->add_option("-o,--output", o->output_dir, "Output folder (created if missing)")->required();
  command->add_option("--timings", o->timings, "Word timings from your TTS/aligner: Praat TextGrid or JSON "
                                               "(docs/timings-format.md)")
      ->check(CLI::ExistingFile);
  command->add_option("--audio", o->audio, "The recording that matches --timings (WAV); without it the video "
                                           "gets a silent track of the timings' length")
      ->check(CLI::ExistingFile);
  command->add_option("--model", o->model, "Predictor: a model directory or 'baseline' (default: the shipped "
                                           "model, else the lexical baseline)");
  command->add_option("--mapping", o->mapping, "Animation library index (default animations/library.json)")
      ->check(CLI::ExistingFile);
  command->add_option("--urdf", o->urdf, "Robot URDF for clip limits (default: <robot folder>/<name>.urdf)");
  command->add_option("--voice", o->voice, "espeak-ng voice")->capture_default_str();
  command->add_option("--rate", o->rate_wpm, "Speech rate, words per minute")->capture_default_str();
  command->add_option("--lead-ms", o->lead_ms, "Planned stroke - word onset, inside the tight band [-160, 0]")
      ->capture_default_str();
  command->add_flag("--no-video", o->no_video, "Simulate and measure only (no frames, no video)");
  command->add_flag("--no-lag-compensation", o->no_lag_compensation,
                    "Start clips at onset + lead - stroke without compensating the actuators' measured tracking "
                    "lag (docs/scheduling.md)");
  o->render.AddTo(*command);
  command->callback([o] { RunRender(*o); });
}

const Registrar kRegistrar("render", &RegisterRender);

}  // namespace
}  // namespace gesture::cli
