#include "render/video_writer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "core/error.h"

namespace gesture::render {
namespace {

namespace fs = std::filesystem;

fs::path TempDir() {
  const fs::path dir = fs::temp_directory_path() / ("gesture_video_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

// 16-bit mono PCM sine, written by hand so this test does not depend on the speech module.
void WriteSineWav(const std::string& path, double seconds, int rate = 22050) {
  const uint32_t samples = static_cast<uint32_t>(seconds * rate);
  std::ofstream out(path, std::ios::binary);
  auto u32 = [&](uint32_t v) { out.write(reinterpret_cast<const char*>(&v), 4); };
  auto u16 = [&](uint16_t v) { out.write(reinterpret_cast<const char*>(&v), 2); };
  out.write("RIFF", 4);
  u32(36 + samples * 2);
  out.write("WAVEfmt ", 8);
  u32(16);
  u16(1);
  u16(1);
  u32(static_cast<uint32_t>(rate));
  u32(static_cast<uint32_t>(rate) * 2);
  u16(2);
  u16(16);
  out.write("data", 4);
  u32(samples * 2);
  for (uint32_t i = 0; i < samples; ++i) u16(static_cast<uint16_t>(static_cast<int16_t>(8000 * std::sin(i * 0.05))));
}

image::Image Frame(int w, int h, uint8_t shade) {
  image::Image image(w, h);
  std::fill(image.rgb.begin(), image.rgb.end(), shade);
  return image;
}

TEST(VideoWriterTest, WritesH264Yuv420pWithExpectedFramesSizeAndDuration) {
  const fs::path dir = TempDir();
  const std::string path = (dir / "silent.mp4").string();
  VideoWriter video({.path = path, .width = 64, .height = 48, .fps = 30});
  for (int i = 0; i < 45; ++i) video.AddFrame(Frame(64, 48, static_cast<uint8_t>(i * 5)));
  EXPECT_FALSE(fs::exists(path)) << "the final name appears only after Finish()";
  video.Finish();
  const VideoInfo info = ProbeVideo(path);
  EXPECT_EQ(info.video_codec, "h264");
  EXPECT_EQ(info.pixel_format, "yuv420p");
  EXPECT_EQ(info.width, 64);
  EXPECT_EQ(info.height, 48);
  EXPECT_EQ(info.frames, 45);
  EXPECT_NEAR(info.duration_s, 1.5, 0.05);
  EXPECT_FALSE(info.has_audio);
  for (const auto& entry : fs::directory_iterator(dir)) {
    EXPECT_EQ(entry.path().filename(), "silent.mp4") << "left a temporary behind";
  }
  fs::remove_all(dir);
}

TEST(VideoWriterTest, MuxesTheAudioTrack) {
  const fs::path dir = TempDir();
  const std::string wav = (dir / "tone.wav").string();
  WriteSineWav(wav, 1.0);
  const std::string path = (dir / "with_audio.mp4").string();
  VideoWriter video({.path = path, .width = 32, .height = 32, .fps = 25, .audio_path = wav});
  for (int i = 0; i < 25; ++i) video.AddFrame(Frame(32, 32, 128));
  video.Finish();
  const VideoInfo info = ProbeVideo(path);
  EXPECT_TRUE(info.has_audio);
  EXPECT_EQ(info.audio_codec, "aac");
  EXPECT_EQ(info.frames, 25);
  EXPECT_NEAR(info.duration_s, 1.0, 0.1);
  fs::remove_all(dir);
}

// A stand-in for ffmpeg, found through PATH as ffmpeg is: copies its stdin to its last argument (the temporary
// the writer renames), or fails without reading.
std::string FakeEncoder(const std::string& name, bool fail) {
  const fs::path bin = fs::temp_directory_path() / ("gesture_video_test_bin_" + std::to_string(::getpid()));
  fs::create_directories(bin);
  std::ofstream(bin / name) << (fail ? "#!/bin/sh\nexit 3\n"
                                     : "#!/bin/sh\nfor last; do :; done\nexec cat > \"$last\"\n");
  fs::permissions(bin / name, fs::perms::owner_all);
  const std::string path = std::getenv("PATH") != nullptr ? std::getenv("PATH") : "";
  if (path.find(bin.string()) == std::string::npos) setenv("PATH", (bin.string() + ":" + path).c_str(), 1);
  return name;
}

TEST(VideoWriterTest, TheWriterThreadDeliversEveryFrameInOrder) {
  const fs::path dir = TempDir();
  const std::string path = (dir / "raw.mp4").string();
  for (int queue : {0, 1, 4}) {
    VideoWriter video({.path = path,
                       .width = 16,
                       .height = 8,
                       .queue_frames = queue,
                       .ffmpeg = FakeEncoder("gesture_cat_encoder", false)});
    for (int i = 0; i < 200; ++i) video.AddFrame(Frame(16, 8, static_cast<uint8_t>(i)));
    video.Finish();
    EXPECT_EQ(video.frames_written(), 200);
    std::ifstream in(path, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ASSERT_EQ(bytes.size(), 200u * 16 * 8 * 3) << "queue " << queue;
    for (int i = 0; i < 200; ++i) {
      ASSERT_EQ(static_cast<uint8_t>(bytes[static_cast<size_t>(i) * 16 * 8 * 3]), static_cast<uint8_t>(i))
          << "frame " << i << ", queue " << queue;
    }
  }
  fs::remove_all(dir);
}

TEST(VideoWriterTest, AnEncoderThatDiesFailsTheVideoAndLeavesNothing) {
  const fs::path dir = TempDir();
  const std::string encoder = FakeEncoder("gesture_failing_encoder", true);
  const std::string path = (dir / "never.mp4").string();
  for (int queue : {0, 4}) {
    VideoWriter video({.path = path, .width = 64, .height = 64, .queue_frames = queue, .ffmpeg = encoder});
    std::string id;
    try {
      // 12 kB a frame: the 64 kB pipe fills within a few frames once nobody reads it.
      for (int i = 0; i < 2000; ++i) video.AddFrame(Frame(64, 64, 7));
      video.Finish();
    } catch (const Error& e) {
      id = e.id();
    }
    EXPECT_TRUE(id == "video.write" || id == "video.encode") << "queue " << queue << ": got '" << id << "'";
    EXPECT_FALSE(fs::exists(path));
  }
  EXPECT_TRUE(fs::is_empty(dir)) << "no partial output may remain";
  fs::remove_all(dir);
}

// A stand-in for ffmpeg whose output fails as on a full disk: it writes to /dev/full, so cat reports ENOSPC on
// its stderr and exits 1 while frames are still coming.
std::string FullDiskEncoder() {
  const fs::path bin = fs::temp_directory_path() / ("gesture_video_test_bin_" + std::to_string(::getpid()));
  fs::create_directories(bin);
  std::ofstream(bin / "gesture_full_disk_encoder") << "#!/bin/sh\nexec cat > /dev/full\n";
  fs::permissions(bin / "gesture_full_disk_encoder", fs::perms::owner_all);
  const std::string path = std::getenv("PATH") != nullptr ? std::getenv("PATH") : "";
  if (path.find(bin.string()) == std::string::npos) setenv("PATH", (bin.string() + ":" + path).c_str(), 1);
  return "gesture_full_disk_encoder";
}

// The reason names what failed: the encoder's exit and its last words (here ENOSPC), never an empty tail.
TEST(VideoWriterTest, AFullDiskNamesTheEncodersExitAndError) {
  const fs::path dir = TempDir();
  const std::string path = (dir / "full.mp4").string();
  for (int queue : {0, 4}) {
    std::string what;
    try {
      VideoWriter video({.path = path, .width = 64, .height = 64, .queue_frames = queue, .ffmpeg = FullDiskEncoder()});
      for (int i = 0; i < 2000; ++i) video.AddFrame(Frame(64, 64, 7));
      video.Finish();
    } catch (const Error& e) {
      what = e.what();
    }
    EXPECT_NE(what.find("No space left on device"), std::string::npos) << "queue " << queue << ": " << what;
    EXPECT_NE(what.find("ffmpeg exited with status 1"), std::string::npos) << "queue " << queue << ": " << what;
    EXPECT_EQ(what.find("frames: \n"), std::string::npos) << what;
    EXPECT_FALSE(fs::exists(path));
  }
  EXPECT_TRUE(fs::is_empty(dir)) << "no partial output may remain";
  fs::remove_all(dir);
}

// An encoder that ends without a word: the reason still says how it ended.
TEST(VideoWriterTest, ASilentEncoderFailureStillNamesItsExit) {
  const fs::path dir = TempDir();
  const std::string encoder = FakeEncoder("gesture_failing_encoder", true);
  std::string what;
  try {
    VideoWriter video({.path = (dir / "never.mp4").string(), .width = 64, .height = 64, .ffmpeg = encoder});
    for (int i = 0; i < 2000; ++i) video.AddFrame(Frame(64, 64, 7));
    video.Finish();
  } catch (const Error& e) {
    what = e.what();
  }
  EXPECT_NE(what.find("exited with status 3"), std::string::npos) << what;
  EXPECT_NE(what.find("(ffmpeg wrote no log)"), std::string::npos) << what;
  fs::remove_all(dir);
}

TEST(VideoWriterTest, BadInputIsRejectedAndLeavesNothing) {
  const fs::path dir = TempDir();
  const std::string path = (dir / "bad.mp4").string();
  EXPECT_THROW(VideoWriter({.path = path, .width = 33, .height = 32}), Error);
  {
    VideoWriter video({.path = path, .width = 32, .height = 32});
    EXPECT_THROW(video.AddFrame(Frame(16, 16, 0)), Error);
  }  // destroyed unfinished
  {
    VideoWriter video({.path = path, .width = 32, .height = 32, .audio_path = (dir / "missing.wav").string()});
    video.AddFrame(Frame(32, 32, 0));
    try {
      video.Finish();
      FAIL() << "ffmpeg should fail on a missing audio file";
    } catch (const Error& e) {
      EXPECT_EQ(e.id(), "video.encode");
    }
  }
  EXPECT_TRUE(fs::is_empty(dir)) << "no partial output may remain";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace gesture::render
