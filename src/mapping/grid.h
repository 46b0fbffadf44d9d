// Module mapping: mapping prototyping: the emotion x bin grid, A/B comparison of two mappings, ffmpeg tiling.
// Mapping prototyping, part 1: the emotion x intensity-bin grid of a mapping for one sentence.
//
//   pipeline::RenderJob base;               // text (or timings), mapping, model, robot; emotion is ignored
//   base.text = "The huge wave crashed on the tiny boat.";
//   GridParams params{.output_dir = "renders/grid"};
//   GridResult grid = RenderGrid(base, params);
//   // renders/grid/contact_sheet.png  rows = emotions, columns = bins, each cell the frame at its stroke
//   // renders/grid/grid.mp4           every cell's video tiled the same way, labelled, with the speech
//   // renders/grid/grid.json          what each cell played and how its stroke landed
//   // renders/grid/cells/<emotion>-<bin>/   each cell's full render folder
//
// Each cell plays exactly one gesture, on the same word: the word the predictor places most confidently (over
// all emotions), or GridParams::word_index. Its intensity is the middle of the cell's bin, so the cell shows the
// clip the mapping chooses for (emotion, bin). When a bin lists several clips the choice is the schedule's
// (word index modulo the number of clips, docs/scheduling.md); the cell's label names the clip.
#pragma once

#include <string>
#include <vector>

#include "check/measure.h"
#include "core/emotion.h"
#include "pipeline/render_job.h"

namespace gesture::mapping {

struct GridParams {
  std::vector<Emotion> emotions;  // rows; empty = every emotion
  int word_index = -1;            // the gesture's word; < 0 = the predictor's most confident word
  std::string output_dir;
};

struct GridCell {
  Emotion emotion = Emotion::kNeutral;
  std::string bin;
  double intensity = 0.0;  // the bin's middle
  std::string clip;        // what the schedule chose ("" when the gesture was dropped)
  std::string folder;      // cells/<emotion>-<bin>, relative to the grid folder
  report::TimingSummary summary;
  std::optional<double> delta_ms;  // sim stroke - onset of the cell's gesture
  std::string band;
};

struct GridResult {
  std::string word;
  int word_index = 0;
  std::vector<std::string> bins;
  std::vector<GridCell> cells;  // row-major: emotion, then bin
  bool all_pass = true;
  double wall_seconds = 0.0;
};

// Throws Error "grid.params" (bad word index, empty emotion list after parsing), and the pipeline's errors.
GridResult RenderGrid(const pipeline::RenderJob& base, const GridParams& params);

}  // namespace gesture::mapping
