// Options shared by the subcommands that render (play, snapshot, render, grid): robot, camera, quality, size, fps.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "pipeline/render_job.h"
#include "render/renderer.h"

namespace gesture::cli {

struct RenderOptions {
  std::string robot;  // scene.xml; default: robots/haru/scene.xml under the data root
  std::string camera = "three_quarter";
  std::string quality = "review";
  std::string size = "640x480";
  double fps = 30.0;

  void AddTo(CLI::App& command);
  // Validates and converts; throws Error "cli.size" / "render.quality".
  render::RenderParams ToRenderParams() const;
  std::string RobotPath() const;
  // Sets the job's robot, render params and fps from these options (render and grid).
  void ApplyTo(pipeline::RenderJob& job) const;
};

}  // namespace gesture::cli
