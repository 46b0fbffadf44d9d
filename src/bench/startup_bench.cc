#include "bench/startup_bench.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iomanip>

#include "core/emotion.h"
#include "core/error.h"
#include "predictor/model_io.h"
#include "predictor/predictor.h"
#include "text/word_vectors.h"

extern char** environ;

namespace gesture::bench {
namespace {

double MsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

StartupTiming TimeStartup(const std::string& spec_in, const std::string& text, const std::string& emotion_name) {
  const Emotion emotion = ParseEmotion(emotion_name);
  StartupTiming t;
  const auto start = std::chrono::steady_clock::now();
  const std::string spec = spec_in.empty() ? predictor::DefaultModelSpec() : spec_in;
  t.model = spec;
  std::unique_ptr<predictor::Predictor> p;
  if (spec == "baseline" || spec == "lexical") {
    p = predictor::LoadPredictor(spec);
    t.model_load_ms = MsSince(start);
  } else {
    predictor::LoadedModel loaded = predictor::LoadModelDirectory(spec);
    t.model_load_ms = MsSince(start);
    const auto vectors_start = std::chrono::steady_clock::now();
    t.word_vectors_path = predictor::ResolveModelPath(spec, loaded.config.word_embeddings.path);
    if (!std::filesystem::exists(t.word_vectors_path))
      throw Error("embeddings.missing", "word vector file does not exist", {.file = t.word_vectors_path});
    auto vectors = std::make_shared<const text::WordVectors>(
        text::LoadWordVectors(t.word_vectors_path, text::ParseWordVectorFormat(loaded.config.word_embeddings.format)));
    t.word_vectors_ms = MsSince(vectors_start);
    const auto encoder_start = std::chrono::steady_clock::now();
    predictor::PerceiverPredictorOptions options;
    options.word_vectors = std::move(vectors);
    p = predictor::MakePerceiverPredictor(std::move(loaded), std::move(options));
    t.encoder_ms = MsSince(encoder_start);
  }
  const auto predict_start = std::chrono::steady_clock::now();
  const auto predictions = p->Predict(text, emotion);
  t.first_predict_ms = MsSince(predict_start);
  t.total_ms = MsSince(start);
  if (predictions.empty()) throw Error("bench.params", "the start-up sentence has no words", {.field = "text"});
  return t;
}

ProcessTiming TimeProcess(const std::string& binary, const std::vector<std::string>& argv, int repeats) {
  ProcessTiming out;
  out.argv = argv;
  std::vector<std::string> all = {binary};
  all.insert(all.end(), argv.begin(), argv.end());
  std::vector<char*> args;
  for (auto& a : all) args.push_back(a.data());
  args.push_back(nullptr);
  for (int r = 0; r < repeats; ++r) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
    pid_t pid = 0;
    const auto start = std::chrono::steady_clock::now();
    const int rc = posix_spawn(&pid, binary.c_str(), &actions, nullptr, args.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) throw Error("bench.process", "cannot start " + binary, {.file = binary});
    int status = 0;
    waitpid(pid, &status, 0);
    out.samples_ms.push_back(MsSince(start));
    out.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  }
  out.median_ms = Median(out.samples_ms);
  return out;
}

namespace {

nlohmann::json ProcessJson(const ProcessTiming& p) {
  return {{"argv", p.argv}, {"median_ms", p.median_ms}, {"samples_ms", p.samples_ms}, {"exit_status", p.exit_status}};
}

void PrintProcess(std::ostream& out, const std::string& label, const ProcessTiming& p) {
  out << "  " << std::left << std::setw(44) << label << std::right << std::setw(9) << Fixed(p.median_ms, 1) << " ms";
  if (p.exit_status != 0) out << "  (exit status " << p.exit_status << ": figure not meaningful)";
  out << "\n";
}

nlohmann::json RunStartupSection(const BenchParams& params, std::ostream& out) {
  nlohmann::json j;
  const StartupTiming t = TimeStartup(params.model, params.text, params.emotion);
  j["text"] = params.text;
  j["emotion"] = params.emotion;
  j["model"] = t.model;
  j["in_process"] = {{"model_load_ms", t.model_load_ms},         {"word_vectors_ms", t.word_vectors_ms},
                     {"word_vectors_path", t.word_vectors_path}, {"encoder_ms", t.encoder_ms},
                     {"first_predict_ms", t.first_predict_ms},   {"total_ms", t.total_ms}};
  out << "Start-up of the predictor for \"" << params.text << "\" (" << params.emotion << "), model " << t.model
      << ", in this process (page cache warm):\n";
  out << "  model load (config + safetensors)          " << std::setw(9) << Fixed(t.model_load_ms, 1) << " ms\n";
  out << "  word vectors                               " << std::setw(9) << Fixed(t.word_vectors_ms, 1) << " ms  "
      << (t.word_vectors_path.empty() ? std::string("(none)") : t.word_vectors_path) << "\n";
  out << "  sentence encoder, emotion vectors, state   " << std::setw(9) << Fixed(t.encoder_ms, 1) << " ms\n";
  out << "  first Predict                              " << std::setw(9) << Fixed(t.first_predict_ms, 1) << " ms\n";
  out << "  total                                      " << std::setw(9) << Fixed(t.total_ms, 1) << " ms\n";
  if (!params.gesture_binary.empty()) {
    out << "Child processes of " << params.gesture_binary << ", wall from spawn to exit, median of "
        << params.process_repeats << ":\n";
    std::vector<std::string> predict = {"predict", "--text", params.text, "--emotion", params.emotion};
    if (!params.model.empty()) {
      predict.push_back("--model");
      predict.push_back(params.model);
    }
    const ProcessTiming floor = TimeProcess(params.gesture_binary, {"--help"}, params.process_repeats);
    const ProcessTiming p = TimeProcess(params.gesture_binary, predict, params.process_repeats);
    PrintProcess(out, "gesture --help (the executable's floor)", floor);
    PrintProcess(out, "gesture predict --text ...", p);
    j["process"] = {{"help", ProcessJson(floor)}, {"predict", ProcessJson(p)}};
    // gesture render exists only in GL builds: --help exits 0 there
    const ProcessTiming has_render = TimeProcess(params.gesture_binary, {"render", "--help"}, 1);
    if (has_render.exit_status == 0) {
      std::string dir = (std::filesystem::temp_directory_path() / "gesture-bench-XXXXXX").string();
      if (mkdtemp(dir.data()) == nullptr) throw Error("io.write", "cannot create a temporary folder", {.file = dir});
      const ProcessTiming r = TimeProcess(
          params.gesture_binary,
          {"render", "--no-video", "--text", params.text, "--emotion", params.emotion, "-o", dir + "/render"},
          std::min(3, params.process_repeats));
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
      PrintProcess(out, "gesture render --no-video (whole job)", r);
      j["process"]["render_no_video"] = ProcessJson(r);
      out << "  (render loads the predictor as above; the rest of its wall is speech, simulation and measurement)\n";
    } else {
      out << "  gesture render: not in this build (GL off)\n";
    }
  }
  return j;
}

}  // namespace

Section StartupSection() {
  return {
      "startup",
      "startup: what `gesture predict` spends before and on its first prediction of --text (default \"The ball was\n"
      "huge!\"), with the default model unless --model.\n"
      "  model load           LoadModelDirectory: config.json, model.safetensors, the immutable PerceiverModel.\n"
      "  word vectors         LoadWordVectors of the model's configured file (GWVC: memory-mapped; only the\n"
      "                       word table is read, vectors are paged in on use). Page cache warm.\n"
      "  sentence encoder...  the rest of the predictor's construction (emotion vectors, sentence encoder).\n"
      "  first Predict        one Predict call on the sentence.\n"
      "  child processes      wall time from spawn to exit of this executable: `--help` (dynamic loading and\n"
      "                       static initialisation only), `predict --text ...`, and in GL builds the whole\n"
      "                       `render --no-video` job (which includes speech, simulation and measurement).",
      RunStartupSection};
}

}  // namespace gesture::bench
