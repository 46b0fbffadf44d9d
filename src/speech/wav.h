// WAV (RIFF) files: writing the synthesizer's PCM16 output, reading a user's recording (--audio FILE) and making
// a silent track when the user gives timings but no audio.
//
// Usage:
//   gesture::speech::WriteWav("out/speech.wav", utterance.samples, utterance.sample_rate);   // atomic
//   auto info = gesture::speech::ReadWavInfo("take1.wav");   // info.duration_ms(), info.sample_rate
//   gesture::speech::WriteWav("out/speech.wav", gesture::speech::MakeSilence(2500.0, 22050), 22050);
//
// Written files are canonical 44-byte-header PCM16 WAVs (RIFF, "fmt " of 16 bytes, "data"), so the same samples
// always give the same bytes. The reader accepts PCM16 with 1..kMaxWavChannels channels at 1..kMaxWavSampleRate Hz
// (WAVE_FORMAT_PCM or WAVE_FORMAT_EXTENSIBLE with the PCM sub-format) and skips unknown chunks; anything else is an
// Error "wav.format" naming the file and what was found.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace gesture::speech {

// Limits of a WAV file read or written (docs/errors.md "WAV"): the highest rate of audio interfaces (768 kHz) and
// libsndfile's channel limit; beyond them a header is damaged, and their product keeps the byte rate in 32 bits.
inline constexpr int kMaxWavSampleRate = 768000;
inline constexpr int kMaxWavChannels = 1024;

struct WavInfo {
  int sample_rate = 0;
  int channels = 0;
  int bits_per_sample = 0;
  int64_t frames = 0;  // samples per channel
  double duration_ms() const { return sample_rate > 0 ? 1000.0 * static_cast<double>(frames) / sample_rate : 0.0; }
};

struct WavAudio {
  WavInfo info;
  std::vector<int16_t> samples;  // interleaved, info.channels per frame
};

// The bytes of a PCM16 WAV file (little-endian, 44-byte header).
std::string EncodeWav(const std::vector<int16_t>& interleaved, int sample_rate, int channels = 1);

// EncodeWav + WriteFileAtomic. Throws Error "wav.params" for a non-positive rate or channel count.
void WriteWav(const std::string& path, const std::vector<int16_t>& interleaved, int sample_rate, int channels = 1);

// Parses WAV bytes; `file` names the source in errors.
WavAudio DecodeWav(const std::string& bytes, const std::string& file);
WavAudio ReadWav(const std::string& path);
// Header only (still reads the file, but does not convert samples).
WavInfo ReadWavInfo(const std::string& path);

// round(duration_ms * sample_rate / 1000) zero samples (mono).
std::vector<int16_t> MakeSilence(double duration_ms, int sample_rate);
void WriteSilentWav(const std::string& path, double duration_ms, int sample_rate = 22050);

}  // namespace gesture::speech
