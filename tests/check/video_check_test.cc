// The delivered video read back: a small render passes; the same file with its audio shifted by 40 ms, its video
// delayed, a frame dropped or its audio removed fails, naming what is wrong.
#include "check/video_check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>

#include "check/stroke_meter.h"
#include "core/error.h"
#include "core/random.h"
#include "core/subprocess.h"
#include "render/playback.h"
#include "render/renderer.h"
#include "speech/wav.h"
#include "support/temp_dir.h"

namespace gesture::check {
namespace {

namespace fs = std::filesystem;

const std::string kHaru = std::string(GESTURE_SOURCE_ROOT) + "/robots/haru/scene.xml";
constexpr double kFps = 30.0;
constexpr int kWidth = 320, kHeight = 240, kFactor = 2;

// Noise bursts at irregular times (so no shift within the lag search looks like another), decaying in 40 ms:
// clear onsets and a sharp cross-correlation peak, like the consonants of speech.
std::vector<int16_t> Bursts(int rate, double seconds) {
  std::vector<int16_t> samples(static_cast<size_t>(seconds * rate), 0);
  uint64_t state = 7;
  for (double start : {0.15, 0.42, 0.61, 0.95, 1.18, 1.52, 1.71}) {
    for (size_t i = 0; i < static_cast<size_t>(0.12 * rate); ++i) {
      const double noise = static_cast<double>(SplitMix64(state) >> 11) / 9007199254740992.0 - 0.5;
      const double decay = std::exp(-static_cast<double>(i) / (0.04 * rate));
      samples[static_cast<size_t>(start * rate) + i] = static_cast<int16_t>(20000.0 * noise * decay);
    }
  }
  return samples;
}

double Nod(double t_ms, double stroke_ms) {
  const double x = (t_ms - stroke_ms) / 300.0;
  return std::abs(x) < 1.0 ? 0.3 * 0.5 * (1.0 + std::cos(M_PI * x)) : 0.0;
}

// One 2 s render with speech-like audio and two nods, its stroke thumbnails kept as the pipeline keeps them.
struct Render {
  std::string dir, video, wav;
  int frames = 0;
  std::vector<image::Image> thumbnails;
  std::vector<double> times_s;

  VideoCheckInput Input(const std::string& video_path) const {
    VideoCheckInput in{.video_path = video_path,
                       .speech_wav_path = wav,
                       .fps = kFps,
                       .width = kWidth,
                       .height = kHeight,
                       .expected_frames = frames,
                       .thumbnail_factor = kFactor};
    for (size_t i = 0; i < thumbnails.size(); ++i) {
      in.stroke_frames.push_back({.gesture = static_cast<int>(i), .time_s = times_s[i], .image = &thumbnails[i]});
    }
    return in;
  }
};

Render MakeRender(const std::string& dir, const std::string& preset) {
  Render r;
  r.dir = dir;
  r.video = dir + "/video.mp4";
  r.wav = dir + "/speech.wav";
  speech::WriteWav(r.wav, Bursts(22050, 2.0), 22050);
  const sim::SimModel model = sim::SimModel::Load(kHaru);
  const int neck = model.JointIndex("neck_pitch");
  std::vector<report::PlannedStroke> planned;
  for (double stroke_ms : {600.0, 1400.0}) {
    planned.push_back({.word = "w",
                       .clip = "nod",
                       .stroke_joint = "neck_pitch",
                       .stroke_direction = 1,
                       .start_ms = stroke_ms - 300.0,
                       .planned_stroke_ms = stroke_ms,
                       .end_ms = stroke_ms + 300.0});
  }
  render::Renderer renderer(model, {.width = kWidth, .height = kHeight, .camera = "front"});
  // The stroke frames are those the pixel witness picks, as in a render.
  const auto witness = std::make_shared<const PixelWitness>(
      CalibratePixelWitness(model, {}, [&](sim::SimState& s) { return renderer.RenderLabels(s, kFactor); }));
  StrokeMeter meter(planned, model,
                    {.pixel_witness = witness, .thumbnail_factor = kFactor, .keep_stroke_frames = true});
  render::PlaybackParams params{.duration_s = 2.0, .fps = kFps, .video_path = r.video, .audio_path = r.wav};
  params.encoding = render::EncodingOf(render::Quality::kDraft);
  params.encoding.preset = preset;
  params.label_factor = kFactor;
  params.renderer = &renderer;
  const render::PlaybackResult played = render::Play(model, params, renderer.params(),
                                                     [&](double t, render::MotionCommand& command) {
                                                       command.targets[static_cast<size_t>(neck)] =
                                                           Nod(t * 1000.0, 600.0) + Nod(t * 1000.0, 1400.0);
                                                     },
                                                     {&meter});
  r.frames = played.frames;
  for (size_t i = 0; i < planned.size(); ++i) {
    r.thumbnails.push_back(*meter.stroke_frame(i));
    r.times_s.push_back(meter.stroke_frame_time_s(i));
  }
  return r;
}

void Ffmpeg(std::vector<std::string> args) {
  args.insert(args.begin(), {"ffmpeg", "-nostdin", "-hide_banner", "-loglevel", "error", "-y"});
  const ProcessResult run = RunProcess(args, /*merge_stderr=*/true);
  ASSERT_EQ(run.exit_code, 0) << run.output;
}

bool Mentions(const report::VideoCheck& v, const std::string& text) {
  for (const std::string& f : v.failures) {
    if (f.find(text) != std::string::npos) return true;
  }
  return false;
}

std::string Failures(const report::VideoCheck& v) {
  std::string all;
  for (const std::string& f : v.failures) all += f + "\n";
  return all;
}

class VideoCheckTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const fs::path dir = fs::temp_directory_path() / ("gesture_video_check_test_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    render_ = new Render(MakeRender(dir.string(), "ultrafast"));
  }
  static void TearDownTestSuite() {
    fs::remove_all(render_->dir);
    delete render_;
  }
  static Render* render_;
};
Render* VideoCheckTest::render_ = nullptr;

TEST_F(VideoCheckTest, TheRenderedVideoPasses) {
  const report::VideoCheck v = CheckDeliveredVideo(render_->Input(render_->video));
  EXPECT_TRUE(v.pass) << Failures(v);
  EXPECT_TRUE(v.failures.empty());
  EXPECT_EQ(v.frames, 60);
  EXPECT_EQ(v.expected_frames, 60);
  ASSERT_TRUE(v.av_offset_ms && v.audio_lag_ms && v.audio_correlation);
  EXPECT_NEAR(*v.av_offset_ms, 0.0, 0.5);
  EXPECT_NEAR(*v.audio_lag_ms, 0.0, 0.5);
  EXPECT_GT(*v.audio_correlation, 0.9);
  EXPECT_EQ(v.stroke_frames, 2);
  EXPECT_TRUE(v.stroke_frames_match);
  EXPECT_LT(v.max_stroke_frame_diff, VideoCheckParams{}.max_stroke_frame_diff);
  EXPECT_GT(v.max_stroke_frame_diff, 0.0) << "x264 is lossy: an exact match means the wrong thing was compared";
  EXPECT_GE(v.speech_onsets, 5);
  EXPECT_EQ(v.matched_onsets, v.speech_onsets);
  EXPECT_TRUE(v.audio_onsets_match);
  EXPECT_NEAR(v.limits.onset_tolerance_ms, 1000.0 * 512 / 22050, 1e-9);
  // A render without gestures has no stroke frame to compare.
  VideoCheckInput none = render_->Input(render_->video);
  none.stroke_frames.clear();
  const report::VideoCheck without = CheckDeliveredVideo(none);
  EXPECT_TRUE(without.pass) << Failures(without);
  EXPECT_EQ(without.stroke_frames, 0);
}

// As the pipeline runs it: ffmpeg started before the video exists, given its name once it is there; once only.
TEST_F(VideoCheckTest, AStartedCheckRunsOnAVideoWrittenLater) {
  const std::string later = render_->dir + "/later.mp4";
  DeliveredVideoCheck check(22050);
  fs::copy_file(render_->video, later, fs::copy_options::overwrite_existing);
  const report::VideoCheck v = check.Run(render_->Input(later));
  EXPECT_TRUE(v.pass) << Failures(v);
  EXPECT_EQ(v.frames, 60);
  try {
    check.Run(render_->Input(later));
    FAIL() << "expected check.video_params";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "check.video_params");
    EXPECT_EQ(e.message(), "the check has run already");
  }
  DeliveredVideoCheck other_rate(44100);
  try {
    other_rate.Run(render_->Input(later));
    FAIL() << "expected check.video_params";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "check.video_params");
    EXPECT_EQ(e.message(), "speech.wav is 22050 Hz, the check was started for 44100 Hz");
  }
  { DeliveredVideoCheck unused(22050); }  // its waiting ffmpeg is stopped
}

// The remux keeps the start times at 0 (the muxer moves the edit list over the AAC priming), so only the decoded
// audio shows the shift: the cross-correlation must name it.
TEST_F(VideoCheckTest, AudioShiftedBy40MsFailsAndNamesTheLag) {
  const std::string shifted = render_->dir + "/audio_late.mp4";
  Ffmpeg({"-i", render_->video, "-itsoffset", "0.040", "-i", render_->video, "-map", "0:v", "-map", "1:a", "-c", "copy",
          shifted});
  const report::VideoCheck v = CheckDeliveredVideo(render_->Input(shifted));
  EXPECT_FALSE(v.pass);
  ASSERT_TRUE(v.audio_lag_ms.has_value());
  EXPECT_NEAR(*v.audio_lag_ms, 40.0, 1.0);
  EXPECT_TRUE(Mentions(v, "audio lag +40.0 ms against speech.wav")) << Failures(v);
  EXPECT_EQ(v.frames, 60) << "the pictures are untouched";
  EXPECT_TRUE(v.stroke_frames_match);
}

// Delaying the video instead moves its start time: the offset of the presentation starts names it.
TEST_F(VideoCheckTest, VideoDelayedFailsOnTheStartOffset) {
  const std::string delayed = render_->dir + "/video_late.mp4";
  Ffmpeg({"-itsoffset", "0.040", "-i", render_->video, "-i", render_->video, "-map", "0:v", "-map", "1:a", "-c", "copy",
          delayed});
  const report::VideoCheck v = CheckDeliveredVideo(render_->Input(delayed));
  EXPECT_FALSE(v.pass);
  ASSERT_TRUE(v.av_offset_ms && v.audio_lag_ms);
  // The muxer's edit list counts in ms: the 40 ms become 39.
  EXPECT_NEAR(*v.av_offset_ms, -40.0, 1.5);
  EXPECT_NEAR(*v.audio_lag_ms, *v.av_offset_ms, 0.5);
  EXPECT_TRUE(Mentions(v, "audio/video offset -")) << Failures(v);
}

TEST_F(VideoCheckTest, ADroppedFrameFailsTheFrameCount) {
  const std::string dropped = render_->dir + "/dropped.mp4";
  Ffmpeg({"-i", render_->video, "-map", "0:v", "-map", "0:a", "-vf", "select=not(eq(n\\,30)),setpts=N/FRAME_RATE/TB",
          "-c:v", "libx264", "-preset", "ultrafast", "-c:a", "copy", dropped});
  const report::VideoCheck v = CheckDeliveredVideo(render_->Input(dropped));
  EXPECT_FALSE(v.pass);
  EXPECT_EQ(v.frames, 59);
  EXPECT_TRUE(Mentions(v, "decoded 59 frames, the playback rendered 60")) << Failures(v);
}

TEST_F(VideoCheckTest, AMissingAudioTrackFails) {
  const std::string silent = render_->dir + "/no_audio.mp4";
  Ffmpeg({"-i", render_->video, "-map", "0:v", "-c", "copy", silent});
  const report::VideoCheck v = CheckDeliveredVideo(render_->Input(silent));
  EXPECT_FALSE(v.pass);
  EXPECT_FALSE(v.av_offset_ms.has_value());
  EXPECT_FALSE(v.audio_onsets_match);
  EXPECT_TRUE(Mentions(v, "no decodable audio track")) << Failures(v);
  EXPECT_EQ(v.frames, 60);
  // A silent render (no speech.wav to compare) checks the pictures only.
  VideoCheckInput pictures_only = render_->Input(silent);
  pictures_only.speech_wav_path.clear();
  EXPECT_TRUE(CheckDeliveredVideo(pictures_only).pass);
}

TEST_F(VideoCheckTest, AWrongPictureFailsTheStrokeFrames) {
  VideoCheckInput in = render_->Input(render_->video);
  image::Image other = render_->thumbnails[0];
  for (uint8_t& c : other.rgb) c = static_cast<uint8_t>(255 - c);
  in.stroke_frames[0].image = &other;
  const report::VideoCheck v = CheckDeliveredVideo(in);
  EXPECT_FALSE(v.stroke_frames_match);
  EXPECT_GT(v.max_stroke_frame_diff, 50.0);
  EXPECT_TRUE(Mentions(v, "stroke frame of gesture 0 (")) << Failures(v);
}

TEST_F(VideoCheckTest, BadInputIsRejected) {
  VideoCheckInput in = render_->Input(render_->video);
  in.thumbnail_factor = 4;  // the thumbnails were made with 2
  try {
    CheckDeliveredVideo(in);
    FAIL() << "expected check.video_params";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "check.video_params");
  }
  in = render_->Input(render_->dir + "/missing.mp4");
  try {
    CheckDeliveredVideo(in);
    FAIL() << "expected check.video_decode";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "check.video_decode");
    EXPECT_EQ(e.where().file, render_->dir + "/missing.mp4");
  }
}

// The lag search against a second method: a known integer shift, a half-sample shift (linear interpolation),
// and silence.
TEST(CrossCorrelationLagTest, FindsKnownShifts) {
  const std::vector<int16_t> pcm = Bursts(22050, 2.0);
  std::vector<float> reference(pcm.begin(), pcm.end());
  for (float& s : reference) s /= 32768.0f;
  for (int shift : {0, 123, -77, 882}) {
    std::vector<float> delayed(reference.size(), 0.0f);
    for (size_t n = 0; n < reference.size(); ++n) {
      const long m = static_cast<long>(n) + shift;
      if (m >= 0 && m < static_cast<long>(delayed.size())) delayed[static_cast<size_t>(m)] = reference[n];
    }
    const std::optional<AudioLag> lag = CrossCorrelationLag(reference, delayed, 4410, 8);
    ASSERT_TRUE(lag.has_value());
    EXPECT_NEAR(lag->lag_samples, shift, 0.05) << shift;
    EXPECT_GT(lag->correlation, 0.99) << shift;
  }
  std::vector<float> half(reference.size(), 0.0f);
  for (size_t n = 1; n < reference.size(); ++n) half[n] = 0.5f * (reference[n] + reference[n - 1]);
  EXPECT_NEAR(CrossCorrelationLag(reference, half, 4410, 8)->lag_samples, 0.5, 0.1);
  EXPECT_FALSE(CrossCorrelationLag(reference, std::vector<float>(100, 0.0f), 4410, 8).has_value());
}

}  // namespace
}  // namespace gesture::check
