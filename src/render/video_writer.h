// Streams RGB frames to an ffmpeg child process that encodes H.264 (yuv420p, plays in browsers) into an MP4,
// optionally muxing a WAV track (AAC). The file appears under its final name only after Finish() succeeds.
// Frames are handed to a writer thread through a bounded FrameQueue (VideoParams::queue_frames), so the caller
// renders the next frame while the pipe takes this one; a dead ffmpeg surfaces at the next AddFrame or Finish.
//
//   VideoWriter video({.path = "out.mp4", .width = 640, .height = 480, .fps = 30, .audio_path = "speech.wav"});
//   for (...) video.AddFrame(renderer.Render(state));
//   video.Finish();
#pragma once

#include <sys/types.h>

#include <memory>
#include <string>

#include "image/image.h"
#include "render/frame_queue.h"

namespace gesture::render {

struct VideoParams {
  std::string path;  // output .mp4
  int width = 640;
  int height = 480;
  double fps = 30.0;
  std::string audio_path;  // WAV to mux; empty for a silent video
  int crf = 23;            // x264 quality (lower is better)
  std::string preset = "veryfast";
  int threads = 0;                // x264 threads; 0: x264's default (1.5 per core)
  int queue_frames = 4;           // frames waiting for the writer thread; 0: write on the caller's thread
  std::string ffmpeg = "ffmpeg";  // the program; tests substitute a script that reads stdin
};

class VideoWriter {
 public:
  explicit VideoWriter(VideoParams params);
  ~VideoWriter();  // an unfinished video is discarded (child killed, temporary removed)
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // Throws Error "video.frame_size" on a size mismatch, "video.write" if ffmpeg died (with a queue: it is
  // noticed at the first AddFrame or Finish after the write failed). Either error discards the video.
  void AddFrame(const image::Image& frame);
  void AddFrame(image::Image&& frame);
  // Waits for the queued frames, closes the pipe, waits for ffmpeg, renames the temporary into place. Throws
  // "video.write" as AddFrame, "video.encode" with ffmpeg's log tail when ffmpeg fails.
  void Finish();
  int frames_written() const { return frames_; }  // frames accepted by AddFrame

  // Time spent by the caller blocked on the encoder: AddFrame waiting for room in the queue (or writing, with
  // queue_frames = 0) plus Finish.
  double wait_seconds() const;
  // After Finish: the CPU time (user + system) of the ffmpeg process, which encodes in parallel.
  double encoder_cpu_seconds() const { return encoder_cpu_s_; }

 private:
  void Abort();
  void Write(const image::Image& frame);  // the whole frame into the pipe; throws "video.write"

  VideoParams params_;
  std::string temp_path_;
  std::string log_path_;
  int fd_ = -1;  // the pipe to ffmpeg's stdin
  pid_t child_ = -1;
  int frames_ = 0;
  std::unique_ptr<FrameQueue> queue_;
  double sync_wait_s_ = 0.0;  // AddFrame without a queue, and Finish
  double encoder_cpu_s_ = 0.0;
};

// Video facts read back with ffprobe (used by tests and `gesture` to report what was written).
struct VideoInfo {
  int width = 0;
  int height = 0;
  int frames = 0;
  double duration_s = 0.0;
  std::string video_codec;
  std::string pixel_format;
  bool has_audio = false;
  std::string audio_codec;
};
// Throws Error "video.probe" when ffprobe fails.
VideoInfo ProbeVideo(const std::string& path);

}  // namespace gesture::render
