// gesture render: the main job. Text + emotion (or imported timings + recording) -> speech, word timings,
// per-word predictions, a timeline of gestures from the animation library, the simulated robot playing it,
// a review video with the speech audio, and timing.json measuring every stroke against its word.
#include <algorithm>
#include <chrono>
#include <cstdio>

#include "check/measure.h"
#include "cli/command.h"
#include "cli/number_option.h"
#include "cli/render_options.h"
#include "cli/usage_error.h"
#include "core/emotion.h"
#include "mapping/compare.h"
#include "pipeline/render_job.h"
#include "pipeline/render_stats.h"

namespace gesture::cli {
namespace {

struct RenderJobOptions {
  pipeline::RenderJob job;  // the flags that set a job field directly; ToJob adds the rest
  std::string emotion;
  bool no_video = false;
  bool no_lag_compensation = false;
  bool no_coarticulation = false;
  bool no_beats = false;
  bool strict = false;
  std::string compare;     // a second mapping: render both on the same speech and predictions
  std::string stats_json;  // speed figures (docs/rendering.md, "Stage times")
  RenderOptions render;

  pipeline::RenderJob ToJob() const {
    pipeline::RenderJob out = job;
    out.emotion = ParseEmotion(emotion);
    out.lag_compensation = !no_lag_compensation;
    out.coarticulate = !no_coarticulation;
    out.video = !no_video;
    out.beats = !no_beats;
    render.ApplyTo(out);
    out.keep_stroke_frames = false;  // only regress and grid use them; a long render stays flat in memory
    return out;
  }
};

void RunCompare(const RenderJobOptions& o, const pipeline::RenderJob& job) {
  const mapping::ComparisonResult r = mapping::CompareMappings(job, o.compare, job.output_dir);
  std::printf("%s", mapping::ChangesToMarkdown(r).c_str());
  std::printf("wrote %s: A/ B/ changes.json changes.md%s\n", job.output_dir.c_str(),
              job.video ? " side_by_side.mp4" : "");
  if (o.strict && !(r.summary_a.pass && r.summary_b.pass)) {
    std::fflush(stdout);
    throw ExitCode{1, "timing check failed on one side (--strict); see A/timing.json and B/timing.json"};
  }
}

void RunRender(const RenderJobOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const pipeline::RenderJob job = o.ToJob();
  if (!o.compare.empty()) {
    if (!o.stats_json.empty()) {
      throw ExitCode{2, "--stats-json times one render; it cannot be combined with --compare"};
    }
    return RunCompare(o, job);
  }
  const pipeline::RenderOutputs out = pipeline::RunRenderJob(job);
  const pipeline::RenderStats stats =
      pipeline::StatsOf(job, out, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  std::fprintf(stderr, "%s\n", pipeline::StagesLine(stats).c_str());
  if (!o.stats_json.empty()) pipeline::WriteRenderStats(o.stats_json, stats);
  std::printf("wrote %s:", job.output_dir.c_str());
  for (const std::string& name : out.files) std::printf(" %s", name.c_str());
  std::printf("\n");
  const report::TimingSummary& s = out.report.summary;
  std::printf("%d gestures: %d tight, %d lenient, %d miss (mean delta %.1f ms, mean actuator lag %.1f ms)%s\n",
              s.gestures, s.tight, s.lenient, s.miss, s.mean_delta_ms, s.mean_sim_lag_ms, s.pass ? "" : "  FAIL");
  if (job.video) {
    std::printf("%d frames at %.0f fps, %.1f s rendering+encoding (%.1f fps)\n", out.frames, job.fps,
                out.render_seconds, out.frames / std::max(1e-9, out.render_seconds));
  }
  // The two witnesses judged as `gesture check` judges them by default.
  const std::vector<int> apart = report::GesturesDisagreeing(out.report, report::DefaultMaxDisagreementMs(out.report));
  if (s.max_sim_frame_disagreement_ms || s.frames_unmeasured > 0) {
    std::printf(
        "frame witness: max %.1f ms from the simulation, %zu more than a frame apart, %d without a frame "
        "stroke (timing.json frame_reason)\n",
        s.max_sim_frame_disagreement_ms.value_or(0.0), apart.size(), s.frames_unmeasured);
  }
  if (o.strict && (!s.pass || !apart.empty())) {
    std::fflush(stdout);
    throw ExitCode{1, !s.pass
                          ? "timing check failed: a stroke is outside the lenient band or the video failed its "
                            "check (--strict); see timing.json"
                          : "timing check failed: the frame and simulated strokes of " + std::to_string(apart.size()) +
                                " gesture(s) are more than a frame apart "
                                "(--strict); see timing.json"};
  }
}

void AddRenderOptions(CLI::App& command, RenderJobOptions& o) {
  command.description(
      "The main job: speak a text (or use imported timings), predict gestures per word for an emotion, schedule\n"
      "clips from the animation library so each stroke lands on its word, play them on the simulated robot and\n"
      "render a review video. Writes into OUT: speech.wav, words.json, prediction.json, timeline.json,\n"
      "timeline.bml, captions.vtt, video.mp4, contact_sheet.png, timing.json, trajectory.csv, review.html (open\n"
      "it in a browser: video, timeline, offsets table), timeline.png (the timeline as a still), and the motion\n"
      "as trajectory.bvh (Blender, GENEA) and trajectory.json (ROS 2 JointTrajectory; docs/exports.md).");
  command.add_option("--text", o.job.text,
                     "Utterance (UTF-8), may carry gesture marks (<mark name=\"gesture:force\"/>, docs/markup.md); "
                     "with --timings, checked against the timed words");
  RequireEmotion(command.add_option("--emotion", o.emotion, "One of " + ValidEmotionList())->required());
  command.add_option("-o,--output", o.job.output_dir, "Output folder (created if missing)")->required();
  RequireExistingFile(command.add_option("--timings", o.job.timings_path,
                                         "Word timings from your TTS/aligner: Praat TextGrid or JSON "
                                         "(docs/timings-format.md)"));
  RequireExistingFile(command.add_option("--audio", o.job.audio_path,
                                         "The recording that matches --timings (WAV); without it the video "
                                         "gets a silent track of the timings' length"));
  command.add_option("--model", o.job.model,
                     "Predictor: a model directory or 'baseline' (default: what "
                     "models/default.json names, the lexical baseline)");
  RequireExistingFile(
      command.add_option("--mapping", o.job.mapping, "Animation library index (default animations/library.json)"));
  command.add_option("--urdf", o.job.urdf, "Robot URDF for clip limits (default: <robot folder>/<name>.urdf)");
  command.add_option("--voice", o.job.speech.voice, "espeak-ng voice")->capture_default_str();
  AddNumber(command, "--rate", o.job.speech.rate_wpm, "Speech rate, words per minute", {80, 450});
  AddNumber(command, "--lead-ms", o.job.lead_ms, "Planned stroke - word onset, inside the tight band", {-160, 0});
  command.add_flag("--no-video", o.no_video, "Simulate and measure only (no frames, no video)");
  command.add_flag("--strict", o.strict,
                   "Exit 1 when any stroke falls outside the lenient band, the frame and simulated strokes of a "
                   "gesture are more than a frame apart, or the video fails its check (those of `gesture check`)");
  command.add_flag("--no-lag-compensation", o.no_lag_compensation,
                   "Start clips at onset + lead - stroke without compensating the actuators' measured tracking "
                   "lag (docs/scheduling.md)");
  command.add_flag("--no-coarticulation", o.no_coarticulation,
                   "Drop the weaker of two overlapping gestures instead of blending one stroke into the next "
                   "(docs/scheduling.md, rule 5)");
  command.add_flag("--no-beats", o.no_beats,
                   "Play the iconic gestures over the idle layer only, without the beat layer that moves the head "
                   "on the speech's rhythm (docs/scheduling.md, \"Beat layer\")");
  RequireExistingFile(
      command.add_option("--compare", o.compare,
                         "A second mapping (library index): render --mapping (A) and this (B) on the same speech and "
                         "predictions into OUT/A and OUT/B, plus side_by_side.mp4 and changes.json/.md (what changed "
                         "per gesture)"));
  command.add_option("--stats-json", o.stats_json,
                     "Write the speed figures to FILE: audio and wall seconds, frames, wall/audio and the seconds "
                     "of each stage (docs/rendering.md, \"Stage times\")");
  o.render.AddTo(command);
}

const Registrar kRegistrar(
    "render", "the main job: speech, predictions, timeline, simulation, video and timing check of one text",
    &AddRenderOptions, &RunRender);

}  // namespace
}  // namespace gesture::cli
