// The delivered video.mp4 read back, so an audio/video offset (AAC priming, an edit list), a dropped or duplicated
// frame, or a picture that is not the rendered one fails the render like a missed stroke (docs/timing-checks.md,
// "Delivered video"). One ffmpeg child decodes the file once: the frames at the measured strokes, the
// presentation time and count of every frame, and the audio track at speech.wav's rate; it can be started before
// the video exists (DeliveredVideoCheck), so its start-up is not waited for.
//
//   check::VideoCheckInput in{.video_path = dir + "video.mp4", .speech_wav_path = dir + "speech.wav",
//                             .fps = 30, .width = 640, .height = 480, .expected_frames = playback.frames,
//                             .thumbnail_factor = 4};
//   in.stroke_frames.push_back({.gesture = 0, .time_s = meter.stroke_frame_time_s(0), .image = meter.stroke_frame(0)});
//   report::VideoCheck v = check::CheckDeliveredVideo(in);
//   if (!v.pass) for (const std::string& why : v.failures) std::puts(why.c_str());
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "image/image.h"
#include "report/timing_report.h"

namespace gesture::check {

// A rendered frame's thumbnail as the stroke meter kept it (check::StrokeMeter::stroke_frame).
struct StrokeThumbnail {
  int gesture = 0;                      // index into the report's gestures (for messages)
  double time_s = 0.0;                  // when the frame was shown: frame round(time_s * fps) of the video
  const image::Image* image = nullptr;  // the frame downscaled by VideoCheckInput::thumbnail_factor; not owned
};

struct VideoCheckInput {
  std::string video_path;
  std::string speech_wav_path;  // the track the video should carry; "": a silent video, no audio is checked
  double fps = 30.0;
  int width = 0;  // the rendered frame size
  int height = 0;
  int expected_frames = 0;   // frames the playback rendered
  int thumbnail_factor = 1;  // the thumbnails are the frames downscaled by this (image::Downscale)
  std::vector<StrokeThumbnail> stroke_frames;
};

struct VideoCheckParams {
  double max_av_offset_ms = 1.0;  // |audio start - video start| as presented
  double max_audio_lag_ms = 1.0;  // |cross-correlation lag| of the decoded audio against speech.wav
  double lag_search_ms = 200.0;   // the lag is searched in [-this, +this]
  // Mean abs difference (0..255) of a decoded stroke frame, downscaled as the thumbnail was, to the thumbnail
  // (full-size thumbnails, factor 1, both at half size). x264's loss at crf 23, worst stroke of a render, measured
  // (draft = ultrafast / review = veryfast): the demo sentence 0.51 / 0.82 at 640x480, 0.41 / 0.56 at 1280x720,
  // 0.77 / 1.38 at 320x240, 0.95 / 1.97 at 160x120; three more sentences (surprise, anger, sadness) 0.47-0.54
  // draft at 640x480 and 1.69-1.80 review at 160x120. A frame three frames off a stroke differs by 2.7 to 4.8,
  // five off by 6 and more (tests/check's two nods): 3.0 passes every encoding above and fails a picture that is
  // not the rendered one.
  double max_stroke_frame_diff = 3.0;
  // A speech.wav onset matches a decoded one this many onset hops away (sync::OnsetParams::hop_length; one hop
  // is 23.2 ms at 22050 Hz).
  double onset_tolerance_hops = 1.0;
  // The fraction of speech.wav's onsets that must match. AAC makes weak onsets vanish: on the demo sentence 32 of
  // 35 match as delivered (three more sentences: 20 of 21, 24 of 24, 27 of 27), 31 and 30 with the audio 10 and
  // 20 ms late, 6 at 40 ms. (The lag itself is judged by the cross-correlation, to a fraction of a millisecond;
  // the onsets say the track is the speech at all.)
  double min_onset_match = 0.8;
  std::string ffmpeg = "ffmpeg";
};

// The check in two steps, so that ffmpeg's start-up (0.12 s here, most of it its dynamic loader: more than it
// takes to decode a short draft video) overlaps the playback: construct it before the video is written (ffmpeg
// starts and waits), Run it once the video is there.
class DeliveredVideoCheck {
 public:
  // `audio_rate`: speech.wav's sample rate (0: no speech.wav will be given). Throws Error "check.video_decode"
  // when params.ffmpeg is not in PATH.
  explicit DeliveredVideoCheck(int audio_rate, VideoCheckParams params = {});
  ~DeliveredVideoCheck();  // an ffmpeg that was not used is stopped
  DeliveredVideoCheck(const DeliveredVideoCheck&) = delete;
  DeliveredVideoCheck& operator=(const DeliveredVideoCheck&) = delete;

  // Decodes input.video_path and judges it (report::VideoCheck::failures says what failed; pass when none did).
  // Once. Throws Error "check.video_params" for a non-positive fps, size or thumbnail factor, a thumbnail that is
  // not the frame size downscaled by the factor, a speech.wav of another rate than audio_rate, or a second Run;
  // "check.video_decode" (naming the file, with ffmpeg's log) when ffmpeg cannot decode the video; the WAV
  // reader's errors for speech.wav.
  report::VideoCheck Run(const VideoCheckInput& input);

 private:
  struct Started;
  VideoCheckParams params_;
  int audio_rate_ = 0;
  std::unique_ptr<Started> started_;
};

// Both steps at once (speech.wav's rate read from its header).
report::VideoCheck CheckDeliveredVideo(const VideoCheckInput& input, const VideoCheckParams& params = {});

// The lag, in samples, at which `delayed` best matches `reference` (delayed[n + lag] ~ reference[n]), searched in
// [-max_lag, max_lag] (coarse on box-decimated signals, then at full rate around the best, parabolic refinement),
// and the normalized correlation there. Nullopt when either signal is all zeros.
struct AudioLag {
  double lag_samples = 0.0;
  double correlation = 0.0;
};
std::optional<AudioLag> CrossCorrelationLag(const std::vector<float>& reference, const std::vector<float>& delayed,
                                            int max_lag, int decimation);

}  // namespace gesture::check
