#include "regress/regress.h"

#include <chrono>
#include <cmath>
#include <cstdarg>
#include <filesystem>
#include <map>
#include <optional>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/file_util.h"
#include "golden/frame_compare.h"
#include "golden/timing_compare.h"
#include "image/image.h"
#include "pipeline/render_job.h"
#include "pipeline/render_resources.h"
#include "report/timing_report.h"

namespace gesture::regress {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

void Log(std::FILE* log, const char* format, ...) {
  if (!log) return;
  va_list args;
  va_start(args, format);
  std::vfprintf(log, format, args);
  va_end(args);
  std::fflush(log);
}

std::string Printf(const char* format, auto... args) {
  char buf[1024];
  std::snprintf(buf, sizeof buf, format, args...);
  return buf;
}

double Seconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }

void MakeDirs(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw Error("io.write", "cannot create folder: " + ec.message(), {.file = dir.string()});
}

}  // namespace

pipeline::RenderJob CaseJob(const Suite& suite, const SuiteCase& c, const RegressParams& params) {
  pipeline::RenderJob job;
  job.text = c.text;
  job.timings_path = c.timings_path;
  job.audio_path = c.audio_path;
  job.speech.voice = suite.render.voice;
  job.speech.rate_wpm = suite.render.rate_wpm;
  job.emotion = c.emotion;
  job.model = c.model.empty() ? suite.render.model : c.model;
  job.mapping = params.mapping;
  job.render = suite.render.params;
  job.fps = suite.render.fps;
  job.video = true;
  job.beats = c.beats;
  job.progress = false;
  job.output_dir = (fs::path(params.output_dir) / c.id).string();
  return job;
}

namespace {

// The case's intensity override: the k-th placed word gets intensity[k % n].
void OverrideIntensities(const SuiteCase& c, pipeline::PreparedInputs& prepared) {
  if (c.intensity.empty()) return;
  size_t k = 0;
  for (WordPrediction& p : prepared.predictions) {
    if (p.placement) p.intensity = c.intensity[k++ % c.intensity.size()];
  }
}

using Key = std::pair<int, std::string>;

std::string Who(const report::MeasuredStroke& g) {
  return "'" + g.planned.word + "' (word " + std::to_string(g.planned.word_index) + ", clip " + g.planned.clip + ")";
}

// Rewrites <golden>/timing.json and <golden>/frames/ from this run.
void WriteGoldens(const fs::path& golden_dir, const std::string& timing_path, const report::TimingReport& actual,
                  const pipeline::RenderOutputs& out) {
  const fs::path frames_dir = golden_dir / "frames";
  MakeDirs(frames_dir);
  for (const auto& entry : fs::directory_iterator(frames_dir)) {
    if (entry.path().extension() == ".png") fs::remove(entry.path());
  }
  for (size_t i = 0; i < actual.gestures.size() && i < out.stroke_frames.size(); ++i) {
    const report::PlannedStroke& g = actual.gestures[i].planned;
    image::WritePng((frames_dir / StrokeFrameName(g.word_index, g.word)).string(), out.stroke_frames[i]);
  }
  WriteFileAtomic((golden_dir / "timing.json").string(), ReadFile(timing_path));
}

void RunCase(const Suite& suite, const SuiteCase& c, const RegressParams& params, const pipeline::RenderJob& job,
             const pipeline::PreparedInputs& prepared, CaseResult& result) {
  const fs::path case_out = job.output_dir;
  const fs::path diff_dir = case_out / "diff";
  std::error_code ec;
  fs::remove_all(diff_dir, ec);
  const pipeline::RenderOutputs out = pipeline::RenderPrepared(job, prepared);
  const std::string timing_path = (case_out / "timing.json").string();
  const report::TimingReport actual = report::ReadTimingReport(timing_path);
  result.gestures = static_cast<int>(actual.gestures.size());
  for (const auto& g : actual.gestures) result.clips_csv += (result.clips_csv.empty() ? "" : ",") + g.planned.clip;

  for (int i : report::GesturesOutsideBand(actual, report::RequiredBand::kLenient)) {
    const auto& g = actual.gestures[i];
    result.findings.push_back(Who(g) + Printf(": delta %+.1f ms is a miss, outside the lenient band", g.delta_ms));
  }

  const fs::path golden_dir = suite.GoldenDir(c);
  const fs::path golden_timing = golden_dir / "timing.json";
  std::optional<report::TimingReport> golden;
  if (fs::exists(golden_timing)) golden = report::ReadTimingReport(golden_timing.string());
  std::vector<std::string> changes;
  if (golden) {
    const auto cmp = golden::CompareTimings(actual, *golden, {.tolerance_ms = suite.tolerance_ms});
    for (const auto& f : cmp.findings) changes.push_back(f.Describe());
  } else {
    changes.push_back("no golden " + golden_timing.string() +
                      (params.update ? " (new)" : "; run `gesture regress --update` to create it"));
  }

  // Frames of the gestures the golden also has.
  std::map<Key, bool> in_golden;
  if (golden) {
    for (const auto& g : golden->gestures) in_golden[{g.planned.word_index, g.planned.word}] = true;
    for (size_t i = 0; i < actual.gestures.size(); ++i) {
      const auto& g = actual.gestures[i];
      if (!in_golden.count({g.planned.word_index, g.planned.word})) continue;
      if (i >= out.stroke_frames.size()) {
        changes.push_back(Who(g) + ": no stroke frame was rendered");
        continue;
      }
      const std::string name = StrokeFrameName(g.planned.word_index, g.planned.word);
      const fs::path golden_frame = golden_dir / "frames" / name;
      if (!fs::exists(golden_frame)) {
        changes.push_back(Who(g) + ": no golden frame " + golden_frame.string());
        continue;
      }
      if (!params.update) MakeDirs(diff_dir);
      const auto cmp = golden::CompareFrameWithGolden(out.stroke_frames[i], golden_frame.string(),
                                                      params.update ? "" : (diff_dir / name).string(), suite.frames);
      ++result.frames_compared;
      if (!cmp.pass) {
        changes.push_back(Who(g) + Printf(": stroke frame at %.1f ms differs: ", out.stroke_frame_times_ms[i]) +
                          cmp.Describe() + (params.update ? "" : "; diff " + (diff_dir / name).string()));
      }
    }
  }
  if (fs::exists(diff_dir) && fs::is_empty(diff_dir, ec)) fs::remove(diff_dir, ec);

  if (params.update) {
    WriteGoldens(golden_dir, timing_path, actual, out);
    result.golden_written = true;
    // What changed is reported, not a failure: the goldens now hold this run.
    for (auto& change : changes) Log(params.log, "    changed: %s\n", change.c_str());
  } else {
    result.findings.insert(result.findings.end(), changes.begin(), changes.end());
  }
}

nlohmann::json ToJson(const RegressResult& r, const RegressParams& params) {
  nlohmann::json cases = nlohmann::json::array();
  for (const CaseResult& c : r.cases) {
    cases.push_back({{"id", c.id},
                     {"gestures", c.gestures},
                     {"clips", c.clips_csv},
                     {"frames_compared", c.frames_compared},
                     {"findings", c.findings},
                     {"error", c.error},
                     {"golden_written", c.golden_written},
                     {"wall_s", std::round(c.wall_seconds * 100.0) / 100.0},
                     {"pass", c.pass()}});
  }
  return {{"suite", params.suite_dir},
          {"mapping", params.mapping},
          {"update", params.update},
          {"pass", r.pass()},
          {"gestures", r.gestures},
          {"findings", r.findings},
          {"wall_s", std::round(r.wall_seconds * 100.0) / 100.0},
          {"cases", std::move(cases)}};
}

}  // namespace

bool RegressResult::pass() const {
  for (const CaseResult& c : cases) {
    if (!c.error.empty()) return false;
    if (!update && !c.findings.empty()) return false;
  }
  return true;
}

std::string StrokeFrameName(int word_index, const std::string& word) {
  std::string slug;
  for (char ch : word) {
    const char lower = (ch >= 'A' && ch <= 'Z') ? static_cast<char>(ch - 'A' + 'a') : ch;
    if ((lower >= 'a' && lower <= 'z') || (lower >= '0' && lower <= '9')) slug += lower;
  }
  return Printf("w%03d_%s.png", word_index, slug.c_str());
}

RegressResult RunRegression(const RegressParams& params) {
  const auto start = Clock::now();
  const Suite suite = LoadSuite(params.suite_dir);
  std::vector<const SuiteCase*> selected;
  for (const std::string& id : params.cases) {
    const SuiteCase* found = nullptr;
    for (const SuiteCase& c : suite.cases) found = c.id == id ? &c : found;
    if (!found)
      throw Error("regress.case", "the suite has no case '" + id + "'",
                  {.file = suite.manifest_path, .field = "cases"});
    selected.push_back(found);
  }
  if (params.cases.empty()) {
    for (const SuiteCase& c : suite.cases) selected.push_back(&c);
  }
  MakeDirs(params.output_dir);

  // Speech first for every case: espeak-ng synthesizes in a forked child, and children are best forked before
  // this process holds GL contexts.
  RegressResult result;
  result.update = params.update;
  std::vector<pipeline::RenderJob> jobs;
  std::vector<std::optional<pipeline::PreparedInputs>> prepared(selected.size());
  // One scene, library and predictor for every case, and each clip calibrated once.
  const auto resources = std::make_shared<pipeline::RenderResources>();
  for (size_t i = 0; i < selected.size(); ++i) {
    const SuiteCase& c = *selected[i];
    jobs.push_back(CaseJob(suite, c, params));
    jobs.back().resources = resources;
    CaseResult cr;
    cr.id = c.id;
    const auto t0 = Clock::now();
    try {
      prepared[i] = pipeline::PrepareSpeechAndPrediction(jobs.back());
      OverrideIntensities(c, *prepared[i]);
    } catch (const Error& e) {
      cr.error = e.what();
    }
    cr.wall_seconds = Seconds(t0);
    result.cases.push_back(std::move(cr));
  }
  Log(params.log, "regress %s: %zu cases%s%s\n", suite.manifest_path.c_str(), selected.size(),
      params.mapping.empty() ? "" : (", mapping " + params.mapping).c_str(), params.update ? ", updating goldens" : "");

  for (size_t i = 0; i < selected.size(); ++i) {
    const SuiteCase& c = *selected[i];
    CaseResult& cr = result.cases[i];
    const auto t0 = Clock::now();
    if (prepared[i]) {
      try {
        RunCase(suite, c, params, jobs[i], *prepared[i], cr);
      } catch (const Error& e) {
        cr.error = e.what();
      }
    }
    cr.wall_seconds += Seconds(t0);
    result.gestures += cr.gestures;
    result.findings += static_cast<int>(cr.findings.size());
    std::string verdict;
    if (!cr.error.empty()) verdict = "ERROR";
    else if (params.update) verdict = "golden updated";
    else verdict = cr.findings.empty() ? "ok" : Printf("FAIL (%zu findings)", cr.findings.size());
    Log(params.log, "[%zu/%zu] %-20s %-9s %2d gestures, %2d frames compared, %5.1f s: %s\n", i + 1, selected.size(),
        c.id.c_str(), std::string(EmotionName(c.emotion)).c_str(), cr.gestures, cr.frames_compared, cr.wall_seconds,
        verdict.c_str());
    if (!cr.error.empty()) Log(params.log, "    error: %s\n", cr.error.c_str());
    for (const std::string& f : cr.findings) Log(params.log, "    FAIL %s: %s\n", c.id.c_str(), f.c_str());
  }
  result.wall_seconds = Seconds(start);
  Log(params.log, "%s\n", pipeline::DescribeResourcesStats(resources->stats()).c_str());
  int failed_cases = 0;
  for (const CaseResult& c : result.cases) failed_cases += c.pass() ? 0 : 1;
  Log(params.log, "regress: %zu cases, %d gestures, %d findings in %d cases, %.1f s: %s\n", result.cases.size(),
      result.gestures, result.findings, failed_cases, result.wall_seconds, result.pass() ? "PASS" : "FAIL");
  WriteFileAtomic((fs::path(params.output_dir) / "regress.json").string(), ToJson(result, params).dump(2) + "\n");
  return result;
}

}  // namespace gesture::regress
