// The bodies of the studio's clip editor, PUT /api/clip and POST /api/clip/preview ({name, clip,
// stroke_follows_peak?}; studio/clip_editor.h, docs/studio.md): parsed as the server parses a request body, the
// edited clip checked against the shipped mapping (CheckEditedClip, which a save runs before writing), then its
// curves sampled as the preview answers and its file text made as a save writes it (in memory: nothing is
// written). No server runs.
#include "animation/clip.h"
#include "animation/library.h"
#include "core/json_util.h"
#include "fuzz_support.h"
#include "studio/clip_editor.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const gesture::animation::Library library = gesture::animation::LoadLibrary(gesture::animation::LibrarySource{});
  const std::string body = gesture::fuzz::Bytes(data, size);
  gesture::fuzz::RejectsCleanly([&] {
    const nlohmann::json doc = gesture::ParseJsonText(body, "request body", "studio.json");
    // the shape the server checks before calling the editor (studio_http.cc ParseClipEdit)
    if (!doc.is_object() || !doc.contains("name") || !doc["name"].is_string() || !doc.contains("clip")) return;
    if (doc.contains("stroke_follows_peak") && !doc["stroke_follows_peak"].is_boolean()) return;
    const gesture::studio::ClipSaveParams params{.stroke_follows_peak = doc.value("stroke_follows_peak", false)};
    const auto edited = gesture::studio::CheckEditedClip(library, doc["name"].get<std::string>(), doc["clip"], params);
    (void)gesture::studio::ClipCurves(edited.clip, library.robot(), 20.0).dump();
    if (edited.issues.empty()) (void)gesture::animation::ClipFileText(edited.clip);
  });
  return 0;
}
