// gesture grid: every emotion x intensity bin of a mapping for one sentence, as one labelled contact sheet and
// one tiled video (mapping/grid.h).
#include <cstdio>

#include "cli/command.h"
#include "cli/number_option.h"
#include "cli/render_options.h"
#include "cli/usage_error.h"
#include "core/emotion.h"
#include "mapping/grid.h"

namespace gesture::cli {
namespace {

struct GridOptions {
  pipeline::RenderJob job;  // the flags that set a job field directly; RunGrid adds the rest
  std::string emotions;
  mapping::GridParams params;
  bool no_video = false;
  RenderOptions render;
};

void RunGrid(const GridOptions& o) {
  pipeline::RenderJob job = o.job;
  o.render.ApplyTo(job);
  job.video = !o.no_video;
  mapping::GridParams params = o.params;
  params.emotions = ParseEmotionList(o.emotions);
  const mapping::GridResult grid = mapping::RenderGrid(job, params);
  std::printf("grid of '%s' (word %d) over %zu emotions x %zu bins, %.1f s\n", grid.word.c_str(), grid.word_index,
              grid.cells.size() / std::max<size_t>(1, grid.bins.size()), grid.bins.size(), grid.wall_seconds);
  std::printf("%-10s %-6s %-16s %10s  %s\n", "emotion", "bin", "clip", "delta ms", "band");
  for (const mapping::GridCell& c : grid.cells) {
    std::printf("%-10s %-6s %-16s %10s  %s\n", std::string(EmotionName(c.emotion)).c_str(), c.bin.c_str(),
                c.clip.empty() ? "(dropped)" : c.clip.c_str(),
                c.delta_ms ? std::to_string(static_cast<int>(*c.delta_ms)).c_str() : "-", c.band.c_str());
  }
  std::printf("wrote %s: %sgrid.json cells/\n", params.output_dir.c_str(),
              o.no_video ? "" : "contact_sheet.png grid.mp4 ");
  if (!grid.all_pass) throw ExitCode{1, "timing check failed in at least one cell (see grid.json)"};
}

void AddGridOptions(CLI::App& command, GridOptions& o) {
  command.description(
      "Render every emotion x intensity bin of a mapping for one sentence: one gesture per cell, on the same word,\n"
      "at the middle of the cell's bin. Writes into OUT: contact_sheet.png (rows = emotions, columns = bins, each\n"
      "cell the frame at its measured stroke, labelled with clip and stroke delta), grid.mp4 (every cell's video\n"
      "tiled the same way, labelled, with the speech), grid.json, and cells/<emotion>-<bin>/ (full render\n"
      "folders). Exits 1 when a cell's stroke misses the lenient band. Format: docs/mapping-prototyping.md.");
  o.render.size = "320x240";
  o.render.quality = "draft";
  command.add_option("--text", o.job.text, "Utterance (UTF-8)");
  RequireExistingFile(command.add_option("--timings", o.job.timings_path,
                                         "Imported word timings (TextGrid/JSON) instead of synthesis"));
  RequireExistingFile(command.add_option("--audio", o.job.audio_path, "Recording that matches --timings (WAV)"));
  RequireExistingFile(
      command.add_option("--mapping", o.job.mapping, "Animation library index (default animations/library.json)"));
  command.add_option("--model", o.job.model, "Predictor that picks the gesture word (default model or 'baseline')");
  RequireEmotion(command.add_option("--emotions", o.emotions, "Comma-separated rows (default: all 8 emotions)"), true);
  AddNumber(command, "--word", o.params.word_index,
            "Index of the word that gets the gesture (default: the word the predictor places most confidently)",
            {0, 100000});
  command.add_option("-o,--output", o.params.output_dir, "Output folder (created if missing)")->required();
  command.add_flag("--no-video", o.no_video, "Simulate and measure only (grid.json; no sheet, no video)");
  o.render.AddTo(command);
}

const Registrar kRegistrar("grid", "every emotion x intensity bin of a mapping on one text", &AddGridOptions, &RunGrid);

}  // namespace
}  // namespace gesture::cli
