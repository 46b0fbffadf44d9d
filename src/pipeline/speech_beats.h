// The speech side of the beat layer in a render: speech.wav as mono samples, and the beat events the scheduler
// picks its beats from (beats::DetectBeatEvents on the audio, the stressed syllables and the word timings).
//
//   MonoAudio audio = DecodeMono(prepared.wav_bytes);
//   schedule_params.beat_events = SpeechBeatEvents(audio, prepared.speech.words, prepared.stresses);
#pragma once

#include <string>
#include <vector>

#include "beats/beat_events.h"
#include "core/types.h"

namespace gesture::pipeline {

struct MonoAudio {
  std::vector<float> samples;  // PCM in [-1, 1], the channels averaged
  int sample_rate = 0;
};

// Throws speech::DecodeWav's errors (named "speech.wav").
MonoAudio DecodeMono(const std::string& wav_bytes);

std::vector<BeatEvent> SpeechBeatEvents(const MonoAudio& audio, const std::vector<WordTiming>& words,
                                        const std::vector<beats::Stress>& stresses);

}  // namespace gesture::pipeline
