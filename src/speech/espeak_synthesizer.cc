#include "speech/espeak_synthesizer.h"

#include <espeak-ng/speak_lib.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "core/error.h"
#include "core/fd_io.h"
#include "core/utf8.h"
#include "speech/limits.h"
#include "text/words.h"

namespace gesture::speech {
namespace {

// Child -> parent stream: magic, version, status; on success sample rate, word events, phoneme events, the
// phoneme string, samples; on failure a message. All integers are native-endian (same machine). The parent
// checks magic and version and that nothing follows the samples.
constexpr uint32_t kMagic = 0x4B505347;  // "GSPK"
constexpr uint32_t kStreamVersion = 2;   // 2: phoneme events and the phoneme string
constexpr size_t kPhonemeNameBytes = 8;  // espeak_EVENT::id.string, not NUL-terminated when full
enum class ChildStatus : int32_t { kOk = 0, kInitFailed = 1, kUnknownVoice = 2, kSynthFailed = 3 };

struct Collector {
  std::vector<int16_t> samples;
  std::vector<SynthWordEvent> events;
  std::vector<SynthPhonemeEvent> phonemes;
};

int OnSynth(short* wav, int count, espeak_EVENT* events) {
  Collector* collector = nullptr;
  for (espeak_EVENT* e = events; e->type != espeakEVENT_LIST_TERMINATED; ++e) {
    collector = static_cast<Collector*>(e->user_data);
    if (collector != nullptr && e->type == espeakEVENT_WORD) {
      collector->events.push_back({.text_position = e->text_position, .length = e->length, .sample = e->sample});
    }
    if (collector != nullptr && e->type == espeakEVENT_PHONEME) {
      collector->phonemes.push_back({.word_event = static_cast<int>(collector->events.size()) - 1,
                                     .text_position = e->text_position,
                                     .sample = e->sample,
                                     .name = std::string(e->id.string, strnlen(e->id.string, kPhonemeNameBytes))});
    }
  }
  if (collector == nullptr) collector = static_cast<Collector*>(events->user_data);
  if (collector != nullptr && wav != nullptr && count > 0)
    collector->samples.insert(collector->samples.end(), wav, wav + count);
  return 0;  // continue
}

// In the child: a parent that stopped reading gets no partial stream, the child ends with status 90.
void WriteAll(int fd, const void* data, size_t size) {
  if (WriteAllToFd(fd, data, size) != 0) ::_exit(90);
}

template <typename T>
void WriteValue(int fd, const T& value) {
  WriteAll(fd, &value, sizeof(value));
}

void WriteFailure(int fd, ChildStatus status, const std::string& message) {
  WriteValue(fd, kMagic);
  WriteValue(fd, kStreamVersion);
  WriteValue(fd, static_cast<int32_t>(status));
  WriteValue(fd, static_cast<uint32_t>(message.size()));
  WriteAll(fd, message.data(), message.size());
}

// Runs in the forked child; never returns.
[[noreturn]] void ChildMain(int fd, const std::string& text, const SpeechParams& params) {
  // Phoneme events (IPA names) leave samples and word events as they are (docs/speech.md, "Stressed syllables").
  const int rate =
      espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 0, nullptr,
                        espeakINITIALIZE_PHONEME_EVENTS | espeakINITIALIZE_PHONEME_IPA | espeakINITIALIZE_DONT_EXIT);
  if (rate <= 0) {
    WriteFailure(fd, ChildStatus::kInitFailed,
                 "espeak-ng could not be initialized (is the espeak-ng-data package installed?)");
    ::_exit(1);
  }
  if (espeak_SetVoiceByName(params.voice.c_str()) != EE_OK) {
    std::string known;
    const espeak_VOICE** voices = espeak_ListVoices(nullptr);
    int listed = 0;
    for (int i = 0; voices != nullptr && voices[i] != nullptr && listed < 12; ++i) {
      const char* lang = voices[i]->languages != nullptr ? voices[i]->languages + 1 : nullptr;  // skip priority byte
      if (lang == nullptr || std::strncmp(lang, "en", 2) != 0) continue;
      known += (known.empty() ? "" : ", ") + std::string(lang);
      ++listed;
    }
    WriteFailure(fd, ChildStatus::kUnknownVoice,
                 "unknown espeak-ng voice '" + params.voice + "' (English voices: " + known +
                     "; `espeak-ng --voices` lists all)");
    ::_exit(1);
  }
  espeak_SetParameter(espeakRATE, params.rate_wpm, 0);
  espeak_SetParameter(espeakPITCH, params.pitch, 0);
  espeak_SetParameter(espeakRANGE, params.pitch_range, 0);
  espeak_SetParameter(espeakVOLUME, params.volume, 0);
  espeak_SetParameter(espeakWORDGAP, (params.word_gap_ms + 5) / 10, 0);
  espeak_SetSynthCallback(&OnSynth);
  // The phoneme string with stress marks, written by the synthesis itself for each clause it speaks (not
  // espeak_TextToPhonemes: called before espeak_Synth it changes the word events, called after it translates
  // again from a later state).
  char* trace_buffer = nullptr;
  size_t trace_size = 0;
  FILE* trace = ::open_memstream(&trace_buffer, &trace_size);
  if (trace == nullptr) {
    WriteFailure(fd, ChildStatus::kSynthFailed, std::string("open_memstream failed: ") + std::strerror(errno));
    ::_exit(1);
  }
  espeak_SetPhonemeTrace(espeakPHONEMES_IPA | (static_cast<unsigned char>(kPhonemeSeparator) << 8), trace);
  Collector collector;
  const espeak_ERROR err = espeak_Synth(text.c_str(), text.size() + 1, 0, POS_CHARACTER, 0,
                                        espeakCHARS_UTF8 | espeakENDPAUSE, nullptr, &collector);
  if (err != EE_OK || espeak_Synchronize() != EE_OK) {
    WriteFailure(fd, ChildStatus::kSynthFailed, "espeak_Synth failed with code " + std::to_string(err));
    ::_exit(1);
  }
  std::fclose(trace);
  const std::string phoneme_string(trace_buffer, trace_size);
  WriteValue(fd, kMagic);
  WriteValue(fd, kStreamVersion);
  WriteValue(fd, static_cast<int32_t>(ChildStatus::kOk));
  WriteValue(fd, static_cast<int32_t>(rate));
  WriteValue(fd, static_cast<uint32_t>(collector.events.size()));
  for (const SynthWordEvent& e : collector.events) {
    WriteValue(fd, static_cast<int32_t>(e.text_position));
    WriteValue(fd, static_cast<int32_t>(e.length));
    WriteValue(fd, static_cast<int64_t>(e.sample));
  }
  WriteValue(fd, static_cast<uint32_t>(collector.phonemes.size()));
  for (const SynthPhonemeEvent& p : collector.phonemes) {
    WriteValue(fd, static_cast<int32_t>(p.word_event));
    WriteValue(fd, static_cast<int32_t>(p.text_position));
    WriteValue(fd, static_cast<int64_t>(p.sample));
    char name[kPhonemeNameBytes] = {};
    std::memcpy(name, p.name.data(), std::min(p.name.size(), kPhonemeNameBytes));
    WriteAll(fd, name, sizeof(name));
  }
  WriteValue(fd, static_cast<uint64_t>(phoneme_string.size()));
  WriteAll(fd, phoneme_string.data(), phoneme_string.size());
  WriteValue(fd, static_cast<uint64_t>(collector.samples.size()));
  WriteAll(fd, collector.samples.data(), collector.samples.size() * sizeof(int16_t));
  ::close(fd);
  ::_exit(0);  // no atexit handlers or stdio flushing of the parent's state
}

// Reads the child's whole output; kills it when the deadline passes.
std::string ReadChild(int fd, pid_t child, double timeout_s) {
  std::string data;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  char buffer[1 << 16];
  for (;;) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      ::kill(child, SIGKILL);
      ::waitpid(child, nullptr, 0);
      ::close(fd);
      throw Error("speech.timeout", "espeak-ng synthesis took longer than " + std::to_string(timeout_s) +
                                        " s; the child process was killed");
    }
    pollfd p{.fd = fd, .events = POLLIN, .revents = 0};
    const int ready = ::poll(&p, 1, static_cast<int>(left.count()));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) continue;  // timeout is handled at the top of the loop
    const ssize_t n = ::read(fd, buffer, sizeof(buffer));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    data.append(buffer, static_cast<size_t>(n));
  }
  ::close(fd);
  return data;
}

class StreamReader {
 public:
  explicit StreamReader(const std::string& data) : data_(data) {}
  template <typename T>
  T Read() {
    if (at_ + sizeof(T) > data_.size()) {
      throw Error("speech.synth", "espeak-ng child process ended early (truncated output)");
    }
    T value;
    std::memcpy(&value, data_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return value;
  }
  std::string ReadBytes(size_t n) {
    if (n > data_.size() - at_) throw Error("speech.synth", "espeak-ng child process ended early (truncated output)");
    std::string out = data_.substr(at_, n);
    at_ += n;
    return out;
  }
  bool AtEnd() const { return at_ == data_.size(); }

 private:
  const std::string& data_;
  size_t at_ = 0;
};

void CheckRange(const char* field, int value, int lo, int hi) {
  if (value < lo || value > hi) {
    throw Error("speech.params",
                "must be in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got " + std::to_string(value),
                {.field = field});
  }
}

void CheckUtf8(const std::string& text) {
  if (const long bad = FirstInvalidUtf8Byte(text); bad >= 0) {
    throw Error("speech.text", "text is not UTF-8: " + InvalidUtf8Message(text, static_cast<size_t>(bad)),
                {.field = "text"});
  }
}

}  // namespace

void ValidateSpeechParams(const SpeechParams& params) {
  if (params.voice.empty()) throw Error("speech.params", "voice name is empty", {.field = "voice"});
  CheckRange("rate_wpm", params.rate_wpm, 80, 450);
  CheckRange("pitch", params.pitch, 0, 100);
  CheckRange("pitch_range", params.pitch_range, 0, 100);
  CheckRange("volume", params.volume, 0, 200);
  CheckRange("word_gap_ms", params.word_gap_ms, 0, 1000);
  if (!(params.timeout_s > 0.0)) throw Error("speech.params", "must be > 0", {.field = "timeout_s"});
}

EspeakSynthesizer::EspeakSynthesizer(SpeechParams params) : params_(std::move(params)) {
  ValidateSpeechParams(params_);
}

std::string EspeakSynthesizer::Describe() const {
  return "espeak-ng voice=" + params_.voice + " rate_wpm=" + std::to_string(params_.rate_wpm) +
         " pitch=" + std::to_string(params_.pitch) + " pitch_range=" + std::to_string(params_.pitch_range) +
         " volume=" + std::to_string(params_.volume) + " word_gap_ms=" + std::to_string(params_.word_gap_ms);
}

RawSynthesis EspeakSynthesizer::SynthesizeRaw(const std::string& text) const {
  CheckUtf8(text);
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw Error("speech.synth", std::string("pipe failed: ") + std::strerror(errno));
  const pid_t child = ::fork();
  if (child < 0) {
    const int err = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    throw Error("speech.synth", std::string("fork failed: ") + std::strerror(err));
  }
  if (child == 0) {
    ::close(fds[0]);
    ChildMain(fds[1], text, params_);
  }
  ::close(fds[1]);
  const std::string data = ReadChild(fds[0], child, params_.timeout_s);
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }

  StreamReader in(data);
  if (data.empty()) {
    const std::string how = WIFSIGNALED(status) ? "was killed by signal " + std::to_string(WTERMSIG(status))
                                                : "exited with status " + std::to_string(WEXITSTATUS(status));
    throw Error("speech.synth", "espeak-ng child process " + how + " without output");
  }
  if (in.Read<uint32_t>() != kMagic) throw Error("speech.synth", "espeak-ng child process wrote garbage");
  if (const uint32_t version = in.Read<uint32_t>(); version != kStreamVersion) {
    throw Error("speech.synth", "espeak-ng child process wrote stream version " + std::to_string(version) +
                                    ", expected " + std::to_string(kStreamVersion));
  }
  const auto child_status = static_cast<ChildStatus>(in.Read<int32_t>());
  if (child_status != ChildStatus::kOk) {
    const std::string message = in.ReadBytes(in.Read<uint32_t>());
    if (child_status == ChildStatus::kUnknownVoice) throw Error("speech.voice", message, {.field = "voice"});
    throw Error("speech.synth", message);
  }
  RawSynthesis raw;
  raw.sample_rate = in.Read<int32_t>();
  const uint32_t event_count = in.Read<uint32_t>();
  raw.word_events.reserve(event_count);
  for (uint32_t i = 0; i < event_count; ++i) {
    SynthWordEvent e;
    e.text_position = in.Read<int32_t>();
    e.length = in.Read<int32_t>();
    e.sample = in.Read<int64_t>();
    raw.word_events.push_back(e);
  }
  const uint32_t phoneme_count = in.Read<uint32_t>();
  raw.phoneme_events.reserve(phoneme_count);
  for (uint32_t i = 0; i < phoneme_count; ++i) {
    SynthPhonemeEvent p;
    p.word_event = in.Read<int32_t>();
    p.text_position = in.Read<int32_t>();
    p.sample = in.Read<int64_t>();
    const std::string name = in.ReadBytes(kPhonemeNameBytes);
    p.name = name.substr(0, strnlen(name.data(), kPhonemeNameBytes));
    raw.phoneme_events.push_back(std::move(p));
  }
  raw.phoneme_string = in.ReadBytes(in.Read<uint64_t>());
  const auto sample_count = in.Read<uint64_t>();
  if (sample_count > data.size() / sizeof(int16_t)) {
    throw Error("speech.synth", "espeak-ng child process ended early (truncated output)");
  }
  const std::string bytes = in.ReadBytes(sample_count * sizeof(int16_t));
  raw.samples.resize(sample_count);
  std::memcpy(raw.samples.data(), bytes.data(), bytes.size());
  if (!in.AtEnd()) throw Error("speech.synth", "espeak-ng child process wrote more than its stream holds");
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw Error("speech.synth", "espeak-ng child process failed after writing its output");
  }
  return raw;
}

Utterance EspeakSynthesizer::Synthesize(const std::string& text) const {
  CheckUtf8(text);
  CheckTextLimits(text, "speech.text", {.field = "text"});
  if (text::SplitWords(text).empty()) {
    throw Error("speech.text", "text has no words to speak", {.field = "text"});
  }
  RawSynthesis raw = SynthesizeRaw(text);
  Utterance u;
  u.text = text;
  u.sample_rate = raw.sample_rate;
  u.words = AlignWordEvents(text, raw.word_events, raw.samples, raw.sample_rate);
  StressAlignment stress =
      AlignStress(text, raw.word_events, u.words, raw.phoneme_string, raw.phoneme_events, raw.sample_rate);
  u.stressed_syllables = std::move(stress.syllables);
  u.unaligned_stress_words = stress.unaligned_words;
  u.samples = std::move(raw.samples);
  return u;
}

std::unique_ptr<Synthesizer> MakeEspeakSynthesizer(SpeechParams params) {
  return std::make_unique<EspeakSynthesizer>(std::move(params));
}

}  // namespace gesture::speech
