// gesture play: drive the robot with a pose sequence (docs/pose-sequence-format.md) and render it.
#include <cstdio>

#include "cli/command.h"
#include "cli/number_option.h"
#include "cli/output_folder.h"
#include "cli/render_options.h"
#include "cli/usage_error.h"
#include "core/error.h"
#include "core/file_util.h"
#include "render/playback.h"
#include "sim/pose_sequence.h"

namespace gesture::cli {
namespace {

struct PlayOptions {
  std::string poses;
  std::string output_dir;
  std::string audio;
  std::vector<double> snapshots;
  RenderOptions render;
};

void RunPlay(const PlayOptions& options) {
  const sim::SimModel model = sim::SimModel::Load(options.render.RobotPath());
  const sim::PoseSequence sequence = sim::PoseSequence::Load(options.poses, model);
  for (const double t : options.snapshots) {
    if (t > sequence.duration_s()) {
      char message[160];
      std::snprintf(message, sizeof message, "snapshot time %g s is past the end of the sequence (%g s)", t,
                    sequence.duration_s());
      throw Error("cli.number", message, {.field = "--snapshot"});
    }
  }
  EnsureDirectory(options.output_dir);
  const std::string dir = options.output_dir + "/";
  render::PlaybackParams params;
  params.duration_s = sequence.duration_s();
  params.fps = options.render.fps;
  params.video_path = dir + "video.mp4";
  params.audio_path = options.audio;
  params.contact_sheet_path = dir + "contact_sheet.png";
  params.snapshot_times = options.snapshots;
  params.snapshot_prefix = dir + "snapshot_";
  params.progress = true;
  const auto result =
      render::Play(model, params, options.render.ToRenderParams(),
                   [&](double t, render::MotionCommand& command) { sequence.TargetsAt(t, command.targets); });
  WriteFileAtomic(dir + "trajectory.csv", result.trajectory.ToCsv());
  std::printf(
      "wrote %s {video.mp4, contact_sheet.png, trajectory.csv}: %d frames, %.2f s of motion, "
      "%.1f fps rendered+encoded\n",
      options.output_dir.c_str(), result.frames, sequence.duration_s(),
      result.frames / std::max(1e-9, result.render_seconds));
}

void AddPlayOptions(CLI::App& command, PlayOptions& o) {
  command.description(
      "Drive the simulated robot with a pose sequence (JSON joint targets over time) and render it to\n"
      "OUT/video.mp4, OUT/contact_sheet.png and OUT/trajectory.csv.");
  RequireExistingFile(
      command.add_option("--poses", o.poses, "Pose sequence JSON (docs/pose-sequence-format.md)")->required());
  command.add_option("-o,--output", o.output_dir, "Output folder")->required();
  RequireExistingFile(command.add_option("--audio", o.audio, "WAV file to mux into the video"));
  AddNumber(command, "--snapshot", o.snapshots,
            "Also write OUT/snapshot_<ms>.png at this time (s, within the sequence); repeatable",
            {0, sim::kMaxPoseDurationS});
  o.render.AddTo(command);
}

const Registrar kRegistrar("play", "drive the simulated robot with a pose sequence and render it", &AddPlayOptions,
                           &RunPlay);

}  // namespace
}  // namespace gesture::cli
