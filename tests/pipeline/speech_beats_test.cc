// The speech side of the beat layer in a render: speech.wav as mono samples and the beat events found in it.
#include "pipeline/speech_beats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/error.h"
#include "speech/wav.h"

namespace gesture::pipeline {
namespace {

TEST(SpeechBeatsTest, DecodeMonoAveragesTheChannelsInMinusOneToOne) {
  const MonoAudio audio = DecodeMono(speech::EncodeWav({16384, -16384, 32767, 32767, -32768, 0, 100, 300}, 16000, 2));
  EXPECT_EQ(audio.sample_rate, 16000);
  ASSERT_EQ(audio.samples.size(), 4u);
  EXPECT_FLOAT_EQ(audio.samples[0], 0.0f);
  EXPECT_FLOAT_EQ(audio.samples[1], 32767.0f / 32768.0f);
  EXPECT_FLOAT_EQ(audio.samples[2], -0.5f);
  EXPECT_FLOAT_EQ(audio.samples[3], 200.0f / 32768.0f);
  try {
    DecodeMono("not a wav file");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "wav.format");
    EXPECT_EQ(e.where().file, "speech.wav");
  }
}

TEST(SpeechBeatsTest, EventsComeFromTheAudioOrFromTheWordsOfASilentTrack) {
  const int rate = 22050;
  std::vector<int16_t> pcm(2 * rate, 0);
  for (double start_s : {0.4, 1.1}) {  // two 440 Hz bursts, faded out over their last 50 ms
    const int begin = static_cast<int>(start_s * rate), length = rate * 15 / 100, fade = rate / 20;
    for (int i = 0; i < length; ++i) {
      const double gain = i < length - fade ? 1.0
                                            : 0.5 + 0.5 * std::cos(std::numbers::pi * (i - (length - fade)) / fade);
      pcm[static_cast<size_t>(begin + i)] =
          static_cast<int16_t>(std::lround(12000.0 * gain * std::sin(2.0 * std::numbers::pi * 440.0 * i / rate)));
    }
  }
  const std::vector<WordTiming> words = {{.text = "hey", .start_ms = 380, .end_ms = 700},
                                         {.text = "you", .start_ms = 1080, .end_ms = 1400}};
  const MonoAudio audio = DecodeMono(speech::EncodeWav(pcm, rate));
  const std::vector<BeatEvent> events = SpeechBeatEvents(audio, words, {});
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].source, "onset");
  EXPECT_NEAR(events[0].time_ms, 400.0, 1000.0 * 512 / rate);
  EXPECT_EQ(events[0].word_index, 0);
  EXPECT_EQ(events[1].word_index, 1);
  const std::vector<BeatEvent> direct =
      beats::DetectBeatEvents({.words = words, .mono = audio.samples, .sample_rate = rate});
  ASSERT_EQ(direct.size(), events.size());
  for (size_t i = 0; i < events.size(); ++i) {
    EXPECT_EQ(events[i].time_ms, direct[i].time_ms);
    EXPECT_EQ(events[i].strength, direct[i].strength);
  }
  const std::vector<BeatEvent> silent =
      SpeechBeatEvents(DecodeMono(speech::EncodeWav(speech::MakeSilence(2000, rate), rate)), words, {});
  ASSERT_EQ(silent.size(), 2u);
  EXPECT_EQ(silent[0].source, "word");
  EXPECT_EQ(silent[1].time_ms, 1080.0);
  const std::vector<BeatEvent> stressed =
      SpeechBeatEvents(DecodeMono(speech::EncodeWav(speech::MakeSilence(2000, rate), rate)), words,
                       {{.word_index = 1, .time_ms = 1150}});
  ASSERT_EQ(stressed.size(), 1u);
  EXPECT_EQ(stressed[0].source, "stress");
}

}  // namespace
}  // namespace gesture::pipeline
