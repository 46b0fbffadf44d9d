#include "sync_metrics/scores.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "core/error.h"
#include "core/format.h"

namespace gesture::sync {
namespace {

void CheckSigma(double sigma, const char* field) {
  if (!(sigma > 0.0) || !std::isfinite(sigma)) {
    throw Error("sync.params", "expected sigma > 0 s, got " + FormatNumber(sigma), {.field = field});
  }
}

void CheckShuffles(int shuffles) {
  if (shuffles < 1) {
    throw Error("sync.params", "expected at least 1 shuffle, got " + std::to_string(shuffles),
                {.field = "control_shuffles"});
  }
}

// Uniform in [0, 1) from the top 53 bits of one raw output: exact in a double, and the same on every standard
// library (std::uniform_real_distribution's algorithm is left to the implementation).
double UnitInterval(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace

std::optional<double> MeanGaussianMatch(const std::vector<double>& from, const std::vector<double>& to, double sigma) {
  CheckSigma(sigma, "sigma");
  if (from.empty()) return std::nullopt;
  // The nearest of `to` by bisection over its times in order: |a - b| only grows away from a on either side
  // (a - b is monotone in b, also rounded), so the neighbours of a hold the smallest distance, and from x to costs
  // O((n + m) log m) instead of O(n m) (a long utterance has thousands of onsets and beats, and the chance level
  // draws its onsets 100 times). NaNs, which std::min never picks, are left out.
  std::vector<double> sorted;
  sorted.reserve(to.size());
  for (double b : to)
    if (!std::isnan(b)) sorted.push_back(b);
  std::sort(sorted.begin(), sorted.end());
  double sum = 0.0;
  for (double a : from) {
    if (to.empty()) continue;  // exp(-inf) = 0
    double best = INFINITY;
    const auto above = std::lower_bound(sorted.begin(), sorted.end(), a);
    if (above != sorted.end()) best = std::min(best, std::abs(a - *above));
    if (above != sorted.begin()) best = std::min(best, std::abs(a - *(above - 1)));
    sum += std::exp(-best * best / (2.0 * sigma * sigma));
  }
  return sum / static_cast<double>(from.size());
}

std::optional<double> BeatConsistency(const std::vector<double>& audio_onsets_s,
                                      const std::vector<std::vector<double>>& joint_beats_s, double sigma_s) {
  CheckSigma(sigma_s, "bc_sigma_s");
  if (audio_onsets_s.empty() || joint_beats_s.empty()) return std::nullopt;
  double sum = 0.0;
  for (const auto& beats : joint_beats_s) sum += *MeanGaussianMatch(audio_onsets_s, beats, sigma_s);
  return sum / static_cast<double>(joint_beats_s.size());
}

std::optional<double> BeatAlign(const std::vector<double>& audio_beats_s, const std::vector<double>& motion_beats_s,
                                double sigma_s) {
  CheckSigma(sigma_s, "beat_align_sigma_s");
  if (audio_beats_s.empty()) return std::nullopt;
  if (motion_beats_s.empty()) return 0.0;
  return MeanGaussianMatch(motion_beats_s, audio_beats_s, sigma_s);
}

ChanceScores ChanceSyncScores(int audio_onsets, double duration_s,
                              const std::vector<std::vector<double>>& joint_beats_s,
                              const std::vector<double>& kinetic_beats_s, const SyncParams& params) {
  CheckSigma(params.bc_sigma_s, "bc_sigma_s");
  CheckSigma(params.beat_align_sigma_s, "beat_align_sigma_s");
  CheckShuffles(params.control_shuffles);
  if (audio_onsets < 0) {
    throw Error("sync.params", "expected an onset count >= 0, got " + std::to_string(audio_onsets),
                {.field = "audio_onsets"});
  }
  if (!(duration_s >= 0.0) || !std::isfinite(duration_s)) {
    throw Error("sync.params", "expected a duration >= 0 s, got " + FormatNumber(duration_s),
                {.field = "duration_s"});
  }
  ChanceScores out;
  if (audio_onsets == 0) return out;  // both scores are undefined without onsets
  double bc_sum = 0.0;
  double align_sum = 0.0;
  std::vector<double> onsets(static_cast<size_t>(audio_onsets));
  for (int k = 0; k < params.control_shuffles; ++k) {
    std::mt19937_64 rng(params.control_seed + static_cast<uint64_t>(k));
    for (double& t : onsets) t = UnitInterval(rng) * duration_s;
    std::sort(onsets.begin(), onsets.end());
    if (!joint_beats_s.empty()) bc_sum += *BeatConsistency(onsets, joint_beats_s, params.bc_sigma_s);
    align_sum += *BeatAlign(onsets, kinetic_beats_s, params.beat_align_sigma_s);
  }
  const double n = static_cast<double>(params.control_shuffles);
  if (!joint_beats_s.empty()) out.beat_consistency = bc_sum / n;
  out.beat_align = align_sum / n;
  return out;
}

SyncScores ComputeSyncScores(const std::vector<float>& mono, int sample_rate, const std::vector<std::string>& names,
                             const std::vector<double>& times_s, const std::vector<std::vector<double>>& positions,
                             const SyncParams& params) {
  CheckSigma(params.bc_sigma_s, "bc_sigma_s");
  CheckSigma(params.beat_align_sigma_s, "beat_align_sigma_s");
  CheckShuffles(params.control_shuffles);  // before the onsets, so a bad count fails on every input
  SyncScores out;
  out.audio_onsets_s = DetectOnsets(mono, sample_rate, params.onsets);

  const MotionSeries bc_series =
      MovingChannels(ResampleAtFps(names, times_s, positions, params.bc_fps), params.min_joint_range);
  out.joints = bc_series.names;
  const std::vector<std::vector<double>> joint_beats = PerJointMotionBeats(bc_series, params.bc_beats);
  for (const auto& b : joint_beats) out.bc_motion_beats += static_cast<int>(b.size());
  out.beat_consistency = BeatConsistency(out.audio_onsets_s, joint_beats, params.bc_sigma_s);

  // The same joints for both scores (a joint's range hardly depends on the sampling rate, but pick them once).
  MotionSeries align_series = ResampleAtFps(names, times_s, positions, params.beat_align_fps);
  std::vector<size_t> keep;
  for (const std::string& j : out.joints) {
    keep.push_back(static_cast<size_t>(std::find(names.begin(), names.end(), j) - names.begin()));
  }
  MotionSeries selected{.fps = align_series.fps, .names = out.joints, .frames = {}};
  for (const auto& row : align_series.frames) {
    std::vector<double> r;
    for (size_t c : keep) r.push_back(row[c]);
    selected.frames.push_back(std::move(r));
  }
  out.kinetic_beats_s = selected.names.empty() ? std::vector<double>{}
                                               : EnvelopeMotionBeats(selected, params.beat_align_beats);
  out.beat_align = BeatAlign(out.audio_onsets_s, out.kinetic_beats_s, params.beat_align_sigma_s);

  // The motion beats are found once; only the onsets change from draw to draw.
  const double duration_s = sample_rate > 0 ? static_cast<double>(mono.size()) / sample_rate : 0.0;
  const ChanceScores chance = ChanceSyncScores(static_cast<int>(out.audio_onsets_s.size()), duration_s, joint_beats,
                                               out.kinetic_beats_s, params);
  out.beat_consistency_control = chance.beat_consistency;
  out.beat_align_control = chance.beat_align;
  return out;
}

}  // namespace gesture::sync
