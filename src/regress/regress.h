// Module regress: the regression suite: its manifest, runs against golden timings and frames, goldens update.
// The regression run: every case of a suite rendered through the pipeline (pipeline::PrepareSpeechAndPrediction
// then RenderPrepared), its timing.json compared with the golden (golden::CompareTimings, the suite's
// tolerance), its stroke frames compared with the golden frames (per-pixel tolerance; a diff PNG per failing
// frame in the run's output folder), and, with update, the goldens rewritten. Layout and formats:
// docs/regression.md.
//
//   gesture::regress::RegressResult r = gesture::regress::RunRegression({.suite_dir = "renders/regression",
//                                                                       .output_dir = "/tmp/regress"});
//   r.pass();  // no case moved, appeared, vanished, changed clip, failed its band or its frames
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "pipeline/render_job.h"
#include "regress/suite.h"

namespace gesture::regress {

struct RegressParams {
  std::string suite_dir;           // holds suite.json and the goldens
  std::string mapping;             // animation library index for every case; "" the shipped library
  std::string output_dir;          // the run: <output_dir>/<case id>/ (render folder, diff/ PNGs), regress.json
  bool update = false;             // rewrite the goldens from this run (and report what changed)
  std::vector<std::string> cases;  // only these case ids; empty: all
  std::FILE* log = stdout;         // progress and findings, one line each; nullptr: quiet
};

struct CaseResult {
  std::string id;
  std::string clips_csv;  // the clips its gestures played, in order, comma-separated
  int gestures = 0;
  int frames_compared = 0;
  std::vector<std::string> findings;  // one line each, naming word, clip and how far it moved
  std::string error;                  // the render failed (message of the error)
  bool golden_written = false;        // update wrote this case's goldens
  double wall_seconds = 0.0;
  bool pass() const { return findings.empty() && error.empty(); }
};

struct RegressResult {
  std::vector<CaseResult> cases;
  int gestures = 0;
  int findings = 0;
  double wall_seconds = 0.0;
  bool update = false;
  // With update a run passes when every case rendered; otherwise also no findings.
  bool pass() const;
};

// Throws Error "regress.manifest" for a bad suite, "regress.case" for an unknown case id in params.cases, and
// "io.write" when the output folder cannot be made. A case that fails to render is recorded (error) and the
// others go on. Writes <output_dir>/regress.json.
RegressResult RunRegression(const RegressParams& params);

// The render job of a case: the suite's render settings, the case's speech, emotion, model and beats, the run's
// mapping, its folder <output_dir>/<case id>. With video, without progress lines.
pipeline::RenderJob CaseJob(const Suite& suite, const SuiteCase& c, const RegressParams& params);

// File name of a gesture's golden stroke frame: "w<word index, 3 digits>_<word, a-z0-9 only>.png".
std::string StrokeFrameName(int word_index, const std::string& word);

}  // namespace gesture::regress
