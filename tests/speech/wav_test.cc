#include "speech/wav.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "core/error.h"
#include "core/file_util.h"

namespace gesture::speech {
namespace {

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("gesture_wav_test_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

uint32_t U32(const std::string& b, size_t at) {
  return static_cast<uint32_t>(static_cast<unsigned char>(b[at])) |
         (static_cast<uint32_t>(static_cast<unsigned char>(b[at + 1])) << 8) |
         (static_cast<uint32_t>(static_cast<unsigned char>(b[at + 2])) << 16) |
         (static_cast<uint32_t>(static_cast<unsigned char>(b[at + 3])) << 24);
}
uint16_t U16(const std::string& b, size_t at) {
  return static_cast<uint16_t>(static_cast<unsigned char>(b[at]) | (static_cast<unsigned char>(b[at + 1]) << 8));
}

TEST(WavTest, HeaderIsCanonicalPcm16) {
  const std::vector<int16_t> samples = {0, 1, -1, 32767, -32768};
  const std::string b = EncodeWav(samples, 22050);
  ASSERT_EQ(b.size(), 44u + 10u);
  EXPECT_EQ(b.substr(0, 4), "RIFF");
  EXPECT_EQ(U32(b, 4), 36u + 10u);
  EXPECT_EQ(b.substr(8, 8), "WAVEfmt ");
  EXPECT_EQ(U32(b, 16), 16u);     // fmt chunk size
  EXPECT_EQ(U16(b, 20), 1u);      // PCM
  EXPECT_EQ(U16(b, 22), 1u);      // mono
  EXPECT_EQ(U32(b, 24), 22050u);  // sample rate
  EXPECT_EQ(U32(b, 28), 44100u);  // byte rate
  EXPECT_EQ(U16(b, 32), 2u);      // block align
  EXPECT_EQ(U16(b, 34), 16u);     // bits
  EXPECT_EQ(b.substr(36, 4), "data");
  EXPECT_EQ(U32(b, 40), 10u);
  EXPECT_EQ(static_cast<int16_t>(U16(b, 44 + 6)), 32767);
  EXPECT_EQ(static_cast<int16_t>(U16(b, 44 + 8)), -32768);
}

TEST(WavTest, WriteReadRoundTripStereo) {
  const std::string path = TempPath("stereo.wav");
  const std::vector<int16_t> samples = {1, -1, 2, -2, 3, -3, 4, -4};
  WriteWav(path, samples, 16000, 2);
  const WavAudio audio = ReadWav(path);
  EXPECT_EQ(audio.info.sample_rate, 16000);
  EXPECT_EQ(audio.info.channels, 2);
  EXPECT_EQ(audio.info.frames, 4);
  EXPECT_EQ(audio.samples, samples);
  EXPECT_DOUBLE_EQ(ReadWavInfo(path).duration_ms(), 0.25);
  std::remove(path.c_str());
}

TEST(WavTest, SkipsUnknownChunksAndReadsExtensiblePcm) {
  // Header with a LIST chunk before "data" and a WAVE_FORMAT_EXTENSIBLE fmt chunk, as many recorders write.
  std::string b = "RIFF0000WAVE";
  auto put32 = [&](uint32_t v) {
    for (int i = 0; i < 4; ++i) b += static_cast<char>((v >> (8 * i)) & 0xFF);
  };
  auto put16 = [&](uint16_t v) {
    b += static_cast<char>(v & 0xFF);
    b += static_cast<char>(v >> 8);
  };
  b += "fmt ";
  put32(40);
  put16(0xFFFE);
  put16(1);
  put32(48000);
  put32(96000);
  put16(2);
  put16(16);
  put16(22);
  put16(16);
  put32(4);
  put16(1);  // sub-format GUID begins with the PCM tag
  b += std::string(14, '\0');
  b += "LIST";
  put32(3);
  b += "abc";
  b += '\0';  // pad byte
  b += "data";
  put32(4);
  put16(7);
  put16(static_cast<uint16_t>(-7));
  const WavAudio audio = DecodeWav(b, "rec.wav");
  EXPECT_EQ(audio.info.sample_rate, 48000);
  EXPECT_EQ(audio.samples, (std::vector<int16_t>{7, -7}));
}

TEST(WavTest, RejectsNonPcmAndNonWav) {
  std::string b = EncodeWav({1, 2}, 8000);
  b[20] = 3;  // IEEE float tag
  try {
    DecodeWav(b, "float.wav");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "wav.format");
    EXPECT_NE(std::string(e.what()).find("float.wav"), std::string::npos);
    EXPECT_NE(e.message().find("format tag 3"), std::string::npos);
  }
  b = EncodeWav({1, 2}, 8000);
  b[34] = 24;  // 24-bit
  EXPECT_THROW(DecodeWav(b, "x.wav"), Error);
  EXPECT_THROW(DecodeWav("ID3 this is an mp3", "song.mp3"), Error);
}

// Found by tests/fuzz (wav): a rate of 1179210368 Hz was accepted and overflowed the byte rate when the samples
// were written again; a rate past INT_MAX read as "sample rate is 0".
TEST(WavTest, RejectsSampleRatesAndChannelCountsPastTheLimits) {
  auto with = [](uint32_t rate, uint16_t channels) {
    std::string b = EncodeWav({1, 2, 3, 4}, 8000);
    for (int i = 0; i < 4; ++i) b[24 + i] = static_cast<char>((rate >> (8 * i)) & 0xFF);
    b[22] = static_cast<char>(channels & 0xFF);
    b[23] = static_cast<char>(channels >> 8);
    return b;
  };
  auto message = [](const std::string& bytes) {
    try {
      DecodeWav(bytes, "odd.wav");
    } catch (const Error& e) {
      EXPECT_EQ(e.id(), "wav.format");
      return e.message();
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message(with(1179210368u, 1)), "sample rate 1179210368 Hz is above 768000 Hz");
  EXPECT_EQ(message(with(3000000000u, 1)), "sample rate 3000000000 Hz is above 768000 Hz");
  EXPECT_EQ(message(with(8000, 1025)), "channel count 1025 is above 1024");
  const WavAudio edge = DecodeWav(with(768000, 2), "edge.wav");
  EXPECT_EQ(edge.info.sample_rate, 768000);
  EXPECT_EQ(edge.info.channels, 2);
  EXPECT_NO_THROW(EncodeWav(edge.samples, kMaxWavSampleRate, kMaxWavChannels));
  EXPECT_THROW(EncodeWav({1}, kMaxWavSampleRate + 1), Error);
  EXPECT_THROW(EncodeWav({1}, 8000, kMaxWavChannels + 1), Error);
}

TEST(WavTest, SilenceHasTheRequestedLength) {
  const auto silence = MakeSilence(1500.0, 22050);
  EXPECT_EQ(silence.size(), 33075u);
  for (int16_t s : silence) ASSERT_EQ(s, 0);
  const std::string path = TempPath("silence.wav");
  WriteSilentWav(path, 250.0, 16000);
  EXPECT_EQ(ReadWavInfo(path).frames, 4000);
  std::remove(path.c_str());
  EXPECT_THROW(MakeSilence(-1.0, 22050), Error);
}

}  // namespace
}  // namespace gesture::speech
