// Module sync_metrics: audio onsets, motion beats, BEAT/EMAGE Beat Consistency and AIST++ BeatAlign (pure functions).
// The two standard speech/music-motion synchrony scores, from audio onsets and motion beats (all in seconds):
//   Beat Consistency (BEAT, EMAGE)  BC = mean over joints j of  mean over audio onsets a of
//                                        exp(-min_b |a - b|^2 / (2 sigma^2)),  b over joint j's motion beats,
//                                        sigma = 0.3 s
//   BeatAlign (AIST++, "Beat Align Score")  BA = mean over kinetic motion beats b of
//                                        exp(-min_a |b - a|^2 / (2 sigma^2)),  a over the audio beats,
//                                        sigma = 3 frames at 60 fps = 0.05 s
// Both lie in [0, 1]; 1 means every beat of the averaged set has a partner at the same time. Their chance level
// (ChanceSyncScores) is the same motion beats against as many uniformly random onsets: a motion that moves often
// scores well against any onsets, so the lift over chance is the part that comes from the speech. Sources, our
// parameters and how they differ: docs/timing-checks.md, "Synchrony metrics".
//
//   gesture::sync::SyncScores s = gesture::sync::ComputeSyncScores(mono, 22050, names, times_s, positions);
//   if (s.beat_consistency) std::printf("BC %.3f, BeatAlign %.3f\n", *s.beat_consistency, *s.beat_align);
//   if (s.beat_align) std::printf("BeatAlign lift over chance %+.3f\n", *s.beat_align - *s.beat_align_control);
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sync_metrics/motion_beats.h"
#include "sync_metrics/onsets.h"

namespace gesture::sync {

// Mean over `from` of exp(-d^2 / (2 sigma^2)), d = distance from each entry to the nearest entry of `to` (an
// empty `to` scores 0 for every entry). nullopt when `from` is empty. Throws Error "sync.params" for sigma <= 0.
std::optional<double> MeanGaussianMatch(const std::vector<double>& from, const std::vector<double>& to, double sigma);

// BEAT/EMAGE Beat Consistency: mean over joints of MeanGaussianMatch(audio_onsets, joint beats, sigma).
// nullopt without audio onsets or without joints.
std::optional<double> BeatConsistency(const std::vector<double>& audio_onsets_s,
                                      const std::vector<std::vector<double>>& joint_beats_s, double sigma_s = 0.3);

// AIST++ BeatAlign: MeanGaussianMatch(motion beats, audio beats, sigma); 0 without motion beats (as AIST++
// scores a motion without beats), nullopt without audio beats.
std::optional<double> BeatAlign(const std::vector<double>& audio_beats_s, const std::vector<double>& motion_beats_s,
                                double sigma_s = 0.05);

struct SyncParams {
  OnsetParams onsets;
  double min_joint_range = 0.01;  // joints that move less than this over the render (rad) are left out
  // BC: the trajectory sampled at 30 fps (BEAT2's rate), EMAGE's minima and threshold, sigma 0.3 s.
  double bc_fps = 30.0;
  PerJointBeatParams bc_beats;
  double bc_sigma_s = 0.3;
  // BeatAlign: the trajectory sampled at 60 fps (AIST++'s rate), order 10 frames, sigma 3 frames = 0.05 s.
  double beat_align_fps = 60.0;
  EnvelopeBeatParams beat_align_beats;
  double beat_align_sigma_s = 0.05;
  // Chance level: the scores' mean over `control_shuffles` draws of uniformly random onset times; draw k
  // (0-based) comes from std::mt19937_64 seeded control_seed + k (default: mt19937_64's own default seed).
  int control_shuffles = 100;
  uint64_t control_seed = 5489;
};

// The chance level of the two scores (ChanceSyncScores).
struct ChanceScores {
  std::optional<double> beat_consistency;  // nullopt exactly when BeatConsistency is: no onsets or no joints
  std::optional<double> beat_align;        // nullopt exactly when BeatAlign is: no onsets
};

// Mean over params.control_shuffles draws of BeatConsistency(onsets, joint_beats_s, bc_sigma_s) and
// BeatAlign(onsets, kinetic_beats_s, beat_align_sigma_s), each draw `audio_onsets` times uniform in
// [0, duration_s) (53 bits of a raw mt19937_64 output, so the value does not depend on the standard library's
// distributions), sorted. Deterministic: the same arguments give the same value on every platform. Throws Error
// "sync.params" for control_shuffles < 1, a negative onset count, a negative or non-finite duration, or a
// non-positive sigma.
ChanceScores ChanceSyncScores(int audio_onsets, double duration_s,
                              const std::vector<std::vector<double>>& joint_beats_s,
                              const std::vector<double>& kinetic_beats_s, const SyncParams& params = {});

struct SyncScores {
  std::optional<double> beat_consistency;  // nullopt: no onsets in the audio, or no joint moved
  std::optional<double> beat_align;        // nullopt: no onsets in the audio
  // Their chance level over the audio's duration (ChanceSyncScores); nullopt exactly when the score is.
  std::optional<double> beat_consistency_control;
  std::optional<double> beat_align_control;
  std::vector<double> audio_onsets_s;
  std::vector<std::string> joints;      // the moving joints both scores used
  int bc_motion_beats = 0;              // per-joint beats, summed over joints
  std::vector<double> kinetic_beats_s;  // BeatAlign's motion beats
};

// Onsets of `mono` (PCM in [-1, 1] at sample_rate) against the motion of the joints in `positions`
// ([sample][joint] at the increasing times_s, e.g. every physics step; pass the joints that share one unit,
// e.g. the revolute ones): both resampled by linear interpolation, joints that moved less than
// min_joint_range left out; the controls draw as many onsets as were detected over mono's duration. Throws the
// errors of DetectOnsets and ResampleAtFps, and "sync.params" for a non-positive sigma or control_shuffles < 1.
SyncScores ComputeSyncScores(const std::vector<float>& mono, int sample_rate, const std::vector<std::string>& names,
                             const std::vector<double>& times_s, const std::vector<std::vector<double>>& positions,
                             const SyncParams& params = {});

}  // namespace gesture::sync
