// Module pipeline: the main job as one function (RenderJob in, render folder out), staged outputs, sync scores.
// The main job as one function: a RenderJob (text or imported timings, emotion, predictor, mapping, robot,
// quality) in, a render folder and a RenderOutputs summary out. `gesture render`, `batch`, `regress`, `grid`
// and `render --compare` all go through it.
//
//   gesture::pipeline::RenderJob job;
//   job.text = "The huge wave crashed on the tiny boat.";
//   job.emotion = gesture::Emotion::kSurprise;
//   job.output_dir = "renders/wave";
//   gesture::pipeline::RenderOutputs out = gesture::pipeline::RunRenderJob(job);
//   out.report.summary.pass;  // every stroke inside the lenient band, and video.mp4 passed its check
//
// It runs in two stages, because speech must come first: espeak-ng synthesizes in a forked child, and a child
// should be forked before the process holds GL contexts or render threads.
//   PrepareSpeechAndPrediction(job) -> PreparedInputs   speech (audio + word timings) and per-word predictions;
//                                                         GL-free, writes nothing
//   RenderPrepared(job, prepared)   -> RenderOutputs    schedule, simulate, render, encode, measure; writes the
//                                                         output folder
// Callers that render one utterance several ways (a mapping grid, an A/B comparison) prepare once, optionally
// edit the predictions, and render each variant. Callers that render many (batch) prepare all first. Callers that
// render more than once share a RenderResources (RenderJob::resources), which loads the scene, library and
// predictor and calibrates each clip once.
//
// One outcome per run: every output is written into a staging folder inside the output folder and moved into
// place only when the whole job succeeded, so a failed run leaves the folder's previous contents as they were.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "animation/library.h"
#include "beats/beat_events.h"
#include "check/measure.h"
#include "core/emotion.h"
#include "core/types.h"
#include "image/image.h"
#include "interchange/joint_motion.h"
#include "render/renderer.h"
#include "speech/synthesizer.h"
#include "speech/timings.h"
#include "text/markup.h"

namespace gesture::pipeline {

class RenderResources;  // pipeline/render_resources.h

struct RenderJob {
  // What is said: a text to synthesize, or imported word timings (TextGrid/JSON) with an optional recording.
  // The text may carry gesture marks (docs/markup.md); they are removed before speech and prediction.
  std::string text;          // with timings_path: checked against the timed words (may be empty)
  std::string timings_path;  // Praat TextGrid or timings JSON (docs/timings-format.md)
  std::string audio_path;    // WAV matching timings_path; without it the video gets a silent track
  speech::SpeechParams speech;
  Emotion emotion = Emotion::kNeutral;

  std::string model;    // predictor: "" the default model, "baseline", or a model directory
  std::string mapping;  // animation library index; "" animations/library.json
  std::string robot;    // scene.xml; "" robots/haru/scene.xml
  std::string urdf;     // clip limits; "" <robot folder>/<name>.urdf

  double lead_ms = -80.0;        // planned stroke - word onset, inside the tight band
  bool lag_compensation = true;  // start clips earlier by their calibrated actuator lag (docs/scheduling.md)
  bool coarticulate = true;      // blend close gestures instead of dropping one (docs/scheduling.md, rule 5)
  bool video = true;             // false: simulate and measure only (no frames, no video, no contact sheet)
  bool beats = true;             // the beat layer under the iconic gestures (docs/scheduling.md, "Beat layer")
  render::RenderParams render;   // size, camera, quality
  double fps = 30.0;
  bool progress = true;  // progress lines on stderr
  // Keep RenderOutputs::stroke_frames (one thumbnail per gesture, for regress and grid); false for long renders
  // that do not need them (docs/rendering.md, "Memory"). With video the stroke meter keeps its own, one per
  // gesture, for the delivered video's check.
  bool keep_stroke_frames = true;

  std::string output_dir;

  // The scene, library, predictor and lags shared with other renders (pipeline/render_resources.h); null: this
  // render loads and measures them itself. The outputs are the same either way.
  std::shared_ptr<RenderResources> resources;
};

// Stage 1 result: what was said and what the predictor made of it. Editable before RenderPrepared.
struct PreparedInputs {
  speech::TimedText speech;    // text, word timings, duration
  std::string speech_source;   // "espeak-ng voice=...", or "timings FILE, audio FILE"
  std::string wav_bytes;       // speech.wav as written (the synthesized, imported or silent track)
  std::string predictor_name;  // "lexical-baseline", "perceiver models/predictor", ...
  bool predictor_meaningful = true;
  std::vector<WordPrediction> predictions;  // one per word of speech.text, with the overrides applied
  // The text's marks (text::ParseMarkup), by word of speech.text; RenderPrepared hands them to the scheduler
  // (forced clip or bin, per-word lead, forced gestures win overlaps). A caller that replaces the predictions
  // wholesale (the mapping grid) clears them.
  std::vector<text::WordOverride> overrides;
  std::vector<beats::Stress> stresses;  // the stressed syllables espeak-ng reported (none for imported timings)
  double speech_seconds = 0.0;          // synthesis (or reading the imported timings and audio)
  double predict_seconds = 0.0;         // loading the predictor and predicting (overrides included)
};

// Where a job's time went, in seconds of the steady clock (docs/rendering.md, "Stage times"). All but encode
// are spent one after another on the job's thread, so they add up to its wall time (`other` is the rest);
// encode is the ffmpeg process's CPU time, which runs in parallel with simulate/render/readback/measure.
struct StageSeconds {
  double speech = 0.0;       // PreparedInputs::speech_seconds
  double predict = 0.0;      // PreparedInputs::predict_seconds
  double setup = 0.0;        // mapping, scene, beat events, GL context and ffmpeg start
  double calibrate = 0.0;    // the actuator lag calibration (check::CalibrateStrokeLag, check::MeasureBeatLag)
  double schedule = 0.0;     // the timeline, its verification playbacks and the timeline exports
  double simulate = 0.0;     // motion source + physics steps of the main playback
  double render = 0.0;       // drawing the frames (render::Renderer::Times::draw_s)
  double readback = 0.0;     // reading them back (render::Renderer::Times::readback_s)
  double encode_wait = 0.0;  // blocked on the encoder (a full frame queue, the final flush)
  double measure = 0.0;      // stroke meter and trajectory streams during the playback, the report, synchrony
                             // scores, the delivered video's check, motion exports, review page
  double output = 0.0;       // writing the input files, timing.json, the contact sheet, committing the folder
  double other = 0.0;        // the job's wall time not in the stages above
  double encode = 0.0;       // ffmpeg's CPU time (user + system), in parallel
};

// Stage 2 result: the measured timings and where everything went.
struct RenderOutputs {
  std::string output_dir;
  report::TimingReport report;  // also written as timing.json
  std::string library_name;     // the mapping that was used
  // Its clips listed under another emotion or bin than their metadata names (animation::Library::remaps()).
  std::vector<animation::ClipRemap> remaps;
  int frames = 0;               // rendered frames (0 with video = false)
  double render_seconds = 0.0;  // rendering + encoding
  double wall_seconds = 0.0;    // the whole of RenderPrepared
  double total_seconds = 0.0;   // wall_seconds + the speech and predict stages
  double audio_seconds = 0.0;   // the speech's duration
  StageSeconds stages;
  std::vector<std::string> files;  // file names written into output_dir, in writing order
  // The joints' motion at the video rate (fps), as trajectory.bvh and trajectory.json hold it.
  interchange::JointMotion motion;
  // One low-resolution frame per gesture (report.gestures order), taken at its measured stroke (the frame
  // stroke when frames were measured, else the simulated one); empty with video = false.
  std::vector<image::Image> stroke_frames;
  std::vector<double> stroke_frame_times_ms;
};

// Throws Error "render.params" (neither text nor timings: field text; audio without timings: field audio_path), the
// markup errors (markup.*, with "text:LINE:COLUMN"; the mapping is loaded to check clip= and bin= names), and the
// speech/predictor errors.
PreparedInputs PrepareSpeechAndPrediction(const RenderJob& job);

// Throws the mapping, schedule, simulation, render and video errors; on any error the output folder keeps
// what it held before.
RenderOutputs RenderPrepared(const RenderJob& job, const PreparedInputs& prepared);

// The job's defaults resolved: its scene (robots/haru/scene.xml), its URDF (<robot folder>/<name>.urdf) and its
// mapping (animations/library.json), loaded and validated against that URDF. Throws the library's errors.
std::string JobRobotPath(const RenderJob& job);
std::string JobUrdfPath(const RenderJob& job);
animation::Library LoadJobLibrary(const RenderJob& job);

// PrepareSpeechAndPrediction then RenderPrepared.
RenderOutputs RunRenderJob(const RenderJob& job);

// Width of the low-resolution frames kept for stroke_frames and the pixel timing measurement.
inline constexpr int kThumbnailWidth = 160;

}  // namespace gesture::pipeline
