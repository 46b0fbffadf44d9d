#include "mapping/tile_video.h"

#include <stdlib.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include "core/error.h"
#include "core/file_util.h"
#include "core/subprocess.h"

namespace gesture::mapping {
namespace {

constexpr const char* kFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf";

std::string LastLines(const std::string& text, int lines) {
  size_t pos = text.size();
  for (int i = 0; i <= lines && pos != std::string::npos && pos > 0; ++i) pos = text.rfind('\n', pos - 1);
  return pos == std::string::npos ? text : text.substr(pos + 1);
}

}  // namespace

bool SafeInFilterGraph(const std::string& path) {
  return !path.empty() && std::all_of(path.begin(), path.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '/' || c == '_' || c == '-' || c == '.';
  });
}

void TileVideos(const TileParams& p) {
  const size_t n = p.inputs.size();
  if (n == 0 || p.labels.size() != n || p.columns <= 0 || p.tile_width <= 0 || p.tile_height <= 0) {
    throw Error("video.tile", "need one label per input, columns > 0 and the tile size", {.file = p.output});
  }
  // Labels go through files (drawtext textfile=, expansion=none), so no label text needs filtergraph escaping;
  // only the label files' own paths appear in the graph, and they are made of safe characters.
  char label_dir_template[] = "/tmp/gesture-labels-XXXXXX";
  if (::mkdtemp(label_dir_template) == nullptr) {
    throw Error("video.tile", std::string("cannot create a folder for labels: ") + std::strerror(errno),
                {.file = p.output});
  }
  const std::string label_dir = label_dir_template;
  struct RemoveDir {
    std::string path;
    ~RemoveDir() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  } remove_labels{label_dir};

  const bool have_font = std::filesystem::exists(kFont);
  const int font_size = std::max(10, p.tile_height / 16);
  std::string graph;
  for (size_t i = 0; i < n; ++i) {
    const std::string label_file = label_dir + "/" + std::to_string(i) + ".txt";
    WriteFileAtomic(label_file, p.labels[i]);
    graph += '[';
    graph += std::to_string(i);
    graph += ":v]drawtext=";
    if (have_font) graph.append("fontfile=").append(kFont).append(":");
    graph.append("expansion=none:textfile=").append(label_file).append(":x=6:y=6:fontsize=");
    graph += std::to_string(font_size);
    graph += ":fontcolor=white:box=1:boxcolor=black@0.6:boxborderw=4[t";
    graph += std::to_string(i);
    graph += "];";
  }
  if (n == 1) {
    graph += "[t0]null[v]";
  } else {
    for (size_t i = 0; i < n; ++i) graph.append("[t").append(std::to_string(i)).append("]");
    graph.append("xstack=inputs=").append(std::to_string(n)).append(":fill=black:layout=");
    for (size_t i = 0; i < n; ++i) {
      const size_t col = i % static_cast<size_t>(p.columns), row = i / static_cast<size_t>(p.columns);
      if (i) graph += "|";
      graph.append(std::to_string(col * static_cast<size_t>(p.tile_width))).append("_");
      graph.append(std::to_string(row * static_cast<size_t>(p.tile_height)));
    }
    graph += "[v]";
  }
  if (!SafeInFilterGraph(label_dir)) {
    throw Error("video.tile", "temporary label folder has characters ffmpeg would misread: " + label_dir);
  }
  const std::string temp = TempPathFor(p.output);
  std::vector<std::string> argv = {"ffmpeg", "-hide_banner", "-loglevel", "error", "-nostdin", "-y"};
  for (const std::string& input : p.inputs) {
    argv.push_back("-i");
    argv.push_back(input);
  }
  for (const char* a : {"-filter_complex", graph.c_str(), "-map", "[v]", "-map", "0:a?", "-c:v", "libx264", "-preset",
                        "veryfast", "-pix_fmt", "yuv420p", "-c:a", "copy", "-f", "mp4"}) {
    argv.push_back(a);
  }
  argv.push_back("-crf");
  argv.push_back(std::to_string(p.crf));
  argv.push_back(temp);
  const ProcessResult result = RunProcess(argv, /*merge_stderr=*/true);
  if (result.exit_code != 0) {
    std::error_code ec;
    std::filesystem::remove(temp, ec);
    std::string message = "ffmpeg failed (exit ";
    message.append(std::to_string(result.exit_code)).append("): ").append(LastLines(result.output, 4));
    throw Error("video.tile", message, {.file = p.output});
  }
  CommitTempFile(temp, p.output);
}

}  // namespace gesture::mapping
