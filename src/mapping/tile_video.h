// Tiles several videos of the same size and length into one (ffmpeg xstack), each tile labelled in its
// top-left corner (ffmpeg drawtext), with the first input's audio. Used by the mapping grid and the A/B
// side-by-side video.
//
//   TileVideos({.inputs = {"A/video.mp4", "B/video.mp4"}, .labels = {"A: haru-basic", "B: mine"}, .columns = 2,
//               .output = "compare/side_by_side.mp4"});
#pragma once

#include <string>
#include <vector>

namespace gesture::mapping {

struct TileParams {
  std::vector<std::string> inputs;  // same frame size and rate
  std::vector<std::string> labels;  // one per input (ASCII is safest; drawn with DejaVu Sans when installed)
  int columns = 2;
  int tile_width = 0;  // every input's frame size
  int tile_height = 0;
  std::string output;  // .mp4, written atomically
  int crf = 23;
};

// Throws Error "video.tile" naming the output and quoting ffmpeg's last log lines when it fails.
void TileVideos(const TileParams& params);

}  // namespace gesture::mapping
