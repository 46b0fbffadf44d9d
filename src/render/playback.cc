#include "render/playback.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "core/error.h"
#include "core/interrupt.h"
#include "render/video_writer.h"

namespace gesture::render {

VideoEncoding EncodingOf(Quality quality) {
  VideoEncoding encoding;
  if (quality == Quality::kDraft) {
    encoding.preset = "ultrafast";
    encoding.threads = 1;
  }
  return encoding;
}

PlaybackResult Play(const sim::SimModel& model, const PlaybackParams& params, const RenderParams& render_params,
                    const MotionSource& source, const std::vector<PlaybackObserver*>& observers) {
  using Clock = std::chrono::steady_clock;
  const auto t_start = Clock::now();
  auto since = [](Clock::time_point from) { return std::chrono::duration<double>(Clock::now() - from).count(); };
  if (!(params.duration_s > 0.0) || !(params.fps > 0.0)) {
    throw Error("playback.params", "duration and fps must be positive");
  }
  PlaybackResult result;
  PlaybackTimes& times = result.times;
  sim::SimState state(model);
  state.ResetToKeyframe(params.keyframe);

  std::unique_ptr<Renderer> own_renderer;
  Renderer* renderer = nullptr;
  std::unique_ptr<VideoWriter> video;
  if (params.render) {
    if (params.renderer != nullptr) {
      if (params.renderer->params().width != render_params.width ||
          params.renderer->params().height != render_params.height) {
        throw Error("playback.params", "the given renderer's size differs from the render parameters'");
      }
      renderer = params.renderer;
    } else {
      own_renderer = std::make_unique<Renderer>(model, render_params);
      renderer = own_renderer.get();
    }
    if (!params.video_path.empty()) {
      video = std::make_unique<VideoWriter>(VideoParams{.path = params.video_path,
                                                        .width = render_params.width,
                                                        .height = render_params.height,
                                                        .fps = params.fps,
                                                        .audio_path = params.audio_path,
                                                        .crf = params.encoding.crf,
                                                        .preset = params.encoding.preset,
                                                        .threads = params.encoding.threads,
                                                        .queue_frames = params.encoding.queue_frames});
    }
  }
  const double draw_before = renderer ? renderer->times().draw_s : 0.0;
  const double readback_before = renderer ? renderer->times().readback_s : 0.0;
  const double labels_before = renderer ? renderer->times().labels_s : 0.0;
  const bool has_eyes = model.GeomId("left_eye_screen") >= 0 && model.GeomId("right_eye_screen") >= 0;
  times.setup_s = since(t_start);

  const double dt = model.timestep();
  const long total_steps = std::lround(params.duration_s / dt);
  const long total_frames = static_cast<long>(std::floor(params.duration_s * params.fps + 1e-9));
  const int sheet_every = std::max<long>(1, total_frames / std::max(1, params.contact_sheet_frames));
  std::vector<image::Image> sheet_frames;
  std::vector<double> snapshots = params.snapshot_times;
  image::Image previous_small;  // the previous frame at kMotionDownscale, so each frame is downscaled once
  MotionCommand command;
  std::vector<PlaybackObserver*> labelled;  // the observers that want this frame's segmentation
  command.targets.assign(model.joints().size(), 0.0);
  long next_frame = 0;
  double render_seconds = 0.0;

  for (long step = 0; step <= total_steps; ++step) {
    const double t = state.time();
    auto mark = Clock::now();
    // The command for [t, t + dt) also gives the eye colour of a frame shown at t.
    if (step < total_steps) source(t, command);
    times.simulate_s += since(mark);
    // Frames are rendered at the start of their interval: frame k shows the state at t = k / fps.
    if (next_frame < total_frames && t + 0.5 * dt >= static_cast<double>(next_frame) / params.fps) {
      ThrowIfInterrupted();  // SIGINT/SIGTERM: unwind, so the video writer kills ffmpeg and removes its temporary
      if (renderer) {
        const auto r0 = Clock::now();
        if (has_eyes && command.eye_color) {
          renderer->SetGeomColor("left_eye_screen", *command.eye_color);
          renderer->SetGeomColor("right_eye_screen", *command.eye_color);
        }
        image::Image frame = renderer->Render(state);
        labelled.clear();
        if (params.label_factor > 0) {
          for (PlaybackObserver* o : observers) {
            if (o->WantsLabels(t)) labelled.push_back(o);
          }
        }
        image::LabelImage labels;
        if (!labelled.empty()) labels = renderer->RenderLabels(state, params.label_factor);
        mark = Clock::now();
        for (PlaybackObserver* o : labelled) o->OnLabels(t, labels);
        if (params.frame_motion) {
          image::Image small = image::Downscale(frame, kMotionDownscale);
          result.frame_motion.push_back(previous_small.width > 0 ? image::CompareImages(previous_small, small).mean_abs
                                                                 : 0.0);
          previous_small = std::move(small);
        }
        if (params.thumbnail_factor > 0) result.thumbnails.push_back(image::Downscale(frame, params.thumbnail_factor));
        for (PlaybackObserver* o : observers) o->OnFrame(t, frame);
        times.observe_s += since(mark);
        mark = Clock::now();
        if (!params.contact_sheet_path.empty() && next_frame % sheet_every == 0 &&
            static_cast<int>(sheet_frames.size()) < params.contact_sheet_frames) {
          sheet_frames.push_back(frame);
        }
        for (auto it = snapshots.begin(); it != snapshots.end();) {
          if (*it <= t + 0.5 / params.fps) {
            char name[32];
            std::snprintf(name, sizeof(name), "%06ld.png", std::lround(*it * 1000.0));
            image::WritePng(params.snapshot_prefix + name, frame);
            it = snapshots.erase(it);
          } else {
            ++it;
          }
        }
        times.write_s += since(mark);
        // Last, so the frame moves into the writer's queue instead of being copied.
        if (video) video->AddFrame(std::move(frame));
        render_seconds += since(r0);
      }
      result.frame_times_s.push_back(t);
      ++next_frame;
      if (renderer && params.progress && (next_frame % 15 == 0 || next_frame == total_frames)) {
        std::fprintf(stderr, "\r[render] frame %ld/%ld  (%.1f fps)", next_frame, total_frames,
                     static_cast<double>(next_frame) / std::max(1e-9, render_seconds));
        if (next_frame == total_frames) std::fprintf(stderr, "\n");
      }
    }
    mark = Clock::now();
    if (params.record_trajectory) result.trajectory.Record(state);
    for (PlaybackObserver* o : observers) o->OnStep(state);
    times.observe_s += since(mark);
    if (step == total_steps) break;
    mark = Clock::now();
    for (size_t j = 0; j < command.targets.size(); ++j) {
      if (model.joints()[j].actuator_id >= 0) state.SetTargetByIndex(static_cast<int>(j), command.targets[j]);
    }
    state.Step();
    times.simulate_s += since(mark);
  }
  state.ThrowIfWarnings();
  auto mark = Clock::now();
  for (PlaybackObserver* o : observers) o->OnEnd();
  times.observe_s += since(mark);
  const auto r0 = Clock::now();
  if (video) video->Finish();
  mark = Clock::now();
  if (!sheet_frames.empty()) image::WritePng(params.contact_sheet_path, image::ContactSheet(sheet_frames));
  times.write_s += since(mark);
  render_seconds += since(r0);
  if (renderer) {  // a given renderer may have rendered before: count this playback's frames only
    times.render_s = renderer->times().draw_s - draw_before;
    times.readback_s = renderer->times().readback_s - readback_before;
    times.labels_s = renderer->times().labels_s - labels_before;
  }
  if (video) {
    times.encode_wait_s = video->wait_seconds();
    times.encode_cpu_s = video->encoder_cpu_seconds();
  }
  result.frames = static_cast<int>(result.frame_times_s.size());
  result.render_seconds = render_seconds;
  result.total_seconds = since(t_start);
  return result;
}

}  // namespace gesture::render
