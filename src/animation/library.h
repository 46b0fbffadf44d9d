// The animation library: an index (docs/animation-format.md, "Library index") that defines intensity bins and maps
// (emotion, bin) to one or more clips, plus the looping idle layer. Every clip is validated against the robot.
//
// Usage:
//   auto robot = gesture::animation::LoadRobotLimits(gesture::DataPath("robots/haru/haru.urdf"));
//   auto library = gesture::animation::LoadLibrary(gesture::DataPath("animations/library.json"), robot);
//   const auto& bin = library.BinFor(0.82);                                  // "high"
//   const auto& clips = library.ClipsFor(gesture::Emotion::kJoy, bin.name);  // one or more, never empty
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "animation/clip.h"
#include "animation/robot_limits.h"
#include "core/emotion.h"
#include "core/error.h"

namespace gesture::animation {

// Intensities in [min, max) fall in the bin; the last bin also takes max (1.0).
struct IntensityBin {
  std::string name;
  double min = 0.0;
  double max = 1.0;
};

using ClipPtr = std::shared_ptr<const Clip>;

class Library {
 public:
  const std::string& source() const { return source_; }  // index path
  const std::string& name() const { return name_; }
  const std::vector<IntensityBin>& bins() const { return bins_; }
  // Intensity is clamped to [0, 1] first.
  size_t BinIndexFor(double intensity) const;
  const IntensityBin& BinFor(double intensity) const { return bins_[BinIndexFor(intensity)]; }
  // Never empty for a loaded library (every emotion x bin is required). Throws Error "library.value" for an
  // unknown bin name.
  const std::vector<ClipPtr>& ClipsFor(Emotion emotion, const std::string& bin) const;
  const ClipPtr& idle() const { return idle_; }
  const RobotLimits& robot() const { return robot_; }
  // Every distinct clip, idle first, then in index order.
  const std::vector<ClipPtr>& all_clips() const { return all_clips_; }

 private:
  friend struct LibraryBuilder;
  std::string source_;
  std::string name_;
  std::vector<IntensityBin> bins_;
  std::vector<std::vector<std::vector<ClipPtr>>> entries_;  // [emotion][bin] -> clips
  ClipPtr idle_;
  RobotLimits robot_;
  std::vector<ClipPtr> all_clips_;
};

// Loads and validates the index and all its clips; throws the first problem (library.* or clip.* ids).
Library LoadLibrary(const std::string& index_path, const RobotLimits& robot);

struct LibraryReport {
  std::vector<Error> issues;  // every problem found, in index order; empty = valid
  size_t clip_count = 0;      // distinct clips that were read
  size_t entry_count = 0;     // (emotion, bin) entries
  std::vector<std::string> clip_files;  // every clip file the index names (normalized paths), valid or not
};
// Same checks as LoadLibrary, but collects every problem instead of stopping at the first (gesture lint).
LibraryReport LintLibrary(const std::string& index_path, const RobotLimits& robot);

// True when the JSON text looks like a library index ("format": "gesture-library/1").
bool IsLibraryIndex(const std::string& json_text);

}  // namespace gesture::animation
