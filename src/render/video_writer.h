// Streams RGB frames to an ffmpeg child process that encodes H.264 (yuv420p, plays in browsers) into an MP4,
// optionally muxing a WAV track (AAC). The file appears under its final name only after Finish() succeeds.
//
//   VideoWriter video({.path = "out.mp4", .width = 640, .height = 480, .fps = 30, .audio_path = "speech.wav"});
//   for (...) video.AddFrame(renderer.Render(state));
//   video.Finish();
#pragma once

#include <sys/types.h>

#include <cstdio>
#include <string>

#include "image/image.h"

namespace gesture::render {

struct VideoParams {
  std::string path;        // output .mp4
  int width = 640;
  int height = 480;
  double fps = 30.0;
  std::string audio_path;  // WAV to mux; empty for a silent video
  int crf = 23;            // x264 quality (lower is better)
  std::string preset = "veryfast";
  std::string ffmpeg = "ffmpeg";
};

class VideoWriter {
 public:
  explicit VideoWriter(VideoParams params);
  ~VideoWriter();  // an unfinished video is discarded (child killed, temporary removed)
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // Throws Error "video.frame_size" on a size mismatch, "video.write" if ffmpeg died.
  void AddFrame(const image::Image& frame);
  // Closes the pipe, waits for ffmpeg, renames the temporary into place. Throws "video.encode" with ffmpeg's
  // log tail on failure.
  void Finish();
  int frames_written() const { return frames_; }

 private:
  void Abort();

  VideoParams params_;
  std::string temp_path_;
  std::string log_path_;
  FILE* pipe_ = nullptr;
  pid_t child_ = -1;
  int frames_ = 0;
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
