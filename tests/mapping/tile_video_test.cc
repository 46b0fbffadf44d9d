#include "mapping/tile_video.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/subprocess.h"
#include "render/video_writer.h"
#include "support/temp_dir.h"

namespace gesture::mapping {
namespace {

std::string TestVideo(const std::string& path, const std::string& colour) {
  const ProcessResult r = RunProcess({"ffmpeg",
                                      "-hide_banner",
                                      "-loglevel",
                                      "error",
                                      "-y",
                                      "-f",
                                      "lavfi",
                                      "-i",
                                      "color=c=" + colour + ":s=64x48:r=10:d=1",
                                      "-f",
                                      "lavfi",
                                      "-i",
                                      "anullsrc=r=22050:cl=mono",
                                      "-t",
                                      "1",
                                      "-c:v",
                                      "libx264",
                                      "-pix_fmt",
                                      "yuv420p",
                                      "-c:a",
                                      "aac",
                                      path},
                                     true);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return path;
}

TEST(TileVideoTest, TilesInARowMajorGridWithLabelsAFilterGraphWouldMisread) {
  const std::string dir = testing::TempDir("mapping");
  const std::string a = TestVideo(dir + "/a.mp4", "red"), b = TestVideo(dir + "/b.mp4", "blue"),
                    c = TestVideo(dir + "/c.mp4", "green");
  TileVideos({.inputs = {a, b, c},
              .labels = {"it's 5:30, [A]", "b;c", "100%"},
              .columns = 2,
              .tile_width = 64,
              .tile_height = 48,
              .output = dir + "/tiled.mp4"});
  const render::VideoInfo info = render::ProbeVideo(dir + "/tiled.mp4");
  EXPECT_EQ(info.width, 128);
  EXPECT_EQ(info.height, 96);
  EXPECT_TRUE(info.has_audio);
}

TEST(TileVideoTest, AMissingInputNamesTheOutputAndLeavesNoFile) {
  const std::string dir = testing::TempDir("mapping");
  try {
    TileVideos({.inputs = {dir + "/missing.mp4"},
                .labels = {"x"},
                .columns = 1,
                .tile_width = 64,
                .tile_height = 48,
                .output = dir + "/out.mp4"});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "video.tile");
    EXPECT_NE(std::string(e.what()).find("out.mp4"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/out.mp4"));
}

}  // namespace
}  // namespace gesture::mapping
