// The studio's clip panel: a mapping listed for the page (which clip plays where), one clip with its curves
// sampled as the player samples them (so the page draws exactly what plays), and saving an edited clip: parsed
// as a clip file, checked with lint's rules against the mapping's URDF (animation::ValidateClip), and only then
// written, atomically, in the shipped clips' layout (animation::ClipFileText).
//
//   nlohmann::json clip = ClipForEditor(library, "joy_high");        // keys, curves, sync points, limits
//   SavedClip saved = SaveEditedClip(library, "joy_high", edited, {.stroke_follows_peak = true}, paths);
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "animation/library.h"
#include "core/error.h"
#include "studio/path_policy.h"

namespace gesture::studio {

// {"name", "source", "bins": [...], "slots": {"joy": {"mid": ["joy_mid", ...]}, ...}, "idle",
//  "clips": [{"name", "file", "slots": ["joy/mid", ...], "authored_for": "joy/mid"}]}
nlohmann::json MappingForEditor(const animation::Library& library);

// {"name", "duration_s", "stroke_joint", "sync": {...}, "tracks": [{"joint", "lower", "upper",
//  "keys": [[t, v, interpolation], ...], "curve": [v at each sample_times]}], "sample_times": [...]}: the clip as the
// player samples it (Track::ValueAt), with the robot's limits of each joint.
nlohmann::json ClipCurves(const animation::Clip& clip, const animation::RobotLimits& robot, double sample_hz = 100.0);

// ClipCurves of a clip of the mapping, with "file" and "document" (the clip file's JSON). Throws Error
// "studio.clip" (404) for a name the mapping does not list.
nlohmann::json ClipForEditor(const animation::Library& library, const std::string& name, double sample_hz = 100.0);

struct ClipSaveParams {
  // Move the stroke sync point to the stroke joint's peak (to the ms) before checking, so a designer who moves
  // the stroke key does not also have to move the sync point by hand.
  bool stroke_follows_peak = false;
};

// A save that lint's rules refuse: every issue, answered 422 with all of them.
class ClipRejected : public Error {
 public:
  ClipRejected(const std::string& clip, std::vector<Error> issues);
  const std::vector<Error>& issues() const { return issues_; }

 private:
  std::vector<Error> issues_;
};

// An edited clip, parsed (and its stroke sync moved to the peak when asked), with what lint's rules say of it.
struct EditedClip {
  animation::Clip clip;
  std::vector<Error> issues;  // animation::ValidateClip against the mapping's URDF; empty: it may be saved
};

// Checks an edit without writing anything (the page's live preview). Throws Error "studio.clip" (unknown clip, a
// different "name"), "studio.request" (not an object) and the clip.* parse errors.
EditedClip CheckEditedClip(const animation::Library& library, const std::string& name, const nlohmann::json& document,
                           const ClipSaveParams& params);

struct SavedClip {
  std::string file;  // the clip file written (canonical path)
  animation::Clip clip;
};

// `document` is the edited clip file (JSON). Throws what CheckEditedClip throws, Error "studio.path" (the clip
// file outside the roots) and ClipRejected (422) when lint's rules refuse it. Nothing is written unless every
// check passes.
SavedClip SaveEditedClip(const animation::Library& library, const std::string& name, const nlohmann::json& document,
                         const ClipSaveParams& params, const PathPolicy& paths);

}  // namespace gesture::studio
