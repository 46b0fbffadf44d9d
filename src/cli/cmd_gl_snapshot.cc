// gesture snapshot: one rendered PNG of the robot in a keyframe pose (optionally with joint overrides).
#include <cstdio>
#include <map>

#include "cli/command.h"
#include "cli/render_options.h"
#include "render/renderer.h"
#include "sim/sim.h"

namespace gesture::cli {
namespace {

struct SnapshotOptions {
  std::string output;
  std::string keyframe = "home";
  std::map<std::string, double> joints;
  RenderOptions render;
};

void RunSnapshot(const SnapshotOptions& options) {
  const sim::SimModel model = sim::SimModel::Load(options.render.RobotPath());
  sim::SimState state(model);
  state.ResetToKeyframe(options.keyframe);
  // Posed kinematically: a snapshot shows the pose itself, not the actuators on their way to it.
  for (const auto& [name, value] : options.joints) state.SetJointPosition(name, value);
  render::Renderer renderer(model, options.render.ToRenderParams());
  render::WritePng(options.output, renderer.Render(state));
  std::printf("wrote %s (%s, camera %s, %s quality)\n", options.output.c_str(), options.render.size.c_str(),
              options.render.camera.c_str(), options.render.quality.c_str());
}

void RegisterSnapshot(CLI::App& app) {
  auto options = std::make_shared<SnapshotOptions>();
  CLI::App* command = app.add_subcommand("snapshot", "Render one PNG of the robot in a keyframe pose.");
  command->add_option("-o,--output", options->output, "Output PNG")->required();
  command->add_option("--keyframe", options->keyframe, "Keyframe of the model to pose")->capture_default_str();
  command->add_option("--joint", options->joints, "Joint override NAME=VALUE (rad or m); repeatable")
      ->delimiter(',');
  options->render.AddTo(*command);
  command->callback([options] { RunSnapshot(*options); });
}

const Registrar kRegistrar("snapshot", &RegisterSnapshot);

}  // namespace
}  // namespace gesture::cli
