#include "pipeline/speech_beats.h"

#include <algorithm>

#include "speech/wav.h"

namespace gesture::pipeline {

MonoAudio DecodeMono(const std::string& wav_bytes) {
  const speech::WavAudio wav = speech::DecodeWav(wav_bytes, "speech.wav");
  const int channels = std::max(1, wav.info.channels);
  MonoAudio out;
  out.sample_rate = wav.info.sample_rate;
  out.samples.resize(wav.samples.size() / static_cast<size_t>(channels));
  for (size_t i = 0; i < out.samples.size(); ++i) {
    double sum = 0.0;
    for (int c = 0; c < channels; ++c) sum += wav.samples[i * static_cast<size_t>(channels) + static_cast<size_t>(c)];
    out.samples[i] = static_cast<float>(sum / channels / 32768.0);
  }
  return out;
}

std::vector<BeatEvent> SpeechBeatEvents(const MonoAudio& audio, const std::vector<WordTiming>& words,
                                        const std::vector<beats::Stress>& stresses) {
  return beats::DetectBeatEvents(
      {.words = words, .mono = audio.samples, .sample_rate = audio.sample_rate, .stresses = stresses});
}

}  // namespace gesture::pipeline
