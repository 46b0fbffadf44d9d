// gesture-espeak-child: the espeak-ng helper program EspeakSynthesizer starts for each synthesis.
//
//   gesture-espeak-child VOICE RATE_WPM PITCH PITCH_RANGE VOLUME WORD_GAP_MS < text > stream
//
// Reads the UTF-8 text to speak from standard input, synthesizes it once with a freshly initialized espeak-ng
// and writes the stream of espeak_stream.h to standard output. A program of its own rather than a forked copy of
// the caller: espeak-ng cannot be re-initialized (espeak_synthesizer.h), and a forked child of a threaded caller
// (the studio server, the Python module) may only call async-signal-safe functions, which espeak-ng does not.
// The caller has validated the parameters and the text; the checks here only keep a hand-run helper honest.
#include <espeak-ng/speak_lib.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "core/fd_io.h"
#include "speech/espeak_stream.h"
#include "speech/stress_alignment.h"

namespace {

namespace stream = gesture::speech::espeak_stream;
using stream::Status;

constexpr int kOut = STDOUT_FILENO;

struct WordEvent {
  int32_t text_position;
  int32_t length;
  int64_t sample;
};
struct PhonemeEvent {
  int32_t word_event;
  int32_t text_position;
  int64_t sample;
  char name[stream::kPhonemeNameBytes];
};
struct Collector {
  std::vector<int16_t> samples;
  std::vector<WordEvent> words;
  std::vector<PhonemeEvent> phonemes;
};

int OnSynth(short* wav, int count, espeak_EVENT* events) {
  Collector* collector = nullptr;
  for (espeak_EVENT* e = events; e->type != espeakEVENT_LIST_TERMINATED; ++e) {
    collector = static_cast<Collector*>(e->user_data);
    if (collector != nullptr && e->type == espeakEVENT_WORD) {
      collector->words.push_back({.text_position = e->text_position, .length = e->length, .sample = e->sample});
    }
    if (collector != nullptr && e->type == espeakEVENT_PHONEME) {
      PhonemeEvent p{.word_event = static_cast<int32_t>(collector->words.size()) - 1,
                     .text_position = e->text_position,
                     .sample = e->sample,
                     .name = {}};
      std::memcpy(p.name, e->id.string, strnlen(e->id.string, stream::kPhonemeNameBytes));
      collector->phonemes.push_back(p);
    }
  }
  if (collector == nullptr) collector = static_cast<Collector*>(events->user_data);
  if (collector != nullptr && wav != nullptr && count > 0)
    collector->samples.insert(collector->samples.end(), wav, wav + count);
  return 0;  // continue
}

// A reader that stopped reading gets no partial stream: the helper ends with status 90.
void WriteAll(const void* data, size_t size) {
  if (gesture::WriteAllToFd(kOut, data, size) != 0) ::_exit(90);
}

template <typename T>
void WriteValue(const T& value) {
  WriteAll(&value, sizeof(value));
}

// Ends the helper with a failure record; _exit: espeak-ng's own allocations are not freed (nor leak-checked).
[[noreturn]] void Fail(Status status, const std::string& message) {
  WriteValue(stream::kMagic);
  WriteValue(stream::kVersion);
  WriteValue(static_cast<int32_t>(status));
  WriteValue(static_cast<uint32_t>(message.size()));
  WriteAll(message.data(), message.size());
  ::_exit(1);
}

int ParseInt(const char* field, const char* text) {
  char* end = nullptr;
  errno = 0;
  const long value = std::strtol(text, &end, 10);
  if (errno != 0 || end == text || *end != '\0' || value < -1000000 || value > 1000000) {
    Fail(Status::kBadArguments,
         std::string("gesture-espeak-child: ") + field + ": expected an integer, got '" + text + "'");
  }
  return static_cast<int>(value);
}

std::string ReadStandardInput() {
  std::string text;
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(STDIN_FILENO, buffer, sizeof(buffer));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0)
      Fail(Status::kBadArguments, std::string("gesture-espeak-child: reading the text: ") + std::strerror(errno));
    if (n == 0) return text;
    text.append(buffer, static_cast<size_t>(n));
  }
}

std::string EnglishVoices() {
  std::string known;
  const espeak_VOICE** voices = espeak_ListVoices(nullptr);
  int listed = 0;
  for (int i = 0; voices != nullptr && voices[i] != nullptr && listed < 12; ++i) {
    const char* lang = voices[i]->languages != nullptr ? voices[i]->languages + 1 : nullptr;  // skip priority byte
    if (lang == nullptr || std::strncmp(lang, "en", 2) != 0) continue;
    known += (known.empty() ? "" : ", ") + std::string(lang);
    ++listed;
  }
  return known;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 1 + stream::kArgumentCount) {
    std::fprintf(stderr,
                 "usage: gesture-espeak-child VOICE RATE_WPM PITCH PITCH_RANGE VOLUME WORD_GAP_MS < text > stream\n"
                 "The espeak-ng helper of the gesture program (docs/speech.md); not meant to be run by hand.\n");
    return 2;
  }
  const char* voice = argv[1];
  const int rate_wpm = ParseInt("rate_wpm", argv[2]);
  const int pitch = ParseInt("pitch", argv[3]);
  const int pitch_range = ParseInt("pitch_range", argv[4]);
  const int volume = ParseInt("volume", argv[5]);
  const int word_gap_ms = ParseInt("word_gap_ms", argv[6]);
  const std::string text = ReadStandardInput();

  // Phoneme events (IPA names) leave samples and word events as they are (docs/speech.md, "Stressed syllables").
  const int rate =
      espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 0, nullptr,
                        espeakINITIALIZE_PHONEME_EVENTS | espeakINITIALIZE_PHONEME_IPA | espeakINITIALIZE_DONT_EXIT);
  if (rate <= 0) {
    Fail(Status::kInitFailed, "espeak-ng could not be initialized (is the espeak-ng-data package installed?)");
  }
  if (espeak_SetVoiceByName(voice) != EE_OK) {
    Fail(Status::kUnknownVoice, "unknown espeak-ng voice '" + std::string(voice) +
                                    "' (English voices: " + EnglishVoices() + "; `espeak-ng --voices` lists all)");
  }
  espeak_SetParameter(espeakRATE, rate_wpm, 0);
  espeak_SetParameter(espeakPITCH, pitch, 0);
  espeak_SetParameter(espeakRANGE, pitch_range, 0);
  espeak_SetParameter(espeakVOLUME, volume, 0);
  espeak_SetParameter(espeakWORDGAP, (word_gap_ms + 5) / 10, 0);
  espeak_SetSynthCallback(&OnSynth);
  // The phoneme string with stress marks, written by the synthesis itself for each clause it speaks (not
  // espeak_TextToPhonemes: called before espeak_Synth it changes the word events, called after it translates
  // again from a later state).
  char* trace_buffer = nullptr;
  size_t trace_size = 0;
  FILE* trace = ::open_memstream(&trace_buffer, &trace_size);
  if (trace == nullptr) Fail(Status::kSynthFailed, std::string("open_memstream failed: ") + std::strerror(errno));
  espeak_SetPhonemeTrace(espeakPHONEMES_IPA | (static_cast<unsigned char>(gesture::speech::kPhonemeSeparator) << 8),
                         trace);
  Collector collector;
  const espeak_ERROR err = espeak_Synth(text.c_str(), text.size() + 1, 0, POS_CHARACTER, 0,
                                        espeakCHARS_UTF8 | espeakENDPAUSE, nullptr, &collector);
  if (err != EE_OK || espeak_Synchronize() != EE_OK) {
    Fail(Status::kSynthFailed, "espeak_Synth failed with code " + std::to_string(err));
  }
  std::fclose(trace);
  WriteValue(stream::kMagic);
  WriteValue(stream::kVersion);
  WriteValue(static_cast<int32_t>(Status::kOk));
  WriteValue(static_cast<int32_t>(rate));
  WriteValue(static_cast<uint32_t>(collector.words.size()));
  for (const WordEvent& e : collector.words) {
    WriteValue(e.text_position);
    WriteValue(e.length);
    WriteValue(e.sample);
  }
  WriteValue(static_cast<uint32_t>(collector.phonemes.size()));
  for (const PhonemeEvent& p : collector.phonemes) {
    WriteValue(p.word_event);
    WriteValue(p.text_position);
    WriteValue(p.sample);
    WriteAll(p.name, sizeof(p.name));
  }
  WriteValue(static_cast<uint64_t>(trace_size));
  WriteAll(trace_buffer, trace_size);
  WriteValue(static_cast<uint64_t>(collector.samples.size()));
  WriteAll(collector.samples.data(), collector.samples.size() * sizeof(int16_t));
  ::_exit(0);  // espeak-ng's allocations are the process's to drop
}
