#include "mapping/grid.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "animation/library.h"
#include "core/error.h"
#include "core/file_util.h"
#include "image/draw.h"
#include "mapping/tile_video.h"
#include "pipeline/render_resources.h"

namespace gesture::mapping {
namespace {

namespace fs = std::filesystem;

constexpr double kLagAllowanceMs = 500.0;

std::string CellFolder(Emotion emotion, const std::string& bin) {
  return "cells/" + std::string(EmotionName(emotion)) + "-" + bin;
}

// Rows are emotions, columns bins; a header row with the bin names and a left column with the emotions.
image::Image LabelledSheet(const std::vector<std::string>& row_labels, const std::vector<std::string>& column_labels,
                           const std::vector<std::vector<std::string>>& cell_labels,
                           const std::vector<std::vector<image::Image>>& frames, const std::string& title) {
  int cell_w = 160, cell_h = 120;
  for (const auto& row : frames) {
    for (const auto& f : row) {
      if (f.width > 0) {
        cell_w = f.width;
        cell_h = f.height;
      }
    }
  }
  const int scale = 2, gap = 4, caption_h = 14;
  int label_w = 0;
  for (const std::string& r : row_labels) label_w = std::max(label_w, image::TextWidth(r, scale));
  label_w += 12;
  const int title_h = 24, header_h = 22;
  const int cols = static_cast<int>(column_labels.size()), rows = static_cast<int>(row_labels.size());
  image::Image sheet(label_w + cols * (cell_w + gap) + gap,
                     title_h + header_h + rows * (cell_h + caption_h + gap) + gap);
  image::FillRect(sheet, 0, 0, sheet.width, sheet.height, {28, 28, 32});
  image::DrawText(sheet, 6, 6, title, {235, 235, 235}, scale);
  for (int c = 0; c < cols; ++c) {
    const int x = label_w + c * (cell_w + gap) + gap;
    image::DrawText(sheet, x + (cell_w - image::TextWidth(column_labels[static_cast<size_t>(c)], scale)) / 2,
                    title_h + 4, column_labels[static_cast<size_t>(c)], {255, 210, 120}, scale);
  }
  for (int r = 0; r < rows; ++r) {
    const int y = title_h + header_h + r * (cell_h + caption_h + gap) + gap;
    image::DrawText(sheet, 6, y + cell_h / 2 - 6, row_labels[static_cast<size_t>(r)], {255, 210, 120}, scale);
    for (int c = 0; c < cols; ++c) {
      const int x = label_w + c * (cell_w + gap) + gap;
      const image::Image& f = frames[static_cast<size_t>(r)][static_cast<size_t>(c)];
      if (f.width > 0) {
        for (int yy = 0; yy < f.height && y + yy < sheet.height; ++yy) {
          std::copy(f.row(yy), f.row(yy) + static_cast<size_t>(f.width) * 3, sheet.row(y + yy) + x * 3);
        }
      } else {
        image::FillRect(sheet, x, y, cell_w, cell_h, {60, 20, 20});
        image::DrawText(sheet, x + 6, y + cell_h / 2 - 4, "no gesture", {255, 160, 160}, 1);
      }
      image::DrawText(sheet, x + 2, y + cell_h + 3, cell_labels[static_cast<size_t>(r)][static_cast<size_t>(c)],
                      {200, 200, 200}, 1);
    }
  }
  return sheet;
}

}  // namespace

GridResult RenderGrid(const pipeline::RenderJob& base, const GridParams& params) {
  const auto wall_start = std::chrono::steady_clock::now();
  if (params.output_dir.empty()) throw Error("grid.params", "no output folder given", {.field = "output_dir"});
  const std::vector<Emotion> emotions =
      params.emotions.empty() ? std::vector<Emotion>(kAllEmotions.begin(), kAllEmotions.end()) : params.emotions;

  // Stage 1 for every emotion before anything renders (speech forks a child; no GL may exist yet).
  pipeline::RenderJob job = base;
  job.emotion = emotions.front();
  // Every cell renders on the same scene, library and predictor, and plays clips other cells calibrated.
  if (!job.resources) job.resources = std::make_shared<pipeline::RenderResources>();
  pipeline::PreparedInputs prepared = pipeline::PrepareSpeechAndPrediction(job);
  const size_t word_count = prepared.predictions.size();
  GridResult result;
  const std::shared_ptr<const animation::Library> shared_library = pipeline::JobLibrary(job);
  const animation::Library& library = *shared_library;
  for (const auto& bin : library.bins()) result.bins.push_back(bin.name);
  // A stroke can reach a word from the rest pose when the word starts later than the slowest clip's stroke
  // plus the largest actuator lag we measured (about 420 ms, docs/scheduling.md).
  double earliest_ms = 0.0;
  for (const animation::ClipPtr& clip : library.all_clips()) {
    earliest_ms = std::max(earliest_ms, 1000.0 * clip->sync().stroke + kLagAllowanceMs);
  }
  if (params.word_index >= 0) {
    if (static_cast<size_t>(params.word_index) >= word_count) {
      throw Error("grid.params",
                  "word index " + std::to_string(params.word_index) + " is past the last word (" +
                      std::to_string(word_count) + " words)",
                  {.field = "word_index"});
    }
    result.word_index = params.word_index;
  } else {
    // The word the predictor is surest about under any of the emotions, among the words late enough that a
    // stroke can reach them from the rest pose (docs/mapping-prototyping.md).
    const std::shared_ptr<pipeline::SharedPredictor> predictor = pipeline::JobPredictor(job);
    const auto& words = prepared.speech.words;
    const bool any_late =
        std::any_of(words.begin(), words.end(), [&](const WordTiming& w) { return w.start_ms >= earliest_ms; });
    double best = -1.0;
    for (Emotion e : emotions) {
      const auto predictions = predictor->Predict(prepared.speech.text, e, prepared.speech.words);
      for (const WordPrediction& p : predictions) {
        const bool late = words.at(static_cast<size_t>(p.word_index)).start_ms >= earliest_ms;
        // Without a late enough word, the latest one comes closest.
        const double score = any_late ? (late ? p.placement_probability : -1.0)
                                      : words.at(static_cast<size_t>(p.word_index)).start_ms;
        if (score > best) {
          best = score;
          result.word_index = p.word_index;
        }
      }
    }
  }
  result.word = prepared.predictions.at(static_cast<size_t>(result.word_index)).word;

  std::vector<std::string> row_labels, videos, video_labels;
  std::vector<std::vector<std::string>> cell_labels;
  std::vector<std::vector<image::Image>> frames;
  const size_t total = emotions.size() * library.bins().size();
  for (Emotion emotion : emotions) {
    row_labels.emplace_back(EmotionName(emotion));
    cell_labels.emplace_back();
    frames.emplace_back();
    for (const animation::IntensityBin& bin : library.bins()) {
      GridCell cell;
      cell.emotion = emotion;
      cell.bin = bin.name;
      cell.intensity = 0.5 * (bin.min + bin.max);
      cell.folder = CellFolder(emotion, bin.name);
      pipeline::PreparedInputs cell_inputs = prepared;
      for (WordPrediction& p : cell_inputs.predictions) {
        const bool chosen = p.word_index == result.word_index;
        p.placement = chosen;
        p.placement_probability = chosen ? 1.0 : 0.0;
        p.intensity = chosen ? cell.intensity : 0.0;
      }
      cell_inputs.overrides.clear();  // the cell's one gesture replaces the text's marks (docs/markup.md)
      cell_inputs.predictor_name = "grid: one gesture on word " + std::to_string(result.word_index) + " at intensity " +
                                   std::to_string(cell.intensity);
      pipeline::RenderJob cell_job = job;
      cell_job.emotion = emotion;
      cell_job.output_dir = (fs::path(params.output_dir) / cell.folder).string();
      cell_job.progress = false;
      std::fprintf(stderr, "\r[grid] cell %zu/%zu: %s / %s   ", result.cells.size() + 1, total,
                   std::string(EmotionName(emotion)).c_str(), bin.name.c_str());
      const pipeline::RenderOutputs out = pipeline::RenderPrepared(cell_job, cell_inputs);
      cell.summary = out.report.summary;
      image::Image frame;
      if (!out.report.gestures.empty()) {
        const report::MeasuredStroke& g = out.report.gestures.front();
        cell.clip = g.planned.clip;
        cell.delta_ms = g.delta_ms;
        cell.band = std::string(report::BandName(g.band));
        if (!out.stroke_frames.empty()) frame = out.stroke_frames.front();
      }
      result.all_pass = result.all_pass && cell.summary.pass;
      char caption[160];
      if (cell.delta_ms) {
        std::snprintf(caption, sizeof caption, "%s %+.0f ms %s", cell.clip.c_str(), *cell.delta_ms, cell.band.c_str());
      } else {
        std::snprintf(caption, sizeof caption, "dropped");
      }
      cell_labels.back().emplace_back(caption);
      frames.back().push_back(std::move(frame));
      if (base.video) {
        videos.push_back(cell_job.output_dir + "/video.mp4");
        video_labels.push_back(std::string(EmotionName(emotion)) + " / " + bin.name + ": " +
                               (cell.clip.empty() ? "dropped" : cell.clip));
      }
      result.cells.push_back(std::move(cell));
    }
  }
  std::fprintf(stderr, "\n[grid] %s\n", pipeline::DescribeResourcesStats(job.resources->stats()).c_str());

  const std::string title = "\"" + result.word + "\" (word " + std::to_string(result.word_index) + ") - mapping " +
                            library.name();
  if (base.video) {
    image::WritePng(params.output_dir + "/contact_sheet.png",
                    LabelledSheet(row_labels, result.bins, cell_labels, frames, title));
    std::fprintf(stderr, "[grid] tiling %zu videos\n", videos.size());
    TileVideos({.inputs = videos,
                .labels = video_labels,
                .columns = static_cast<int>(library.bins().size()),
                .tile_width = base.render.width,
                .tile_height = base.render.height,
                .output = params.output_dir + "/grid.mp4"});
  }

  nlohmann::json cells = nlohmann::json::array();
  for (const GridCell& c : result.cells) {
    cells.push_back({{"emotion", std::string(EmotionName(c.emotion))},
                     {"bin", c.bin},
                     {"intensity", c.intensity},
                     {"clip", c.clip},
                     {"folder", c.folder},
                     {"delta_ms", c.delta_ms ? nlohmann::json(*c.delta_ms) : nlohmann::json(nullptr)},
                     {"band", c.band},
                     {"pass", c.summary.pass}});
  }
  nlohmann::json doc = {{"format", "gesture-grid/1"}, {"text", prepared.speech.text},
                        {"word", result.word},        {"word_index", result.word_index},
                        {"mapping", library.name()},  {"mapping_source", library.source()},
                        {"bins", result.bins},        {"cells", cells},
                        {"all_pass", result.all_pass}};
  WriteFileAtomic(params.output_dir + "/grid.json", doc.dump(2) + "\n");
  result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace gesture::mapping
