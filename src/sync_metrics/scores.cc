#include "sync_metrics/scores.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace gesture::sync {
namespace {

void CheckSigma(double sigma, const char* field) {
  if (!(sigma > 0.0) || !std::isfinite(sigma)) {
    throw Error("sync.params", "expected sigma > 0 s, got " + std::to_string(sigma), {.field = field});
  }
}

}  // namespace

std::optional<double> MeanGaussianMatch(const std::vector<double>& from, const std::vector<double>& to, double sigma) {
  CheckSigma(sigma, "sigma");
  if (from.empty()) return std::nullopt;
  double sum = 0.0;
  for (double a : from) {
    if (to.empty()) continue;  // exp(-inf) = 0
    double best = INFINITY;
    for (double b : to) best = std::min(best, std::abs(a - b));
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

SyncScores ComputeSyncScores(const std::vector<float>& mono, int sample_rate, const std::vector<std::string>& names,
                             const std::vector<double>& times_s, const std::vector<std::vector<double>>& positions,
                             const SyncParams& params) {
  CheckSigma(params.bc_sigma_s, "bc_sigma_s");
  CheckSigma(params.beat_align_sigma_s, "beat_align_sigma_s");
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
  return out;
}

}  // namespace gesture::sync
