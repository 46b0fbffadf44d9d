// gesture speak: synthesize an utterance (or import timings) and write speech.wav + words.json.
#include <cstdio>
#include <filesystem>
#include <string>

#include "cli/command.h"
#include "cli/number_option.h"
#include "cli/output_folder.h"
#include "cli/usage_error.h"
#include "core/error.h"
#include "speech/espeak_synthesizer.h"
#include "speech/timings.h"
#include "speech/timings_json.h"
#include "speech/wav.h"
#include "text/markup.h"

namespace {

struct SpeakOptions {
  std::string text;
  std::string output_dir;
  std::string timings_file;
  gesture::speech::SpeechParams params;
};

// Pads to `width` code points (printf pads bytes, which misaligns accented words).
std::string PadRight(const std::string& s, size_t width) {
  size_t points = 0;
  for (char c : s) points += (static_cast<unsigned char>(c) & 0xC0) == 0x80 ? 0 : 1;
  return points >= width ? s : s + std::string(width - points, ' ');
}

void PrintTable(const std::vector<gesture::WordTiming>& words, double duration_ms) {
  std::printf("%5s  %s %10s %10s\n", "#", PadRight("word", 20).c_str(), "start_ms", "end_ms");
  for (size_t i = 0; i < words.size(); ++i) {
    std::printf("%5zu  %s %10.1f %10.1f\n", i, PadRight(words[i].text, 20).c_str(), words[i].start_ms, words[i].end_ms);
  }
  std::printf("%zu words, %.1f ms of audio\n", words.size(), duration_ms);
}

void RunSpeak(const SpeakOptions& options) {
  namespace fs = std::filesystem;
  gesture::cli::EnsureDirectory(options.output_dir);
  const std::string words_path = (fs::path(options.output_dir) / "words.json").string();
  // Gesture marks (docs/markup.md) are not spoken: the plain text is synthesized (or checked against the timings),
  // so words.json holds the same words and timings as for the unmarked text.
  const gesture::text::MarkedText marked = gesture::text::ParseMarkup(options.text, {.source = "--text"});
  if (!marked.overrides.empty()) {
    std::printf("%zu gesture marks removed before synthesis (gesture predict/render apply them)\n",
                marked.overrides.size());
  }
  if (!options.timings_file.empty()) {
    const auto imported = gesture::speech::ReadTimingsFile(options.timings_file);
    const auto timed = gesture::speech::ResolveTimings(imported, marked.text);
    gesture::speech::WriteTimingsJson(words_path, {.text = timed.text,
                                                   .words = timed.words,
                                                   .duration_ms = timed.duration_ms,
                                                   .source = "imported from " + options.timings_file});
    PrintTable(timed.words, timed.duration_ms);
    std::printf("wrote %s\n", words_path.c_str());
    return;
  }
  if (options.text.empty()) {
    throw gesture::Error("cli.speak", "give --text \"...\" to synthesize, or --timings FILE to convert timings");
  }
  const gesture::speech::EspeakSynthesizer synth(options.params);
  const gesture::speech::Utterance u = synth.Synthesize(marked.text);
  const std::string wav_path = (fs::path(options.output_dir) / "speech.wav").string();
  gesture::speech::WriteWav(wav_path, u.samples, u.sample_rate);
  gesture::speech::WriteTimingsJson(
      words_path, {.text = u.text, .words = u.words, .duration_ms = u.duration_ms(), .source = synth.Describe()});
  PrintTable(u.words, u.duration_ms());
  std::printf("wrote %s (%d Hz mono PCM16) and %s\n", wav_path.c_str(), u.sample_rate, words_path.c_str());
}

void AddSpeakOptions(CLI::App& command, SpeakOptions& o) {
  command.description(
      "Synthesize speech with espeak-ng and write DIR/speech.wav and DIR/words.json (word timings, "
      "docs/timings-format.md); or, with --timings, convert a TextGrid/JSON timings file to "
      "DIR/words.json.");
  command.add_option("--text", o.text,
                     "UTF-8 text to speak; with --timings, the text the timings must match (optional)");
  // --out is an alias of --output (docs/speech.md), so that scripts that spell it so keep working.
  command.add_option("-o,--output,--out", o.output_dir, "output folder (created if missing); --out is an alias")
      ->required();
  command.add_option("--voice", o.params.voice, "espeak-ng voice, e.g. en-us, en, en-gb (espeak-ng --voices)")
      ->capture_default_str();
  gesture::cli::AddNumber(command, "--rate", o.params.rate_wpm, "speaking rate in words per minute", {80, 450});
  gesture::cli::AddNumber(command, "--pitch", o.params.pitch, "base pitch", {0, 100});
  gesture::cli::AddNumber(command, "--pitch-range", o.params.pitch_range, "intonation range (0 = monotone)", {0, 100});
  gesture::cli::AddNumber(command, "--word-gap", o.params.word_gap_ms, "extra pause between words in ms", {0, 1000});
  gesture::cli::RequireExistingFile(
      command.add_option("--timings", o.timings_file,
                         "import word timings instead of synthesizing: a Praat TextGrid (word tier) or JSON timings "
                         "file, detected by content"));
}

const gesture::cli::Registrar kRegistrar(
    "speak", "synthesize speech.wav and words.json for a text, or convert imported timings to words.json",
    &AddSpeakOptions, &RunSpeak);

}  // namespace
