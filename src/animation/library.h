// Module animation: clips, the library index (emotion x intensity bin), URDF limits and kinematics, validation.
// The animation library: an index (docs/animation-format.md, "Library index") that defines intensity bins and maps
// (emotion, bin) to one or more clips, plus the looping idle layer. Every clip is validated against the robot.
//
// Usage:
//   auto robot = gesture::animation::LoadRobotLimits(gesture::DataPath("robots/haru/haru.urdf"));
//   auto library = gesture::animation::LoadLibrary(gesture::DataPath("animations/library.json"), robot);
//   const auto& bin = library.BinFor(0.82);                                  // "high"
//   const auto& clips = library.ClipsFor(gesture::Emotion::kJoy, bin.name);  // one or more, never empty
//   // the clip for the gesture on word 7 after a gesture that played "joy_high":
//   const auto& clip = library.ChooseVariant(gesture::Emotion::kJoy, bin.name, 7, "joy_high");
//   double scale = gesture::animation::AmplitudeScale(*clip, bin, 0.82);  // multiply the joint values by this
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "animation/beat_style.h"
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

// A clip the index lists under another emotion or bin than its metadata names (docs/animation-format.md,
// "Remapping"): the mapping decides where a clip plays; the metadata records what it was authored for.
struct ClipRemap {
  std::string clip;                     // clip name
  std::string authored_emotion;         // the clip's metadata.emotion (the listed emotion when it names none)
  std::string authored_bin;             // the clip's metadata.intensity_bin (the listed bin when it names none)
  Emotion emotion = Emotion::kNeutral;  // where the index lists it
  std::string bin;
  std::string field;  // "clips.joy.mid[0]" ("clips.joy.mid" for a single file name)
};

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
  // The variant to play for a gesture on word `word_index` (docs/animation-format.md, "Variant choice"): the
  // bin's clips in index order, clips[word_index mod n]; when that is the clip of the previous gesture
  // (`previous_clip`, its name; "" for the first gesture) and the bin has another variant, the next one in the list
  // (clips[(word_index + 1) mod n]) instead. Deterministic: same arguments, same clip; never repeats the previous
  // gesture's clip when the bin has two or more (a loaded library has no duplicate within a bin). Throws like
  // ClipsFor for an unknown bin.
  const ClipPtr& ChooseVariant(Emotion emotion, const std::string& bin, int word_index,
                               const std::string& previous_clip) const;
  const ClipPtr& idle() const { return idle_; }
  // The emotion's beat style ("beats" section, docs/animation-format.md "Beat styles"); nullptr: no beats.
  const BeatStyle* BeatStyleFor(Emotion emotion) const;
  const RobotLimits& robot() const { return robot_; }
  // Every distinct clip, idle first, then in index order.
  const std::vector<ClipPtr>& all_clips() const { return all_clips_; }
  // The files it was read from: the index, then each clip file the index names, in reading order (the URDF of its
  // limits is robot().source). What to watch for changes.
  const std::vector<std::string>& files() const { return files_; }
  // Every listing of a clip under another emotion or bin than its metadata names, in index order.
  const std::vector<ClipRemap>& remaps() const { return remaps_; }
  // The remap of `clip` listed under (emotion, bin); nullptr when it is not listed there or plays as authored.
  const ClipRemap* RemapOf(Emotion emotion, const std::string& bin, const std::string& clip) const;

 private:
  friend struct LibraryBuilder;
  std::string source_;
  std::string name_;
  std::vector<IntensityBin> bins_;
  std::vector<std::vector<std::vector<ClipPtr>>> entries_;  // [emotion][bin] -> clips
  ClipPtr idle_;
  std::vector<std::optional<BeatStyle>> beat_styles_;  // [emotion]; empty without a "beats" section
  RobotLimits robot_;
  std::vector<ClipPtr> all_clips_;
  std::vector<std::string> files_;
  std::vector<ClipRemap> remaps_;
};

// Loads and validates the index and all its clips; throws the first problem (library.* or clip.* ids).
Library LoadLibrary(const std::string& index_path, const RobotLimits& robot);

// Which library to load against which robot; empty paths are the shipped defaults.
struct LibrarySource {
  std::string index_path;  // "" = animations/library.json under the data root
  std::string urdf_path;   // "" = the default robot's URDF, robots/haru/haru.urdf under the data root
};
// LoadLibrary(index, LoadRobotLimits(urdf)) with the defaults filled in: the one way the commands load the
// library for a text's clip= and bin= marks and for scheduling (gesture predict, the render pipeline). Throws
// the URDF's errors (robot.*), then LoadLibrary's.
Library LoadLibrary(const LibrarySource& source);

struct LibraryReport {
  std::vector<Error> issues;            // every problem found, in index order; empty = valid
  size_t clip_count = 0;                // distinct clips that were read
  size_t entry_count = 0;               // (emotion, bin) entries
  size_t variant_count = 0;             // clips listed over all entries (each (emotion, bin, clip) once)
  std::vector<std::string> clip_files;  // every clip file the index names (normalized paths), valid or not
  // Remarks that are not problems (LoadLibrary accepts them): "library.single_variant" for each emotion x bin with
  // only one clip (every gesture of that bin looks the same); "library.no_beats" for each emotion a "beats" section
  // leaves out (it plays no beat layer).
  std::vector<Error> notes;
  // Accepted, but worth a look: "library.remapped" for each clip listed under another emotion or bin than its
  // metadata names (one per listing; Library::remaps()).
  std::vector<Error> warnings;
};
// Same checks as LoadLibrary, but collects every problem instead of stopping at the first (gesture lint).
LibraryReport LintLibrary(const std::string& index_path, const RobotLimits& robot);
// The same for index text already in memory (tests, fuzzing): clip files are still read, relative to index_path.
LibraryReport LintLibraryText(const std::string& index_text, const std::string& index_path, const RobotLimits& robot);

// Continuous intensity inside a bin: the factor the clip's joint values are multiplied by (around the home pose 0)
// for a gesture of predicted `intensity` (clamped to [0, 1], then to the bin). Linear from the clip's
// amplitude.at_bin_min at bin.min to amplitude.at_bin_max at bin.max; 1 for a clip without "amplitude".
double AmplitudeScale(const Clip& clip, const IntensityBin& bin, double intensity);

// True when the JSON text looks like a library index ("format": "gesture-library/1").
bool IsLibraryIndex(const std::string& json_text);

}  // namespace gesture::animation
