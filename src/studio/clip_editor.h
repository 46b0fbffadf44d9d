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

// {"name", "file", "duration_s", "stroke_joint", "sync": {...}, "document": <the clip file's JSON>,
//  "tracks": [{"joint", "lower", "upper", "keys": [[t, v], ...], "curve": [v at each sample_times]}],
//  "sample_times": [...]}. Throws Error "studio.clip" (404) for a name the mapping does not list.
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

struct SavedClip {
  std::string file;  // the clip file written (canonical path)
  animation::Clip clip;
};

// `document` is the edited clip file (JSON). Throws Error "studio.clip" (unknown clip; a different "name"),
// "studio.path" (the clip file outside the roots), the clip.* parse errors (as Error, 400) and ClipRejected
// (422). Nothing is written unless every check passes.
SavedClip SaveEditedClip(const animation::Library& library, const std::string& name, const nlohmann::json& document,
                         const ClipSaveParams& params, const PathPolicy& paths);

}  // namespace gesture::studio
