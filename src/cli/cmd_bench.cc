// gesture bench: the project's performance figures in one run (src/bench/bench.h): the predictor engine against
// the machine's sgemm peak and libtorch, the Table I grid, and start-up. Not part of the test suite.
#include <unistd.h>

#include <iostream>
#include <sstream>

#include "bench/bench.h"
#include "cli/command.h"
#include "cli/number_option.h"
#include "cli/usage_error.h"
#include "core/error.h"
#ifdef GESTURE_HAVE_SIM
#include "pipeline/bench_pipeline.h"
#endif

namespace {

struct BenchOptions {
  std::string only;
  std::string json;
  int repeats = 11;
  bool no_torch = false;
  std::string text = "The ball was huge!";
  std::string emotion = "joy";
  std::string model;
};

std::string SelfExecutable() {
  char buffer[4096];
  const ssize_t n = readlink("/proc/self/exe", buffer, sizeof(buffer) - 1);
  return n > 0 ? std::string(buffer, static_cast<size_t>(n)) : std::string();
}

std::vector<std::string> SplitComma(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

#ifdef GESTURE_HAVE_SIM
// The main job's speed: pipeline::BenchPipeline renders the same ~10 s utterance in each
// quality; wall / audio and the stage shares per quality. GL modules are not visible to gesture_bench (GL-free),
// so the section is registered here.
void RegisterPipelineSection() {
  gesture::bench::RegisterSection(
      {"pipeline",
       "pipeline: `gesture render` of a fixed ~10 s utterance (joy, default model) at 640x480, 30 fps, once per "
       "quality (draft, review, final) on the same speech and predictions. wall/audio = the job's wall seconds "
       "(speech + predict + that quality's render) / the audio's length: below 1 is faster than real time. Stage "
       "seconds add up to wall (docs/rendering.md, \"Stage times\"); encode is ffmpeg's own CPU time, in parallel.",
       [](const gesture::bench::BenchParams& params, std::ostream& out) {
         gesture::pipeline::PipelineBenchParams p;
         p.model = params.model;
         const auto result = gesture::pipeline::BenchPipeline(p);
         nlohmann::json runs = nlohmann::json::array();
         out << "| quality | audio s | wall s | wall/audio | frames | stages (s) |\n|---|---|---|---|---|---|\n";
         for (const auto& run : result.runs) {
           const auto& st = run.stats;
           std::string stages;
           for (const auto& [name, seconds] : gesture::pipeline::StageList(st.stages))
             stages += (stages.empty() ? "" : ", ") + name + " " + gesture::bench::Fixed(seconds, 2);
           out << "| " << st.quality << " | " << gesture::bench::Fixed(st.audio_seconds, 2) << " | "
               << gesture::bench::Fixed(st.wall_seconds, 2) << " | "
               << gesture::bench::Fixed(st.audio_seconds > 0 ? st.wall_seconds / st.audio_seconds : 0.0, 3) << " | "
               << st.frames << " | " << stages << " |\n";
           runs.push_back(nlohmann::json(gesture::pipeline::RenderStatsToJson(st)));  // keys sorted, as the bench JSON
         }
         return nlohmann::json{{"text", p.text}, {"runs", runs}};
       }});
}
#endif

void RunBench(const BenchOptions& o) {
  gesture::bench::BenchParams params;
  params.repeats = o.repeats;
  params.torch = !o.no_torch;
  params.text = o.text;
  params.emotion = o.emotion;
  params.model = o.model;
  params.gesture_binary = SelfExecutable();
  const nlohmann::json j = gesture::bench::RunBench(params, SplitComma(o.only), std::cout);
  if (!o.json.empty()) {
    gesture::bench::WriteBenchJson(j, o.json);
    std::cout << "\nwrote " << o.json << "\n";
  }
}

void AddBenchOptions(CLI::App& command, BenchOptions& o) {
  command.description(
      "Performance figures in one run: the predictor engine (5/20/40 words x 1/2 threads, Table I grid) against "
      "the machine's sgemm peak and libtorch, and start-up. Takes about a minute; run it on an idle machine");
  gesture::bench::RegisterBuiltinSections();
#ifdef GESTURE_HAVE_SIM
  RegisterPipelineSection();
#endif
  std::string names;
  for (const auto& s : gesture::bench::Sections()) names += (names.empty() ? "" : ",") + s.name;
  command.add_option("--only", o.only, "comma-separated sections to run (default all: " + names + ")");
  command.add_option("--json", o.json, "also write every figure as JSON to this file (atomic)");
  gesture::cli::AddNumber(command, "--repeats", o.repeats, "timed calls per predictor figure (median)", {1, 1000});
  command.add_flag("--no-torch", o.no_torch, "skip the libtorch timing in torch builds");
  command.add_option("--text", o.text, "the short sentence of the start-up figures");
  gesture::cli::RequireEmotion(command.add_option("--emotion", o.emotion, "its emotion"));
  command.add_option("--model", o.model, "model of the start-up figures (default: gesture predict's default)");
  std::string footer = "\nFigures (every timing is wall clock; note the load average printed in the header):\n";
  for (const auto& s : gesture::bench::Sections()) footer += "\n" + s.help + "\n";
  command.footer(footer);
}

const gesture::cli::Registrar kRegistrar("bench",
                                         "performance figures in one run: the predictor engine against sgemm peak "
                                         "and libtorch, start-up",
                                         &AddBenchOptions, &RunBench);

}  // namespace
