// Plays a motion on the simulated robot: steps the physics at its fixed timestep, asks a MotionSource for joint
// targets (and eye-screen colours) at every step, records the joint trajectory, and renders frames at the
// video rate into an MP4 (with audio), optional PNG snapshots and a contact sheet.
//
//   PlaybackParams params{.duration_s = 3.0, .video_path = "out/video.mp4", .audio_path = "out/speech.wav"};
//   PlaybackResult result = Play(model, params, render_params, source);
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "image/image.h"
#include "render/renderer.h"
#include "sim/sim.h"

namespace gesture::render {

// Per-step command: targets has one entry per model joint (same order as SimModel::joints()).
struct MotionCommand {
  std::vector<double> targets;
  std::optional<Rgba> eye_color;  // applied to left_eye_screen and right_eye_screen when set
};
using MotionSource = std::function<void(double t, MotionCommand& command)>;

// Sees the playback while it runs, so that what measures or records it need not keep every step and frame
// (docs/rendering.md, "Memory"). Calls come in time order; at one time the frame comes before the step.
class PlaybackObserver {
 public:
  virtual ~PlaybackObserver() = default;
  virtual void OnStep(const sim::SimState& /*state*/) {}                // the initial state, then each step
  virtual void OnFrame(double /*t*/, const image::Image& /*frame*/) {}  // each rendered frame, shown at t
  // With PlaybackParams::label_factor > 0: the frame's segmentation (Renderer::RenderLabels), just before OnFrame,
  // for the frames an observer wants it for (a segmentation render costs about half a draft frame).
  virtual bool WantsLabels(double /*t*/) const { return false; }
  virtual void OnLabels(double /*t*/, const image::LabelImage& /*labels*/) {}
  virtual void OnEnd() {}  // after the last step
};

// How video_path is encoded (render::VideoParams without the per-video fields).
struct VideoEncoding {
  std::string preset = "veryfast";  // x264 preset
  int crf = 23;
  int threads = 0;       // x264 threads; 0: x264's default
  int queue_frames = 4;  // frames waiting for the writer thread; 0: write from the render loop
};

// The x264 settings of a quality: draft (timing checks, quick looks) encodes with `ultrafast` on one thread, about
// half veryfast's CPU time for a file about 5x the size (docs/rendering.md, "Video"); review and final `veryfast`.
VideoEncoding EncodingOf(Quality quality);

struct PlaybackParams {
  double duration_s = 1.0;
  double fps = 30.0;
  std::string keyframe = "home";       // initial pose
  bool render = true;                  // false: simulate and record only (no GL needed)
  std::string video_path;              // empty: no video
  std::string audio_path;              // WAV muxed into the video
  std::string contact_sheet_path;      // empty: none
  int contact_sheet_frames = 12;       // evenly spaced over the clip
  std::vector<double> snapshot_times;  // PNGs written as <snapshot_prefix><time ms>.png
  std::string snapshot_prefix;
  bool progress = false;          // a progress line on stderr
  int thumbnail_factor = 0;       // > 0: keep every frame downscaled by this factor (grows with the clip:
                                  // for long clips measure through a PlaybackObserver, check::StrokeMeter)
  bool record_trajectory = true;  // false: PlaybackResult::trajectory stays empty (observers see each step)
  bool frame_motion = false;      // fill PlaybackResult::frame_motion (one more downscale per frame)
  int label_factor = 0;           // > 0: a segmentation render at the frame size / this, to observers that want it
  VideoEncoding encoding;         // x264 settings and the writer queue for video_path
  // A renderer made beforehand (e.g. on another thread while the job schedules, Renderer::WarmUpAndRelease),
  // used instead of making one from render_params; not owned. Its size must be render_params' size.
  Renderer* renderer = nullptr;
};

// Where a playback's time went (steady clock). All but encode_cpu_s are spent on the calling thread, one after
// another; encode_cpu_s is the ffmpeg process's own CPU time, spent in parallel with them.
struct PlaybackTimes {
  double setup_s = 0.0;        // the GL context and scene, starting ffmpeg
  double simulate_s = 0.0;     // the motion source and the physics steps
  double render_s = 0.0;       // Renderer::Times::draw_s
  double readback_s = 0.0;     // Renderer::Times::readback_s
  double labels_s = 0.0;       // Renderer::Times::labels_s (the segmentation renders for observers)
  double observe_s = 0.0;      // the observers' OnStep/OnFrame/OnEnd, trajectory, frame_motion, thumbnails
  double write_s = 0.0;        // snapshots, the contact sheet's frames and PNG
  double encode_wait_s = 0.0;  // blocked on the encoder: a full frame queue, and its final flush (Finish)
  double encode_cpu_s = 0.0;   // ffmpeg's user + system CPU time
};

struct PlaybackResult {
  sim::Trajectory trajectory;            // every physics step (when PlaybackParams::record_trajectory)
  std::vector<double> frame_times_s;     // one per rendered frame
  std::vector<double> frame_motion;      // with PlaybackParams::frame_motion: mean abs pixel change from the
                                         // previous frame, at kMotionDownscale (0 for the first)
  std::vector<image::Image> thumbnails;  // every frame downscaled, when PlaybackParams::thumbnail_factor > 0
  int frames = 0;
  double render_seconds = 0.0;  // wall time spent rendering + encoding
  double total_seconds = 0.0;
  PlaybackTimes times;
};

// Throws on MuJoCo warnings (sim.warning), render and video errors. Outputs are written atomically.
// `observers` (not owned, may be empty) see every step and frame as it happens.
PlaybackResult Play(const sim::SimModel& model, const PlaybackParams& params, const RenderParams& render_params,
                    const MotionSource& source, const std::vector<PlaybackObserver*>& observers = {});

// PlaybackResult::frame_motion compares frames downscaled by this factor (motion energy, cheap and smooth).
inline constexpr int kMotionDownscale = 4;

}  // namespace gesture::render
