#include "speech/espeak_synthesizer.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "core/error.h"
#include "core/fd_io.h"
#include "core/utf8.h"
#include "speech/espeak_stream.h"
#include "speech/limits.h"
#include "text/words.h"

namespace gesture::speech {
namespace {

namespace stream = espeak_stream;

// Closes a file descriptor when it goes out of scope.
class OwnedFd {
 public:
  explicit OwnedFd(int fd = -1) : fd_(fd) {}
  OwnedFd(const OwnedFd&) = delete;
  OwnedFd& operator=(const OwnedFd&) = delete;
  OwnedFd(OwnedFd&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }
  ~OwnedFd() { Reset(); }
  int get() const { return fd_; }
  void Reset() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

 private:
  int fd_;
};

// The text as the helper's standard input: an anonymous in-memory file, so no write of ours can block on (or
// be broken by) a helper that has not started reading or has died.
OwnedFd TextAsInput(const std::string& text) {
  OwnedFd fd(::memfd_create("gesture-espeak-text", MFD_CLOEXEC));
  if (fd.get() < 0) throw Error("speech.synth", std::string("memfd_create failed: ") + std::strerror(errno));
  if (const int err = WriteAllToFd(fd.get(), text.data(), text.size()); err != 0) {
    throw Error("speech.synth", std::string("writing the text for espeak-ng failed: ") + std::strerror(err));
  }
  if (::lseek(fd.get(), 0, SEEK_SET) != 0) {
    throw Error("speech.synth", std::string("lseek failed: ") + std::strerror(errno));
  }
  return fd;
}

// Starts the helper with `input` as its standard input and `output` as its standard output; nothing else of ours
// stays open in it. posix_spawn (clone + exec) is safe from a threaded caller, unlike a fork that goes on running.
pid_t StartHelper(const SpeechParams& params, int input, int output) {
  const std::string path = EspeakHelperPath();
  const std::vector<std::string> args = {path,
                                         params.voice,
                                         std::to_string(params.rate_wpm),
                                         std::to_string(params.pitch),
                                         std::to_string(params.pitch_range),
                                         std::to_string(params.volume),
                                         std::to_string(params.word_gap_ms)};
  static_assert(stream::kArgumentCount == 6);
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, input, STDIN_FILENO);
  posix_spawn_file_actions_adddup2(&actions, output, STDOUT_FILENO);
  posix_spawn_file_actions_addclosefrom_np(&actions, STDERR_FILENO + 1);
  pid_t child = -1;
  const int err = ::posix_spawn(&child, path.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (err != 0) {
    throw Error("speech.synth", "cannot start the espeak-ng helper " + path + ": " + std::strerror(err) +
                                    " (the build target gesture_espeak_child; $GESTURE_ESPEAK_CHILD names another)");
  }
  return child;
}

// Reads the helper's whole output; kills it when the deadline passes.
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
      throw Error("speech.timeout",
                  "espeak-ng synthesis took longer than " + std::to_string(timeout_s) + " s; the helper was killed");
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
  return data;
}

class StreamReader {
 public:
  explicit StreamReader(const std::string& data) : data_(data) {}
  template <typename T>
  T Read() {
    if (at_ + sizeof(T) > data_.size()) {
      throw Error("speech.synth", "espeak-ng helper ended early (truncated output)");
    }
    T value;
    std::memcpy(&value, data_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return value;
  }
  std::string ReadBytes(size_t n) {
    if (n > data_.size() - at_) throw Error("speech.synth", "espeak-ng helper ended early (truncated output)");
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

std::string EspeakHelperPath() {
  if (const char* env = std::getenv("GESTURE_ESPEAK_CHILD"); env != nullptr && env[0] != '\0') return env;
  return GESTURE_ESPEAK_CHILD_PATH;
}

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
  OwnedFd input = TextAsInput(text);
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw Error("speech.synth", std::string("pipe failed: ") + std::strerror(errno));
  OwnedFd output(fds[0]);
  pid_t child = -1;
  {
    OwnedFd write_end(fds[1]);  // ours closes once the helper holds its copy, so its exit ends our reads
    child = StartHelper(params_, input.get(), write_end.get());
  }
  input.Reset();
  const std::string data = ReadChild(output.get(), child, params_.timeout_s);
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }

  StreamReader in(data);
  if (data.empty()) {
    const std::string how = WIFSIGNALED(status) ? "was killed by signal " + std::to_string(WTERMSIG(status))
                                                : "exited with status " + std::to_string(WEXITSTATUS(status));
    throw Error("speech.synth", "espeak-ng helper " + how + " without output");
  }
  if (in.Read<uint32_t>() != stream::kMagic) throw Error("speech.synth", "espeak-ng helper wrote garbage");
  if (const uint32_t version = in.Read<uint32_t>(); version != stream::kVersion) {
    throw Error("speech.synth", "espeak-ng helper wrote stream version " + std::to_string(version) + ", expected " +
                                    std::to_string(stream::kVersion));
  }
  const auto child_status = static_cast<stream::Status>(in.Read<int32_t>());
  if (child_status != stream::Status::kOk) {
    const std::string message = in.ReadBytes(in.Read<uint32_t>());
    if (child_status == stream::Status::kUnknownVoice) throw Error("speech.voice", message, {.field = "voice"});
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
    const std::string name = in.ReadBytes(stream::kPhonemeNameBytes);
    p.name = name.substr(0, strnlen(name.data(), stream::kPhonemeNameBytes));
    raw.phoneme_events.push_back(std::move(p));
  }
  raw.phoneme_string = in.ReadBytes(in.Read<uint64_t>());
  const auto sample_count = in.Read<uint64_t>();
  if (sample_count > data.size() / sizeof(int16_t)) {
    throw Error("speech.synth", "espeak-ng helper ended early (truncated output)");
  }
  const std::string bytes = in.ReadBytes(sample_count * sizeof(int16_t));
  raw.samples.resize(sample_count);
  std::memcpy(raw.samples.data(), bytes.data(), bytes.size());
  if (!in.AtEnd()) throw Error("speech.synth", "espeak-ng helper wrote more than its stream holds");
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw Error("speech.synth", "espeak-ng helper failed after writing its output");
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
