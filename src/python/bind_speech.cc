// gesture.speak, Speech and Word: what `gesture speak` makes (espeak-ng audio and word timings, or imported
// timings), as objects with the audio as a numpy array.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <filesystem>

#include "python/python_util.h"
#include "speech/espeak_synthesizer.h"
#include "speech/timings.h"
#include "speech/timings_json.h"
#include "speech/wav.h"
#include "text/markup.h"

namespace gesture::python {
namespace {

struct Speech {
  std::string text;
  std::vector<WordTiming> words;
  std::vector<int16_t> samples;  // mono
  int sample_rate = 0;
  double duration_ms = 0.0;
  std::string source;  // words.json's "source"
  bool has_audio = true;
};

struct SpeakArgs {
  std::string text;
  speech::SpeechParams params;
  std::string timings;
  std::string audio;
};

Speech Speak(const SpeakArgs& args) {
  // Gesture marks are not spoken (as in gesture speak): words.json holds the words of the plain text.
  const text::MarkedText marked = text::ParseMarkup(args.text, {.source = "text"});
  Speech out;
  if (!args.timings.empty()) {
    const speech::TimedText timed = speech::ResolveTimings(speech::ReadTimingsFile(args.timings), marked.text);
    out.text = timed.text;
    out.words = timed.words;
    out.duration_ms = timed.duration_ms;
    out.source = "imported from " + args.timings;
    out.has_audio = !args.audio.empty();
    if (out.has_audio) {
      const speech::WavAudio wav = speech::ReadWav(args.audio);
      if (wav.info.channels != 1)
        throw Error("python.params", "the recording must be mono, got " + std::to_string(wav.info.channels) +
                                         " channels", {.file = args.audio, .field = "audio"});
      out.samples = wav.samples;
      out.sample_rate = wav.info.sample_rate;
    }
    return out;
  }
  if (!args.audio.empty()) ThrowParams("audio", "a recording needs the word timings of that recording");
  const speech::EspeakSynthesizer synth(args.params);
  speech::Utterance u = synth.Synthesize(marked.text);
  out.duration_ms = u.duration_ms();  // of the samples, before they move
  out.text = u.text;
  out.words = std::move(u.words);
  out.samples = std::move(u.samples);
  out.sample_rate = u.sample_rate;
  out.source = synth.Describe();
  return out;
}

py::array_t<int16_t> AudioArray(const py::object& self) {
  const Speech& s = self.cast<const Speech&>();
  // A read-only view of the object's samples, which it keeps alive.
  py::array_t<int16_t> view({static_cast<py::ssize_t>(s.samples.size())}, {sizeof(int16_t)}, s.samples.data(), self);
  view.attr("setflags")(py::arg("write") = false);
  return view;
}

}  // namespace

void BindSpeech(py::module_& module) {
  py::class_<WordTiming>(module, "Word", "One word of an utterance and when it is said.")
      .def_readonly("text", &WordTiming::text, "The word as written in the text (\"Don't\", \"42\").")
      .def_readonly("start_ms", &WordTiming::start_ms, "Its onset in the audio, in ms.")
      .def_readonly("end_ms", &WordTiming::end_ms, "Its end in the audio, in ms.")
      .def_readonly("char_begin", &WordTiming::char_begin, "Byte offset of the word in the UTF-8 text.")
      .def_readonly("char_end", &WordTiming::char_end, "Byte offset just past the word.")
      .def("to_dict",
           [](const WordTiming& w) {
             py::dict out;
             out["text"] = w.text;
             out["start_ms"] = w.start_ms;
             out["end_ms"] = w.end_ms;
             out["char_begin"] = w.char_begin;
             out["char_end"] = w.char_end;
             return out;
           },
           "The fields as a dict (a row for pandas.DataFrame).")
      .def("__repr__", [](const WordTiming& w) {
        return "Word(" + py::repr(py::str(w.text)).cast<std::string>() + ", start_ms=" +
               py::repr(py::float_(w.start_ms)).cast<std::string>() +
               ", end_ms=" + py::repr(py::float_(w.end_ms)).cast<std::string>() + ")";
      });

  py::class_<Speech>(module, "Speech", "Speech with word timings: what `gesture speak` writes.")
      .def_readonly("text", &Speech::text, "The text that was spoken (gesture marks removed).")
      .def_readonly("words", &Speech::words, "One Word per word of the text, in order.")
      .def_property_readonly("audio", &AudioArray,
                             "The audio as a read-only 1-D numpy int16 array (mono PCM16); empty for imported\n"
                             "timings without a recording.")
      .def_readonly("sample_rate", &Speech::sample_rate, "Samples per second (espeak-ng: 22050); 0 without audio.")
      .def_readonly("duration_ms", &Speech::duration_ms, "The audio's (or the imported timings') length in ms.")
      .def_readonly("source", &Speech::source, "What made it (\"espeak-ng ... voice=en-us ...\"), as words.json says.")
      .def(
          "save",
          [](const Speech& s, const py::object& folder) {
            const std::string dir = PathArgument(folder);
            RunWithoutGil([&] {
              std::error_code ec;
              std::filesystem::create_directories(dir, ec);
              if (ec) throw Error("io.write", "cannot create output folder: " + ec.message(), {.file = dir});
              if (s.has_audio) speech::WriteWav(dir + "/speech.wav", s.samples, s.sample_rate);
              speech::WriteTimingsJson(dir + "/words.json", {.text = s.text,
                                                             .words = s.words,
                                                             .duration_ms = s.duration_ms,
                                                             .source = s.source});
              return 0;
            });
          },
          py::arg("folder"),
          "Writes FOLDER/speech.wav (when there is audio) and FOLDER/words.json, as `gesture speak -o FOLDER`.")
      .def("__repr__", [](const Speech& s) {
        return "<gesture.Speech " + std::to_string(s.words.size()) + " words, " +
               py::repr(py::float_(s.duration_ms)).cast<std::string>() + " ms>";
      });

  module.def(
      "speak",
      [](const std::string& text, const std::string& voice, int rate_wpm, int pitch, int pitch_range, int volume,
         int word_gap_ms, const std::optional<py::object>& timings, const std::optional<py::object>& audio) {
        const SpeakArgs args{.text = text,
                             .params = {.voice = voice,
                                        .rate_wpm = rate_wpm,
                                        .pitch = pitch,
                                        .pitch_range = pitch_range,
                                        .volume = volume,
                                        .word_gap_ms = word_gap_ms},
                             .timings = PathArgument(timings),
                             .audio = PathArgument(audio)};
        if (args.timings.empty() && text.empty()) ThrowParams("text", "give a text to speak, or word timings");
        return RunWithoutGil([&] { return Speak(args); });
      },
      py::arg("text") = "", py::arg("voice") = "en-us", py::arg("rate_wpm") = 160, py::arg("pitch") = 50,
      py::arg("pitch_range") = 50, py::arg("volume") = 100, py::arg("word_gap_ms") = 0,
      py::arg("timings") = py::none(), py::arg("audio") = py::none(),
      "Synthesizes `text` with espeak-ng: the audio and when each word is said (byte-identical in every run).\n\n"
      "With `timings` (a Praat TextGrid or JSON timings file, docs/timings-format.md) nothing is synthesized:\n"
      "the file's words are matched to `text` (optional) and `audio` (a mono WAV of that recording, optional)\n"
      "is read. Gesture marks in the text are removed. Raises gesture.Error: speech.params (a value out of\n"
      "range, field rate_wpm, ...), speech.voice, speech.text, timings.*, wav.*.");
}

}  // namespace gesture::python
