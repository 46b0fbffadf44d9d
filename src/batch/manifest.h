// Batch manifests: JSON Lines, one render per line (format: docs/batch.md). GL-free (target gesture_batch_data).
//
//   gesture::batch::Manifest m = gesture::batch::ReadManifest("renders.jsonl");
//   for (const gesture::batch::BatchItem& item : m.items) ...;   // manifest order, item.index = 0, 1, ...
//
// Every problem is an Error "batch.manifest" naming the manifest file, the line and the field: unknown keys,
// wrong types, a missing or duplicate id, an id that is not safe as a folder name, text/timings missing, a
// referenced file that does not exist. Blank lines and lines whose first non-blank character is '#' are skipped.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace gesture::batch {

// One render of the manifest, validated, with its relative paths resolved against the manifest's folder.
struct BatchItem {
  int index = 0;  // position among the manifest's items (0-based; comments and blank lines do not count)
  int line = 0;   // 1-based line of the manifest
  std::string id;

  std::string text;
  std::string timings;  // resolved path, or ""
  std::string audio;    // resolved path, or "" (needs timings)
  std::string emotion;  // canonical name (core/emotion.h)
  std::string mapping;  // resolved path, or "" (the default library)
  std::string model;    // "" (default model), "baseline", or a resolved model directory

  std::string quality = "review";  // "draft" | "review"
  int width = 640;
  int height = 480;
  std::string camera = "three_quarter";
  double fps = 30.0;
  double lead_ms = -80.0;
  bool video = true;
  bool beats = true;  // the beat layer (pipeline::RenderJob::beats)

  // Every setting above (except index/line) as one JSON object with defaults filled in: what a render folder
  // records so that resume can tell whether it was rendered from the same settings. "beats" is written only when
  // false, so the records of folders rendered before the setting existed still match their items.
  nlohmann::json Spec() const;
};

// The most items a manifest may hold (and a batch.json may list when read back): the main process keeps every
// item's prepared speech until rendering, so a larger set is several manifests or shards.
inline constexpr int kMaxManifestItems = 1'000'000;

struct Manifest {
  std::string path;         // as given
  std::string fingerprint;  // "fnv1a64:<16 hex>" of the manifest bytes (shard reports of one manifest match)
  std::vector<BatchItem> items;
};

// `text` is the manifest's contents, `path` its name (for messages and relative paths).
Manifest ParseManifest(const std::string& text, const std::string& path);
// Reads and parses; Error "io.read" when the file cannot be read.
Manifest ReadManifest(const std::string& path);

// True for ids usable as one folder name: 1-100 characters of [A-Za-z0-9._-], starting with a letter or digit.
bool IsSafeId(const std::string& id);

// 64-bit FNV-1a of `bytes`, as "fnv1a64:<16 lowercase hex digits>".
std::string Fingerprint(const std::string& bytes);

}  // namespace gesture::batch
