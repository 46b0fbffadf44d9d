#include "sync_metrics/onsets.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "core/error.h"
#include "core/format.h"

namespace gesture::sync {
namespace {

[[noreturn]] void BadParam(const std::string& field, const std::string& message) {
  throw Error("sync.params", message, {.field = field});
}

void CheckWindows(const OnsetParams& p) {
  const std::pair<const char*, double> windows[] = {{"pre_max_s", p.pre_max_s},
                                                    {"post_max_s", p.post_max_s},
                                                    {"pre_avg_s", p.pre_avg_s},
                                                    {"post_avg_s", p.post_avg_s},
                                                    {"wait_s", p.wait_s}};
  for (const auto& [name, value] : windows) {
    if (!(value >= 0.0) || !std::isfinite(value)) {
      BadParam(name, "expected a window >= 0 s, got " + FormatNumber(value));
    }
  }
  if (!std::isfinite(p.delta)) BadParam("delta", "expected a finite threshold");
}

// exp(-2 pi i k / n) for k < n / 2, as cosines and sines: the twiddle factors of an n-point FFT.
struct Twiddles {
  std::vector<double> re, im;
  explicit Twiddles(size_t n) : re(n / 2), im(n / 2) {
    for (size_t k = 0; k < n / 2; ++k) {
      const double angle = -2.0 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(n);
      re[k] = std::cos(angle);
      im[k] = std::sin(angle);
    }
  }
};

// In-place iterative radix-2 FFT of (re, im); the size is a power of two and w = Twiddles(size).
void Fft(std::vector<double>& re, std::vector<double>& im, const Twiddles& w) {
  const size_t n = re.size();
  for (size_t i = 1, j = 0; i < n; ++i) {
    size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) {
      std::swap(re[i], re[j]);
      std::swap(im[i], im[j]);
    }
  }
  for (size_t len = 2; len <= n; len <<= 1) {
    const size_t half = len / 2, stride = n / len;
    for (size_t start = 0; start < n; start += len) {
      for (size_t k = 0; k < half; ++k) {
        const double wr = w.re[k * stride], wi = w.im[k * stride];
        const size_t p = start + k, q = p + half;
        const double br = re[q] * wr - im[q] * wi;
        const double bi = re[q] * wi + im[q] * wr;
        re[q] = re[p] - br;
        im[q] = im[p] - bi;
        re[p] += br;
        im[p] += bi;
      }
    }
  }
}

// Slaney's mel scale (librosa's default, htk=False): linear below 1 kHz, logarithmic above.
constexpr double kMelLinearStep = 200.0 / 3.0;  // Hz per mel below 1 kHz
constexpr double kMinLogHz = 1000.0;
constexpr double kMinLogMel = kMinLogHz / kMelLinearStep;  // 15
const double kLogStep = std::log(6.4) / 27.0;

double HzToMel(double hz) {
  if (hz < kMinLogHz) return hz / kMelLinearStep;
  return kMinLogMel + std::log(hz / kMinLogHz) / kLogStep;
}
double MelToHz(double mel) {
  if (mel < kMinLogMel) return mel * kMelLinearStep;
  return kMinLogHz * std::exp(kLogStep * (mel - kMinLogMel));
}

// [n_mels][n_fft / 2 + 1] triangular filters with Slaney area normalization, 0 Hz to sample_rate / 2.
std::vector<std::vector<double>> MelFilters(int sample_rate, int n_fft, int n_mels) {
  const int bins = n_fft / 2 + 1;
  const double fmax = sample_rate / 2.0;
  std::vector<double> mel_hz(static_cast<size_t>(n_mels) + 2);
  const double mel_max = HzToMel(fmax);
  for (size_t i = 0; i < mel_hz.size(); ++i) {
    mel_hz[i] = MelToHz(mel_max * static_cast<double>(i) / static_cast<double>(n_mels + 1));
  }
  std::vector<std::vector<double>> filters(static_cast<size_t>(n_mels), std::vector<double>(bins, 0.0));
  for (int m = 0; m < n_mels; ++m) {
    const double lo = mel_hz[m], mid = mel_hz[m + 1], hi = mel_hz[m + 2];
    const double norm = 2.0 / (hi - lo);
    for (int k = 0; k < bins; ++k) {
      const double f = fmax * k / (bins - 1);
      const double rising = (f - lo) / (mid - lo);
      const double falling = (hi - f) / (hi - mid);
      filters[m][k] = std::max(0.0, std::min(rising, falling)) * norm;
    }
  }
  return filters;
}

int WindowFrames(double seconds, int sample_rate, int hop) {
  // librosa: seconds * sr // hop; the small epsilon keeps 0.1 * 22050 / 512 style products from flooring down
  // through rounding error.
  return static_cast<int>(std::floor(seconds * sample_rate / hop + 1e-9));
}

}  // namespace

OnsetEnvelope OnsetStrength(const std::vector<float>& mono, int sample_rate, const OnsetParams& p) {
  if (sample_rate <= 0) BadParam("sample_rate", "expected a positive sample rate, got " + std::to_string(sample_rate));
  if (p.n_fft < 2 || (p.n_fft & (p.n_fft - 1)) != 0) {
    BadParam("n_fft", "expected a power of two >= 2, got " + std::to_string(p.n_fft));
  }
  if (p.hop_length < 1 || p.hop_length > p.n_fft) {
    BadParam("hop_length", "expected 1..n_fft (" + std::to_string(p.n_fft) + "), got " + std::to_string(p.hop_length));
  }
  if (p.n_mels < 1) BadParam("n_mels", "expected at least one mel band, got " + std::to_string(p.n_mels));
  if (!(p.top_db > 0.0)) BadParam("top_db", "expected a positive dB range");
  CheckWindows(p);

  OnsetEnvelope env;
  env.sample_rate = sample_rate;
  env.hop_length = p.hop_length;
  const int n = static_cast<int>(mono.size());
  const int frames = 1 + n / p.hop_length;
  const int bins = p.n_fft / 2 + 1;
  const int half = p.n_fft / 2;

  std::vector<double> window(static_cast<size_t>(p.n_fft));
  for (int i = 0; i < p.n_fft; ++i) window[i] = 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * i / p.n_fft);
  const std::vector<std::vector<double>> filters = MelFilters(sample_rate, p.n_fft, p.n_mels);
  // Each triangle covers a few bins: sum only over [first, last] non-zero weight.
  std::vector<std::pair<int, int>> support(static_cast<size_t>(p.n_mels), {0, 0});
  for (int m = 0; m < p.n_mels; ++m) {
    int first = bins, last = -1;
    for (int k = 0; k < bins; ++k) {
      if (filters[m][k] != 0.0) {
        first = std::min(first, k);
        last = k;
      }
    }
    if (last >= first) support[m] = {first, last + 1};
  }

  // Log-mel power spectrogram [frame][band]; frame t covers samples [t*hop - n_fft/2, t*hop + n_fft/2), zeros
  // outside the signal.
  constexpr double kAmin = 1e-10;
  std::vector<std::vector<double>> db(static_cast<size_t>(frames), std::vector<double>(p.n_mels));
  std::vector<double> re(static_cast<size_t>(p.n_fft)), im(static_cast<size_t>(p.n_fft));
  const Twiddles twiddles(re.size());
  std::vector<double> power(static_cast<size_t>(bins));
  double db_max = -std::numeric_limits<double>::infinity();
  for (int t = 0; t < frames; ++t) {
    const int start = t * p.hop_length - half;
    for (int i = 0; i < p.n_fft; ++i) {
      const int s = start + i;
      const double x = (s >= 0 && s < n) ? static_cast<double>(mono[static_cast<size_t>(s)]) : 0.0;
      re[i] = x * window[i];
      im[i] = 0.0;
    }
    Fft(re, im, twiddles);
    for (int k = 0; k < bins; ++k) power[k] = re[k] * re[k] + im[k] * im[k];
    for (int m = 0; m < p.n_mels; ++m) {
      double e = 0.0;
      const std::vector<double>& f = filters[m];
      for (int k = support[m].first; k < support[m].second; ++k) e += f[k] * power[k];
      db[t][m] = 10.0 * std::log10(std::max(kAmin, e));
      db_max = std::max(db_max, db[t][m]);
    }
  }
  for (auto& row : db) {
    for (double& v : row) v = std::max(v, db_max - p.top_db);
  }

  // Spectral flux (lag 1), mean over bands, shifted by lag + n_fft / (2 hop) frames so the envelope lines up
  // with centred frames; the first frames are 0.
  env.values.assign(static_cast<size_t>(frames), 0.0);
  const int shift = 1 + p.n_fft / (2 * p.hop_length);
  for (int t = 1; t < frames; ++t) {
    const int out = t - 1 + shift;
    if (out >= frames) break;
    double sum = 0.0;
    for (int m = 0; m < p.n_mels; ++m) sum += std::max(0.0, db[t][m] - db[t - 1][m]);
    env.values[out] = sum / p.n_mels;
  }
  return env;
}

std::vector<int> PickOnsetFrames(const OnsetEnvelope& envelope, const OnsetParams& p) {
  CheckWindows(p);
  if (envelope.sample_rate <= 0 || envelope.hop_length <= 0) {
    BadParam("envelope", "the onset envelope has no sample rate or hop length");
  }
  const std::vector<double>& raw = envelope.values;
  const int n = static_cast<int>(raw.size());
  if (n == 0) return {};
  const auto [lo_it, hi_it] = std::minmax_element(raw.begin(), raw.end());
  const double lo = *lo_it, range = *hi_it - *lo_it;
  if (!(range > 0.0)) return {};
  std::vector<double> x(raw.size());
  for (int i = 0; i < n; ++i) x[i] = (raw[i] - lo) / range;

  const int sr = envelope.sample_rate, hop = envelope.hop_length;
  const int pre_max = WindowFrames(p.pre_max_s, sr, hop);
  const int post_max = WindowFrames(p.post_max_s, sr, hop) + 1;
  const int pre_avg = WindowFrames(p.pre_avg_s, sr, hop);
  const int post_avg = WindowFrames(p.post_avg_s, sr, hop) + 1;
  const int wait = WindowFrames(p.wait_s, sr, hop);

  std::vector<int> onsets;
  int last = std::numeric_limits<int>::min() / 2;
  for (int i = 0; i < n; ++i) {
    if (x[i] <= 0.0) continue;
    const int max_begin = std::max(0, i - pre_max), max_end = std::min(n, i + post_max);
    bool is_max = true;
    for (int j = max_begin; j < max_end && is_max; ++j) is_max = x[j] <= x[i];
    if (!is_max) continue;
    const int avg_begin = std::max(0, i - pre_avg), avg_end = std::min(n, i + post_avg);
    double sum = 0.0;
    for (int j = avg_begin; j < avg_end; ++j) sum += x[j];
    const double mean = sum / (avg_end - avg_begin);
    if (x[i] < mean + p.delta) continue;
    if (i > last + wait) {
      onsets.push_back(i);
      last = i;
    }
  }
  return onsets;
}

std::vector<double> DetectOnsets(const std::vector<float>& mono, int sample_rate, const OnsetParams& params) {
  const OnsetEnvelope env = OnsetStrength(mono, sample_rate, params);
  std::vector<double> times;
  for (int frame : PickOnsetFrames(env, params)) times.push_back(env.FrameTime(frame));
  return times;
}

}  // namespace gesture::sync
