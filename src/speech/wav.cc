#include "speech/wav.h"

#include <cmath>
#include <cstring>

#include "core/error.h"
#include "core/file_util.h"

namespace gesture::speech {
namespace {

constexpr uint16_t kFormatPcm = 1;
constexpr uint16_t kFormatExtensible = 0xFFFE;

void PutU32(std::string& out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out += static_cast<char>((v >> (8 * i)) & 0xFF);
}
void PutU16(std::string& out, uint16_t v) {
  out += static_cast<char>(v & 0xFF);
  out += static_cast<char>((v >> 8) & 0xFF);
}
uint32_t GetU32(const std::string& b, size_t at) {
  uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(b[at + static_cast<size_t>(i)]);
  return v;
}
uint16_t GetU16(const std::string& b, size_t at) {
  return static_cast<uint16_t>(static_cast<unsigned char>(b[at]) | (static_cast<unsigned char>(b[at + 1]) << 8));
}

struct ParsedHeader {
  WavInfo info;
  size_t data_offset = 0;
  size_t data_size = 0;
};

[[noreturn]] void Fail(const std::string& file, const std::string& message) {
  throw Error("wav.format", message, {.file = file});
}

ParsedHeader ParseHeader(const std::string& b, const std::string& file) {
  if (b.size() < 12 || b.compare(0, 4, "RIFF") != 0 || b.compare(8, 4, "WAVE") != 0) {
    Fail(file, "not a WAV file (expected a RIFF/WAVE header)");
  }
  ParsedHeader h;
  bool have_fmt = false;
  uint32_t sample_rate = 0;  // checked before it becomes an int: a rate past INT_MAX is not "0"
  size_t at = 12;
  while (at + 8 <= b.size()) {
    const std::string id = b.substr(at, 4);
    const size_t size = GetU32(b, at + 4);
    const size_t body = at + 8;
    if (id == "fmt ") {
      if (size < 16 || body + size > b.size()) Fail(file, "truncated 'fmt ' chunk");
      uint16_t format = GetU16(b, body);
      h.info.channels = GetU16(b, body + 2);
      sample_rate = GetU32(b, body + 4);
      h.info.bits_per_sample = GetU16(b, body + 14);
      if (format == kFormatExtensible && size >= 40)
        format = GetU16(b, body + 24);  // sub-format GUID's first two bytes
      if (format != kFormatPcm) {
        Fail(file, "unsupported WAV encoding (format tag " + std::to_string(format) +
                       "); expected integer PCM, 16 bits per sample");
      }
      have_fmt = true;
    } else if (id == "data") {
      if (!have_fmt) Fail(file, "'data' chunk before 'fmt ' chunk");
      h.data_offset = body;
      // Streaming writers leave 0 or 0xFFFFFFFF as the size; take what the file holds.
      h.data_size = (size == 0 || body + size > b.size()) ? b.size() - body : size;
      break;
    }
    at = body + size + (size & 1);  // chunks are padded to even sizes
  }
  if (!have_fmt) Fail(file, "no 'fmt ' chunk");
  if (h.data_offset == 0) Fail(file, "no 'data' chunk");
  if (h.info.bits_per_sample != 16) {
    Fail(file, "unsupported sample size " + std::to_string(h.info.bits_per_sample) + " bits; expected 16-bit PCM");
  }
  if (h.info.channels < 1) Fail(file, "channel count is 0");
  if (h.info.channels > kMaxWavChannels) {
    Fail(file, "channel count " + std::to_string(h.info.channels) + " is above " + std::to_string(kMaxWavChannels));
  }
  if (sample_rate < 1) Fail(file, "sample rate is 0");
  if (sample_rate > static_cast<uint32_t>(kMaxWavSampleRate)) {
    Fail(file, "sample rate " + std::to_string(sample_rate) + " Hz is above " + std::to_string(kMaxWavSampleRate) +
                   " Hz");
  }
  h.info.sample_rate = static_cast<int>(sample_rate);
  h.info.frames = static_cast<int64_t>(h.data_size / (2u * static_cast<size_t>(h.info.channels)));
  return h;
}

}  // namespace

std::string EncodeWav(const std::vector<int16_t>& interleaved, int sample_rate, int channels) {
  if (sample_rate <= 0 || channels <= 0 || sample_rate > kMaxWavSampleRate || channels > kMaxWavChannels) {
    throw Error("wav.params", "sample rate and channel count must be in 1.." + std::to_string(kMaxWavSampleRate) +
                                  " Hz and 1.." + std::to_string(kMaxWavChannels) + " (got " +
                                  std::to_string(sample_rate) + " Hz, " + std::to_string(channels) + " channels)");
  }
  // the RIFF size field (36 + data bytes) is 32 bits
  if (interleaved.size() > (0xFFFFFFFFu - 36u) / 2u) {
    throw Error("wav.params", "audio of " + std::to_string(interleaved.size()) +
                                  " samples does not fit a WAV file (at most 4 GiB of samples)");
  }
  const uint32_t data_bytes = static_cast<uint32_t>(interleaved.size() * 2);
  std::string out;
  out.reserve(44 + data_bytes);
  out += "RIFF";
  PutU32(out, 36 + data_bytes);
  out += "WAVEfmt ";
  PutU32(out, 16);
  PutU16(out, kFormatPcm);
  PutU16(out, static_cast<uint16_t>(channels));
  PutU32(out, static_cast<uint32_t>(sample_rate));
  PutU32(out, static_cast<uint32_t>(sample_rate * channels * 2));  // byte rate
  PutU16(out, static_cast<uint16_t>(channels * 2));                // block align
  PutU16(out, 16);
  out += "data";
  PutU32(out, data_bytes);
  for (int16_t s : interleaved) PutU16(out, static_cast<uint16_t>(s));
  return out;
}

void WriteWav(const std::string& path, const std::vector<int16_t>& interleaved, int sample_rate, int channels) {
  WriteFileAtomic(path, EncodeWav(interleaved, sample_rate, channels));
}

WavAudio DecodeWav(const std::string& bytes, const std::string& file) {
  const ParsedHeader h = ParseHeader(bytes, file);
  WavAudio audio;
  audio.info = h.info;
  const size_t count = static_cast<size_t>(h.info.frames) * static_cast<size_t>(h.info.channels);
  audio.samples.resize(count);
  for (size_t i = 0; i < count; ++i) audio.samples[i] = static_cast<int16_t>(GetU16(bytes, h.data_offset + 2 * i));
  return audio;
}

WavAudio ReadWav(const std::string& path) { return DecodeWav(ReadFile(path, kMaxDataFileBytes), path); }

WavInfo ReadWavInfo(const std::string& path) { return ParseHeader(ReadFile(path, kMaxDataFileBytes), path).info; }

std::vector<int16_t> MakeSilence(double duration_ms, int sample_rate) {
  if (!(duration_ms >= 0.0) || sample_rate <= 0) {
    throw Error("wav.params", "silence needs a duration >= 0 ms and a positive sample rate");
  }
  return std::vector<int16_t>(static_cast<size_t>(std::llround(duration_ms * sample_rate / 1000.0)), 0);
}

void WriteSilentWav(const std::string& path, double duration_ms, int sample_rate) {
  WriteWav(path, MakeSilence(duration_ms, sample_rate), sample_rate, 1);
}

}  // namespace gesture::speech
