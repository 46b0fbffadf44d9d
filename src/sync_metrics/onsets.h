// Audio onsets of speech: a spectral-flux onset strength on a log-mel STFT and librosa-style peak picking, the
// audio half of the synchrony metrics (docs/timing-checks.md, "Synchrony metrics").
//
//   std::vector<float> mono = ...;                      // PCM in [-1, 1]
//   gesture::sync::OnsetEnvelope env = gesture::sync::OnsetStrength(mono, 22050);
//   std::vector<double> onsets_s = gesture::sync::DetectOnsets(mono, 22050);   // seconds from the first sample
//
// The defaults reproduce librosa.onset.onset_detect(y, sr) (librosa 0.10: n_fft 2048, hop 512, Hann window,
// centred frames padded with zeros, 128 Slaney mel bands up to sr/2, power in dB with top_db 80, flux with lag 1
// shifted by n_fft / (2 hop) frames, envelope scaled to [0, 1], then peak picking with windows of 30 ms (pre max),
// 0 ms + 1 frame (post max), 100 ms (pre avg), 100 ms + 1 frame (post avg), delta 0.07 and a 30 ms wait), which
// is what BEAT/EMAGE's Beat Consistency score runs on the speech. Pure and deterministic.
#pragma once

#include <vector>

namespace gesture::sync {

struct OnsetParams {
  int n_fft = 2048;      // STFT size (a power of two)
  int hop_length = 512;  // samples between frames
  int n_mels = 128;      // Slaney mel bands from 0 Hz to sample_rate / 2
  double top_db = 80.0;  // the dB spectrogram is floored at its maximum minus this
  // Peak picking windows, in seconds, turned into frames as librosa does: floor(seconds * rate / hop), and
  // the two "post" windows get one more frame. A frame n is an onset when its envelope value is the maximum of
  // [n - pre_max, n + post_max), at least `delta` above the mean of [n - pre_avg, n + post_avg) (both windows
  // cut at the ends), non-zero, and more than `wait` frames after the previous onset.
  double pre_max_s = 0.03;
  double post_max_s = 0.0;
  double pre_avg_s = 0.10;
  double post_avg_s = 0.10;
  double wait_s = 0.03;
  double delta = 0.07;  // on the envelope scaled to [0, 1]
};

// The onset strength function: one value per STFT frame (frame t is centred on sample t * hop_length).
struct OnsetEnvelope {
  int sample_rate = 0;
  int hop_length = 0;
  std::vector<double> values;  // 1 + samples / hop_length values, >= 0, not normalized
  double frame_rate() const { return hop_length > 0 ? static_cast<double>(sample_rate) / hop_length : 0.0; }
  double FrameTime(int frame) const { return static_cast<double>(frame) * hop_length / sample_rate; }
};

// Throws Error "sync.params" for a non-positive sample rate, an n_fft that is not a power of two >= 2, a hop
// outside [1, n_fft], fewer than one mel band or a negative window.
OnsetEnvelope OnsetStrength(const std::vector<float>& mono, int sample_rate, const OnsetParams& params = {});

// Frame indices of the onsets of an envelope (peak picking as described at OnsetParams, with the envelope's rate;
// the envelope is first scaled to [0, 1] by its minimum and maximum). Empty when the envelope is constant.
// Throws Error "sync.params" for a negative window or an envelope without a rate.
std::vector<int> PickOnsetFrames(const OnsetEnvelope& envelope, const OnsetParams& params = {});

// OnsetStrength + PickOnsetFrames, as times in seconds (frame * hop_length / sample_rate).
std::vector<double> DetectOnsets(const std::vector<float>& mono, int sample_rate, const OnsetParams& params = {});

}  // namespace gesture::sync
