#include "cli/render_options.h"

#include <regex>

#include "cli/number_option.h"
#include "cli/usage_error.h"
#include "core/error.h"
#include "core/paths.h"

namespace gesture::cli {

void RenderOptions::AddTo(CLI::App& command) {
  command.add_option("--robot", robot, "Robot scene (MJCF); default robots/haru/scene.xml");
  command.add_option("--camera", camera, "Named camera of the scene (front, three_quarter) or 'free'")
      ->capture_default_str();
  RequireOneOf(
      command
          .add_option("--quality", quality,
                      "draft (no shadows/MSAA/reflection, fastest), review (shadows, faster than real time) or "
                      "final (shadows + 4x MSAA, slowest); docs/rendering.md")
          ->capture_default_str(),
      {"draft", "review", "final"});
  command.add_option("--size", size, "Frame size WIDTHxHEIGHT (even numbers)")->capture_default_str();
  AddNumber(command, "--fps", fps, "Video frame rate", {1, 240});
}

render::RenderParams RenderOptions::ToRenderParams() const {
  static const std::regex kSize(R"((\d{1,4})x(\d{1,4}))");
  std::smatch match;
  if (!std::regex_match(size, match, kSize)) {
    throw Error("cli.size", "expected WIDTHxHEIGHT such as 640x480, got '" + size + "'", {.field = "--size"});
  }
  render::RenderParams params;
  params.width = std::stoi(match[1]);
  params.height = std::stoi(match[2]);
  if (params.width < 16 || params.height < 16 || params.width % 2 || params.height % 2) {
    throw Error("cli.size", "width and height must be even and at least 16, got '" + size + "'", {.field = "--size"});
  }
  params.camera = camera;
  params.quality = render::ParseQuality(quality);
  return params;
}

std::string RenderOptions::RobotPath() const { return robot.empty() ? DataPath("robots/haru/scene.xml") : robot; }

void RenderOptions::ApplyTo(pipeline::RenderJob& job) const {
  job.robot = RobotPath();
  job.render = ToRenderParams();
  job.fps = fps;
}

}  // namespace gesture::cli
