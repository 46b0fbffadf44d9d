// gesture snapshot: one rendered PNG of the robot in a keyframe pose (optionally with joint overrides).
#include <cstdio>
#include <stdexcept>

#include "core/error.h"

#include "cli/command.h"
#include "cli/number_option.h"
#include "cli/render_options.h"
#include "render/renderer.h"
#include "sim/sim.h"

namespace gesture::cli {
namespace {

struct SnapshotOptions {
  std::string output;
  std::string keyframe = "home";
  std::vector<std::string> joints;  // NAME=VALUE
  RenderOptions render;
};

void RunSnapshot(const SnapshotOptions& options) {
  const sim::SimModel model = sim::SimModel::Load(options.render.RobotPath());
  sim::SimState state(model);
  state.ResetToKeyframe(options.keyframe);
  // Posed kinematically: a snapshot shows the pose itself, not the actuators on their way to it.
  for (const std::string& assignment : options.joints) {
    const size_t eq = assignment.find('=');
    if (eq == std::string::npos) {
      throw Error("cli.joint", "expected NAME=VALUE such as neck_pitch=0.3, got '" + assignment + "'",
                  {.field = "--joint"});
    }
    // SetJointPosition clamps to the joint's limits
    const double value = ParseNumberArgument(assignment.substr(eq + 1), "--joint", {-1000, 1000});
    state.SetJointPosition(assignment.substr(0, eq), value);
  }
  render::Renderer renderer(model, options.render.ToRenderParams());
  image::WritePng(options.output, renderer.Render(state));
  std::printf("wrote %s (%s, camera %s, %s quality)\n", options.output.c_str(), options.render.size.c_str(),
              options.render.camera.c_str(), options.render.quality.c_str());
}

void AddSnapshotOptions(CLI::App& command, SnapshotOptions& o) {
  command.description("Render one PNG of the robot in a keyframe pose.");
  command.add_option("-o,--output", o.output, "Output PNG")->required();
  command.add_option("--keyframe", o.keyframe, "Keyframe of the model to pose")->capture_default_str();
  command.add_option("--joint", o.joints, "Joint override NAME=VALUE (rad or m); repeatable");
  o.render.AddTo(command);
}

const Registrar kRegistrar("snapshot", "one rendered PNG of the robot in a keyframe pose", &AddSnapshotOptions,
                           &RunSnapshot);

}  // namespace
}  // namespace gesture::cli
