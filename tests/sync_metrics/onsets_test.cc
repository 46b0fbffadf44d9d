#include "sync_metrics/onsets.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/error.h"

namespace gesture::sync {
namespace {

// Silence with single-sample clicks at the given times.
std::vector<float> Clicks(int sample_rate, double duration_s, const std::vector<double>& times_s, float amplitude) {
  std::vector<float> y(static_cast<size_t>(std::lround(duration_s * sample_rate)), 0.0f);
  for (double t : times_s) y[static_cast<size_t>(std::lround(t * sample_rate))] = amplitude;
  return y;
}

TEST(OnsetsTest, EnvelopeHasOneValuePerCentredFrame) {
  const OnsetEnvelope env = OnsetStrength(std::vector<float>(22050, 0.0f), 22050);
  EXPECT_EQ(env.values.size(), 1u + 22050u / 512u);  // 44 frames
  EXPECT_DOUBLE_EQ(env.frame_rate(), 22050.0 / 512.0);
  EXPECT_DOUBLE_EQ(env.FrameTime(10), 10.0 * 512.0 / 22050.0);
  for (double v : env.values) EXPECT_EQ(v, 0.0);
}

TEST(OnsetsTest, SilenceHasNoOnsets) {
  EXPECT_TRUE(DetectOnsets(std::vector<float>(3 * 22050, 0.0f), 22050).empty());
  EXPECT_TRUE(DetectOnsets({}, 22050).empty());
}

// A click appears in the spectrogram in the frames whose window holds it; the flux jumps at the first of them
// and the envelope's shift of n_fft / (2 hop) frames puts the onset at most one hop after the click.
TEST(OnsetsTest, ClicksGiveOnsetsWithinOneHop) {
  const std::vector<double> clicks = {0.5, 1.25, 2.0, 2.61};
  const std::vector<double> onsets = DetectOnsets(Clicks(22050, 3.0, clicks, 0.9f), 22050);
  ASSERT_EQ(onsets.size(), clicks.size());
  const double hop_s = 512.0 / 22050;
  for (size_t i = 0; i < clicks.size(); ++i) {
    EXPECT_GE(onsets[i], clicks[i]) << "click " << i;
    EXPECT_LE(onsets[i], clicks[i] + hop_s) << "click " << i;
  }
}

// At 16 kHz librosa's default windows are degenerate (pre_max = floor(0.03 * 31.25) = 0 frames, wait = 0), so
// the flux frame after a click's peak, still above the local mean + delta, is an onset of its own: every click
// has an onset within one hop, and the extra ones sit one frame later.
TEST(OnsetsTest, ClicksAt16kHzMayGiveASecondOnsetOneFrameLater) {
  const std::vector<double> clicks = {0.5, 1.25, 2.0, 2.61};
  const std::vector<double> onsets = DetectOnsets(Clicks(16000, 3.0, clicks, 0.9f), 16000);
  const double hop_s = 512.0 / 16000;
  for (double c : clicks) {
    int near = 0;
    for (double o : onsets) near += (o >= c && o <= c + hop_s) ? 1 : 0;
    EXPECT_EQ(near, 1) << "click " << c;
  }
  for (double o : onsets) {
    bool explained = false;
    for (double c : clicks) explained = explained || (o >= c && o <= c + 2 * hop_s);
    EXPECT_TRUE(explained) << "onset " << o;
  }
  EXPECT_GT(onsets.size(), clicks.size());
}

TEST(OnsetsTest, LouderClicksDoNotMoveOnsets) {
  const std::vector<double> clicks = {0.4, 1.3};
  EXPECT_EQ(DetectOnsets(Clicks(22050, 2.0, clicks, 0.2f), 22050),
            DetectOnsets(Clicks(22050, 2.0, clicks, 0.9f), 22050));
}

TEST(OnsetsTest, ToneBurstOnsetIsAtItsStart) {
  // 440 Hz from 1.0 s for 0.5 s, faded out over its last 100 ms: one onset at its start. (Cut off abruptly, its
  // end is a click too and gives a second onset.)
  const int rate = 22050;
  std::vector<float> y(2 * rate, 0.0f);
  const int begin = rate, end = rate + rate / 2, fade = rate / 10;
  for (int i = begin; i < end; ++i) {
    const double gain = i < end - fade ? 1.0 : 0.5 + 0.5 * std::cos(M_PI * (i - (end - fade)) / fade);
    y[i] = static_cast<float>(0.5 * gain * std::sin(2.0 * M_PI * 440.0 * (i - begin) / rate));
  }
  const std::vector<double> onsets = DetectOnsets(y, rate);
  ASSERT_EQ(onsets.size(), 1u);
  EXPECT_GE(onsets[0], 1.0);
  EXPECT_LE(onsets[0], 1.0 + 512.0 / rate);
}

// Peak picking on a hand-made envelope at 22050 Hz, hop 512 (43.07 frames/s). The windows in frames, librosa's
// way: pre_max = floor(0.03 * 43.07) = 1, post_max = 0 + 1 = 1, pre_avg = floor(4.307) = 4, post_avg = 4 + 1 = 5,
// wait = 1.
//   frame 2 (1.0):  max of {1, 2}; mean of frames 0..6 = 1/7 = 0.143, + 0.07 = 0.213 <= 1.0      -> onset
//   frame 7 (0.5):  max of {6, 7}; mean of frames 3..11 = 1.05/9 = 0.117, + 0.07 = 0.187 <= 0.5 -> onset
//   frame 8 (0.5):  max of {7, 8} (a tie counts); mean of 4..12 = 0.117 -> passes, but 8 <= 7 + wait  -> no
//   frame 11 (0.05): mean of 7..15 = 1.05/9 = 0.117, + 0.07 = 0.187 > 0.05                            -> no
OnsetEnvelope HandEnvelope(int rate) {
  OnsetEnvelope env;
  env.sample_rate = rate;
  env.hop_length = 512;
  env.values = {0, 0, 1.0, 0, 0, 0, 0, 0.5, 0.5, 0, 0, 0.05, 0, 0, 0, 0};
  for (double& v : env.values) v = 2.0 * v + 3.0;  // scaling to [0, 1] comes first: offset and gain do not matter
  return env;
}

TEST(OnsetsTest, PeakPickingMatchesHandComputation) {
  EXPECT_EQ(PickOnsetFrames(HandEnvelope(22050)), (std::vector<int>{2, 7}));
}

TEST(OnsetsTest, PeakPickingWaitAndDelta) {
  OnsetParams no_wait;
  no_wait.wait_s = 0.0;  // frame 8 is then an onset too
  EXPECT_EQ(PickOnsetFrames(HandEnvelope(22050), no_wait), (std::vector<int>{2, 7, 8}));
  OnsetParams strict;
  strict.delta = 0.6;  // 0.5 < 0.117 + 0.6: only the full peak is left
  EXPECT_EQ(PickOnsetFrames(HandEnvelope(22050), strict), (std::vector<int>{2}));
}

TEST(OnsetsTest, PeakPickingWindowsFollowTheRate) {
  // At 16000 Hz (31.25 frames/s): pre_max = floor(0.9375) = 0 and wait = 0, so the max window is the frame
  // alone and frames 7 and 8 are both onsets (what librosa does on BEAT's 16 kHz audio).
  EXPECT_EQ(PickOnsetFrames(HandEnvelope(16000)), (std::vector<int>{2, 7, 8}));
}

TEST(OnsetsTest, BadParametersAreErrors) {
  OnsetParams p;
  p.n_fft = 1000;
  try {
    OnsetStrength(std::vector<float>(100, 0.0f), 22050, p);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "sync.params");
    EXPECT_EQ(e.where().field, "n_fft");
  }
  EXPECT_THROW(OnsetStrength({}, 0), Error);
  OnsetParams negative;
  negative.pre_avg_s = -0.1;
  EXPECT_THROW(PickOnsetFrames(HandEnvelope(22050), negative), Error);
}

}  // namespace
}  // namespace gesture::sync
