#include "check/video_check.h"

#include <stdlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>

#include "core/error.h"
#include "core/file_util.h"
#include "core/format.h"
#include "core/subprocess.h"
#include "speech/wav.h"
#include "sync_metrics/onsets.h"

namespace gesture::check {
namespace {

namespace fs = std::filesystem;

constexpr const char* kParams = "check.video_params";
constexpr const char* kDecode = "check.video_decode";

// A folder under the system's temporary folder for ffmpeg's outputs, removed with everything in it.
class ScratchDir {
 public:
  ScratchDir() {
    std::string pattern = (fs::temp_directory_path() / "gesture_video_check_XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) throw Error(kDecode, "cannot create a temporary folder for ffmpeg");
    path_ = pattern;
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  std::string File(const std::string& name) const { return (fs::path(path_) / name).string(); }

 private:
  std::string path_;
};

// What one ffmpeg run decoded.
struct Decoded {
  int frames = 0;
  double video_start_s = 0.0;           // presentation time of the first frame
  std::optional<double> audio_start_s;  // of the first decoded audio sample; nullopt: no audio was decoded
  std::string stroke_rgb;               // the selected frames, rgb24, in frame order
  std::vector<float> audio;             // mono at speech.wav's rate, placed at presentation time 0
};

// framecrc lines: "#tb <stream>: <num>/<den>" and "<stream>, <dts>, <pts>, <duration>, <size>, <crc>". Stream 0 is
// the video, stream 1 (when mapped) the audio.
void ParseFrameList(const std::string& text, const std::string& video_path, Decoded& out) {
  std::map<int, double> time_base;
  std::map<int, long long> first_pts;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    int stream = 0;
    long long num = 0, den = 0, dts = 0, pts = 0;
    if (std::sscanf(line.c_str(), "#tb %d: %lld/%lld", &stream, &num, &den) == 3 && den > 0) {
      time_base[stream] = static_cast<double>(num) / static_cast<double>(den);
    } else if (line[0] != '#' && std::sscanf(line.c_str(), "%d, %lld, %lld", &stream, &dts, &pts) == 3) {
      if (stream == 0) ++out.frames;
      const auto it = first_pts.find(stream);
      if (it == first_pts.end() || pts < it->second) first_pts[stream] = pts;
    }
  }
  if (!first_pts.count(0) || !time_base.count(0)) {
    throw Error(kDecode, "ffmpeg decoded no video frame", {.file = video_path});
  }
  out.video_start_s = static_cast<double>(first_pts[0]) * time_base[0];
  if (first_pts.count(1) && time_base.count(1)) out.audio_start_s = static_cast<double>(first_pts[1]) * time_base[1];
}

// One decoding pass over a video (ffmpeg decodes each stream once for all its outputs), started before the
// video exists: ffmpeg reads the video's name from stdin (a concat list, whose demuxer then opens the file itself,
// seekable) and the frame selection from a filter script, which it reads only after its input is open. Outputs:
// the selected frames as rgb24, the list of every frame with its presentation time (the video cropped to 2x2, so
// nothing large is written), and with `audio_rate` > 0 the audio as mono s16le at that rate, padded or trimmed so
// that its first sample is presentation time 0 (-copyts keeps the file's own times; the concat demuxer moves
// every stream by the same amount, when at all).
class Decoder {
 public:
  Decoder(int audio_rate, const std::string& ffmpeg) : audio_rate_(audio_rate), process_(Argv(ffmpeg)) {}

  std::optional<Decoded> Finish(const std::string& video_path, const std::vector<int>& frame_indices,
                                std::string* log) {
    std::string select;
    for (int k : frame_indices) {
      if (!select.empty()) select += '+';
      select.append("eq(n\\,").append(std::to_string(k)).append(")");
    }
    WriteFileAtomic(scratch_.File("select.txt"), "select=" + (select.empty() ? std::string("0") : select));
    std::string path = fs::absolute(video_path).string(), quoted;
    for (char c : path) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    const ProcessResult run = process_.Finish("ffconcat version 1.0\nfile 'file:" + quoted + "'\n");
    if (run.exit_code != 0) {
      const size_t kept = 1500;
      *log = run.output.size() > kept ? std::string("...").append(run.output, run.output.size() - kept) : run.output;
      return std::nullopt;
    }
    Decoded out;
    ParseFrameList(ReadFile(scratch_.File("frames.txt")), video_path, out);
    out.stroke_rgb = ReadFile(scratch_.File("strokes.rgb"), kMaxDataFileBytes);
    if (audio_rate_ > 0) {
      const std::string pcm = ReadFile(scratch_.File("audio.pcm"), kMaxDataFileBytes);
      out.audio.resize(pcm.size() / 2);
      for (size_t i = 0; i < out.audio.size(); ++i) {
        const auto lo = static_cast<uint8_t>(pcm[2 * i]), hi = static_cast<uint8_t>(pcm[2 * i + 1]);
        out.audio[i] = static_cast<float>(static_cast<int16_t>(lo | (hi << 8)) / 32768.0);
      }
    }
    return out;
  }

 private:
  std::vector<std::string> Argv(const std::string& ffmpeg) const {
    // One decoder thread and one filter thread: a quarter less CPU than ffmpeg's defaults for these short files.
    std::vector<std::string> argv = {ffmpeg,
                                     "-nostdin",
                                     "-hide_banner",
                                     "-loglevel",
                                     "error",
                                     "-copyts",
                                     "-vsync",
                                     "passthrough",
                                     "-filter_threads",
                                     "1",
                                     "-threads",
                                     "1",
                                     "-protocol_whitelist",
                                     "file,pipe",
                                     "-f",
                                     "concat",
                                     "-safe",
                                     "0",
                                     "-i",
                                     "pipe:0"};
    // Exact rounding and full chroma interpolation into RGB: about half the error of swscale's fast default
    // against the rendered frames (0.5 instead of 1.3 mean abs at 640x480).
    argv.insert(argv.end(),
                {"-map", "0:v:0", "-filter_script:v", scratch_.File("select.txt"), "-sws_flags",
                 "accurate_rnd+full_chroma_int", "-f", "rawvideo", "-pix_fmt", "rgb24", scratch_.File("strokes.rgb")});
    argv.insert(argv.end(), {"-map", "0:v:0"});
    if (audio_rate_ > 0) argv.insert(argv.end(), {"-map", "0:a:0", "-c:a", "pcm_s16le"});
    argv.insert(argv.end(), {"-vf", "crop=2:2:0:0", "-enc_time_base:v", "-1", "-c:v", "rawvideo", "-f", "framecrc",
                             scratch_.File("frames.txt")});
    if (audio_rate_ > 0) {
      argv.insert(argv.end(), {"-map", "0:a:0", "-af", "aresample=async=1:first_pts=0", "-ac", "1", "-ar",
                               std::to_string(audio_rate_), "-f", "s16le", scratch_.File("audio.pcm")});
    }
    return argv;
  }

  ScratchDir scratch_;
  int audio_rate_ = 0;
  StartedProcess process_;
};

std::vector<float> MonoOf(const speech::WavAudio& wav) {
  const int channels = std::max(1, wav.info.channels);
  std::vector<float> mono(wav.samples.size() / static_cast<size_t>(channels));
  for (size_t i = 0; i < mono.size(); ++i) {
    double sum = 0.0;
    for (int c = 0; c < channels; ++c) sum += wav.samples[i * static_cast<size_t>(channels) + static_cast<size_t>(c)];
    mono[i] = static_cast<float>(sum / channels / 32768.0);
  }
  return mono;
}

// sum_n a[n] * b[n + lag] over the n where both exist: eight float lanes (the compiler vectorizes them) summed
// into a double every block, so a long track loses no precision.
double Correlate(const std::vector<float>& a, const std::vector<float>& b, long lag) {
  const long begin = std::max(0L, -lag);
  const long end = std::min(static_cast<long>(a.size()), static_cast<long>(b.size()) - lag);
  const float* x = a.data();
  const float* y = b.data() + lag;
  double sum = 0.0;
  for (long block = begin; block < end; block += 4096) {
    const long stop = std::min(end, block + 4096);
    float lanes[8] = {};
    long n = block;
    for (; n + 8 <= stop; n += 8) {
      for (int k = 0; k < 8; ++k) lanes[k] += x[n + k] * y[n + k];
    }
    for (; n < stop; ++n) lanes[0] += x[n] * y[n];
    for (float lane : lanes) sum += lane;
  }
  return sum;
}

std::vector<float> BoxDecimate(const std::vector<float>& x, int factor) {
  std::vector<float> out(x.size() / static_cast<size_t>(factor));
  for (size_t i = 0; i < out.size(); ++i) {
    float sum = 0.0f;
    for (int k = 0; k < factor; ++k) sum += x[i * static_cast<size_t>(factor) + static_cast<size_t>(k)];
    out[i] = sum / static_cast<float>(factor);
  }
  return out;
}

void Fail(report::VideoCheck& v, std::string message) { v.failures.push_back(std::move(message)); }

std::string Ms(double ms) { return FormatFixed(ms, 1) + " ms"; }

void CheckStrokeFrames(const VideoCheckInput& in, const VideoCheckParams& params, const Decoded& decoded,
                       const std::vector<int>& selected, report::VideoCheck& v) {
  const size_t frame_bytes = static_cast<size_t>(in.width) * static_cast<size_t>(in.height) * 3;
  std::map<int, size_t> offset_of;  // frame index -> byte offset in decoded.stroke_rgb
  for (int k : selected) {
    if (k < decoded.frames) offset_of[k] = offset_of.size() * frame_bytes;
  }
  if (decoded.stroke_rgb.size() != offset_of.size() * frame_bytes) {
    Fail(v, "the decoded stroke frames are not " + std::to_string(in.width) + "x" + std::to_string(in.height) + " (" +
                std::to_string(decoded.stroke_rgb.size()) + " bytes for " + std::to_string(offset_of.size()) +
                " frames)");
    v.stroke_frames_match = false;
    return;
  }
  for (const StrokeThumbnail& t : in.stroke_frames) {
    const int k = static_cast<int>(std::lround(t.time_s * in.fps));
    const std::string which = "stroke frame of gesture " + std::to_string(t.gesture) + " (" + Ms(t.time_s * 1000.0) +
                              ", frame " + std::to_string(k) + ")";
    const auto it = offset_of.find(k);
    if (it == offset_of.end()) {
      Fail(v, which + " is past the video's " + std::to_string(decoded.frames) + " frames");
      v.stroke_frames_match = false;
      continue;
    }
    image::Image frame(in.width, in.height);
    std::copy_n(decoded.stroke_rgb.begin() + static_cast<long>(it->second), frame_bytes, frame.rgb.begin());
    // Full-size thumbnails are compared at half size, as larger ones are in effect: yuv420p's chroma is 2x2.
    const int half = in.thumbnail_factor == 1 ? 2 : 1;
    const double diff = image::CompareImages(image::Downscale(image::Downscale(frame, in.thumbnail_factor), half),
                                             image::Downscale(*t.image, half))
                            .mean_abs;
    ++v.stroke_frames;
    v.max_stroke_frame_diff = std::max(v.max_stroke_frame_diff, diff);
    if (diff > params.max_stroke_frame_diff) {
      Fail(v, which + " differs from the rendered one: mean abs " + FormatFixed(diff, 2) + " > " +
                  FormatFixed(params.max_stroke_frame_diff, 2));
      v.stroke_frames_match = false;
    }
  }
}

void CheckAudio(const VideoCheckParams& params, const Decoded& decoded, const std::vector<float>& speech, int rate,
                report::VideoCheck& v) {
  v.av_offset_ms = 1000.0 * (*decoded.audio_start_s - decoded.video_start_s);
  if (std::abs(*v.av_offset_ms) > params.max_av_offset_ms) {
    Fail(v, "audio/video offset " + FormatSignedFixed(*v.av_offset_ms, 1) + " ms: the audio starts at " +
                Ms(1000.0 * *decoded.audio_start_s) + ", the first frame at " + Ms(1000.0 * decoded.video_start_s) +
                " (limit " + Ms(params.max_av_offset_ms) + ")");
  }
  const bool speech_silent = std::all_of(speech.begin(), speech.end(), [](float s) { return s == 0.0f; });
  const int max_lag = static_cast<int>(std::lround(params.lag_search_ms * rate / 1000.0));
  const std::optional<AudioLag> lag = CrossCorrelationLag(speech, decoded.audio, max_lag, std::max(1, rate / 1400));
  if (lag) {
    // The decoded track starts at presentation time 0; a player shows the first frame at video_start.
    v.audio_lag_ms = 1000.0 * (lag->lag_samples / rate - decoded.video_start_s);
    v.audio_correlation = lag->correlation;
    if (std::abs(*v.audio_lag_ms) > params.max_audio_lag_ms) {
      Fail(v, "audio lag " + FormatSignedFixed(*v.audio_lag_ms, 1) +
                  " ms against speech.wav (cross-correlation, relative to the first frame; limit " +
                  Ms(params.max_audio_lag_ms) + ")");
    }
  } else if (!speech_silent) {
    Fail(v, "the video's audio track is silent, speech.wav is not");
  }

  const std::vector<double> expected = sync::DetectOnsets(speech, rate);
  std::vector<double> found = sync::DetectOnsets(decoded.audio, rate);
  std::sort(found.begin(), found.end());
  const double tolerance_s = v.limits.onset_tolerance_ms / 1000.0 + 1e-9;
  v.speech_onsets = static_cast<int>(expected.size());
  for (double t : expected) {
    const auto after = std::lower_bound(found.begin(), found.end(), t);
    const bool near_after = after != found.end() && *after - t <= tolerance_s;
    const bool near_before = after != found.begin() && t - *(after - 1) <= tolerance_s;
    v.matched_onsets += (near_after || near_before) ? 1 : 0;
  }
  if (v.matched_onsets < params.min_onset_match * v.speech_onsets - 1e-9) {
    v.audio_onsets_match = false;
    Fail(v, "only " + std::to_string(v.matched_onsets) + " of " + std::to_string(v.speech_onsets) +
                " speech.wav onsets have an onset in the video's audio within " + Ms(v.limits.onset_tolerance_ms) +
                " (limit " + FormatNumber(100.0 * params.min_onset_match) + "%)");
  }
}

}  // namespace

std::optional<AudioLag> CrossCorrelationLag(const std::vector<float>& reference, const std::vector<float>& delayed,
                                            int max_lag, int decimation) {
  auto silent = [](const std::vector<float>& x) {
    return std::all_of(x.begin(), x.end(), [](float s) { return s == 0.0f; });
  };
  if (reference.empty() || delayed.empty() || silent(reference) || silent(delayed)) return std::nullopt;
  max_lag = std::max(0, max_lag);
  decimation = std::max(1, decimation);
  // Coarse: every lag of the decimated signals; the box filter keeps speech's low band, where its energy is.
  const std::vector<float> ref_small = BoxDecimate(reference, decimation);
  const std::vector<float> del_small = BoxDecimate(delayed, decimation);
  const long coarse_max = max_lag / decimation + 1;
  long coarse_best = 0;
  double coarse_value = -INFINITY;
  for (long l = -coarse_max; l <= coarse_max; ++l) {
    const double c = Correlate(ref_small, del_small, l);
    if (c > coarse_value) coarse_value = c, coarse_best = l;
  }
  // Fine: full rate within two coarse steps of the coarse peak.
  const long lo = std::max<long>(-max_lag, (coarse_best - 2) * decimation);
  const long hi = std::min<long>(max_lag, (coarse_best + 2) * decimation);
  long best = lo;
  double best_value = -INFINITY;
  std::vector<double> values(static_cast<size_t>(hi - lo + 1));
  for (long l = lo; l <= hi; ++l) {
    values[static_cast<size_t>(l - lo)] = Correlate(reference, delayed, l);
    if (values[static_cast<size_t>(l - lo)] > best_value) best_value = values[static_cast<size_t>(l - lo)], best = l;
  }
  AudioLag out;
  out.lag_samples = static_cast<double>(best);
  if (best > lo && best < hi) {
    const size_t at = static_cast<size_t>(best - lo);
    const double a = values[at - 1], b = values[at], c = values[at + 1];
    const double curvature = a - 2.0 * b + c;
    if (curvature < 0.0) out.lag_samples += 0.5 * (a - c) / curvature;
  }
  double ref_energy = 0.0, del_energy = 0.0;
  const long begin = std::max(0L, -best);
  const long end = std::min(static_cast<long>(reference.size()), static_cast<long>(delayed.size()) - best);
  for (long n = begin; n < end; ++n) {
    ref_energy += static_cast<double>(reference[static_cast<size_t>(n)]) * reference[static_cast<size_t>(n)];
    del_energy += static_cast<double>(delayed[static_cast<size_t>(n + best)]) * delayed[static_cast<size_t>(n + best)];
  }
  out.correlation = ref_energy > 0.0 && del_energy > 0.0 ? best_value / std::sqrt(ref_energy * del_energy) : 0.0;
  out.correlation = std::clamp(out.correlation, -1.0, 1.0);
  return out;
}

struct DeliveredVideoCheck::Started {
  Started(int audio_rate, const std::string& ffmpeg) : decoder(audio_rate, ffmpeg) {}
  Decoder decoder;
};

DeliveredVideoCheck::DeliveredVideoCheck(int audio_rate, VideoCheckParams params)
    : params_(std::move(params)), audio_rate_(audio_rate) {
  if (!ProgramExists(params_.ffmpeg)) {
    throw Error(kDecode, "'" + params_.ffmpeg + "' not found in PATH (install the ffmpeg package)");
  }
  started_ = std::make_unique<Started>(audio_rate_, params_.ffmpeg);
}

DeliveredVideoCheck::~DeliveredVideoCheck() = default;

report::VideoCheck DeliveredVideoCheck::Run(const VideoCheckInput& in) {
  if (!(in.fps > 0.0) || in.width <= 0 || in.height <= 0 || in.thumbnail_factor < 1) {
    throw Error(kParams, "fps, frame size and thumbnail factor must be positive", {.file = in.video_path});
  }
  for (const StrokeThumbnail& t : in.stroke_frames) {
    if (t.image == nullptr || t.image->width != in.width / in.thumbnail_factor ||
        t.image->height != in.height / in.thumbnail_factor) {
      throw Error(kParams,
                  "the stroke thumbnail of gesture " + std::to_string(t.gesture) + " is not the " +
                      std::to_string(in.width) + "x" + std::to_string(in.height) + " frame downscaled by " +
                      std::to_string(in.thumbnail_factor),
                  {.file = in.video_path});
    }
  }
  if (!started_) throw Error(kParams, "the check has run already", {.file = in.video_path});
  const std::unique_ptr<Started> started = std::move(started_);
  report::VideoCheck v;
  v.expected_frames = in.expected_frames;
  v.limits = {.av_offset_ms = params_.max_av_offset_ms,
              .audio_lag_ms = params_.max_audio_lag_ms,
              .stroke_frame_diff = params_.max_stroke_frame_diff,
              .onset_match = params_.min_onset_match};

  std::vector<float> speech;
  if (!in.speech_wav_path.empty()) {
    const speech::WavAudio wav = speech::ReadWav(in.speech_wav_path);
    if (wav.info.sample_rate != audio_rate_) {
      throw Error(kParams,
                  "speech.wav is " + std::to_string(wav.info.sample_rate) + " Hz, the check was started for " +
                      std::to_string(audio_rate_) + " Hz",
                  {.file = in.speech_wav_path});
    }
    speech = MonoOf(wav);
    v.limits.onset_tolerance_ms = 1000.0 * params_.onset_tolerance_hops * sync::OnsetParams{}.hop_length / audio_rate_;
  }
  const int rate = in.speech_wav_path.empty() ? 0 : audio_rate_;
  std::vector<int> selected;
  for (const StrokeThumbnail& t : in.stroke_frames)
    selected.push_back(static_cast<int>(std::lround(t.time_s * in.fps)));
  std::sort(selected.begin(), selected.end());
  selected.erase(std::unique(selected.begin(), selected.end()), selected.end());

  std::string log;
  std::optional<Decoded> decoded = started->decoder.Finish(in.video_path, selected, &log);
  if (!decoded && rate > 0) {
    // Without the audio outputs: a video whose audio track is missing (or undecodable) is a failed check.
    decoded = Decoder(0, params_.ffmpeg).Finish(in.video_path, selected, &log);
  }
  if (!decoded) throw Error(kDecode, "ffmpeg could not decode the video: " + log, {.file = in.video_path});

  v.frames = decoded->frames;
  if (v.frames != v.expected_frames) {
    Fail(v,
         "decoded " + std::to_string(v.frames) + " frames, the playback rendered " + std::to_string(v.expected_frames));
  }
  CheckStrokeFrames(in, params_, *decoded, selected, v);
  if (rate > 0 && decoded->audio_start_s) {
    CheckAudio(params_, *decoded, speech, rate, v);
  } else if (rate > 0) {
    Fail(v, "the video has no decodable audio track (speech.wav's was to be muxed)");
    v.audio_onsets_match = false;
    v.speech_onsets = static_cast<int>(sync::DetectOnsets(speech, rate).size());
  }
  v.pass = v.failures.empty();
  return v;
}

report::VideoCheck CheckDeliveredVideo(const VideoCheckInput& input, const VideoCheckParams& params) {
  const int rate = input.speech_wav_path.empty() ? 0 : speech::ReadWavInfo(input.speech_wav_path).sample_rate;
  return DeliveredVideoCheck(rate, params).Run(input);
}

}  // namespace gesture::check
