// gesture.render and Render: the main job (pipeline::RunRenderJob, as `gesture render` runs it) with its results as
// Python objects: the timing report as timing.json's dict, the motion as numpy arrays, the folder's files.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cstdlib>
#include <filesystem>
#include <utility>

#include "core/emotion.h"
#include "core/file_util.h"
#include "core/format.h"
#include "core/json_util.h"
#include "core/paths.h"
#include "pipeline/render_job.h"
#include "pipeline/render_resources.h"
#include "python/python_util.h"
#include "render/renderer.h"
#include "report/timing_report.h"

namespace gesture::python {
namespace {

namespace fs = std::filesystem;

struct Render {
  std::string folder;
  bool owns_folder = false;  // a temporary folder, removed by close() and when the object goes
  std::string emotion;
  std::string text;
  py::object timing, timeline;
  py::object trajectory, velocity, times;  // numpy: frames x joints, frames x joints, frames
  std::vector<std::string> joint_names;
  double fps = 0.0;
  int frames = 0;
  std::vector<std::string> file_names;
  std::vector<WordTiming> words;
  std::vector<WordPrediction> predictions;

  Render() = default;
  Render(const Render&) = delete;
  Render& operator=(const Render&) = delete;
  // The folder goes with the object: the moved-from one no longer owns it.
  Render(Render&& other) noexcept
      : folder(std::move(other.folder)),
        owns_folder(std::exchange(other.owns_folder, false)),
        emotion(std::move(other.emotion)),
        text(std::move(other.text)),
        timing(std::move(other.timing)),
        timeline(std::move(other.timeline)),
        trajectory(std::move(other.trajectory)),
        velocity(std::move(other.velocity)),
        times(std::move(other.times)),
        joint_names(std::move(other.joint_names)),
        fps(other.fps),
        frames(other.frames),
        file_names(std::move(other.file_names)),
        words(std::move(other.words)),
        predictions(std::move(other.predictions)) {}
  Render& operator=(Render&&) = delete;
  ~Render() { Close(); }

  void Close() {
    if (!owns_folder) return;
    std::error_code ec;
    fs::remove_all(folder, ec);
    owns_folder = false;
  }
};

// What the job gives back, before it becomes Python objects (on the worker thread, without the GIL).
struct JobResult {
  pipeline::RenderOutputs out;
  pipeline::PreparedInputs prepared;
  nlohmann::json timeline;
};

std::string MakeTemporaryFolder() {
  std::string pattern = (fs::temp_directory_path() / "gesture-render-XXXXXX").string();
  if (::mkdtemp(pattern.data()) == nullptr)
    throw Error("io.write", "cannot create a temporary folder", {.file = pattern});
  return pattern;
}

py::array_t<double> Matrix(const std::vector<std::vector<double>>& rows, size_t columns) {
  py::array_t<double> out({rows.size(), columns});
  auto cells = out.mutable_unchecked<2>();
  for (size_t i = 0; i < rows.size(); ++i)
    for (size_t j = 0; j < columns; ++j) cells(i, j) = rows[i][j];
  return out;
}

py::dict Files(const Render& r) {
  py::dict out;
  for (const std::string& name : r.file_names) out[py::str(name)] = (fs::path(r.folder) / name).string();
  return out;
}

std::string Repr(const Render& r) {
  const py::dict summary = r.timing["summary"];
  auto count = [&](const char* key) { return py::str(summary[key]).cast<std::string>(); };
  return "<gesture.Render " + r.emotion + ": " + count("gestures") + " gestures (" + count("tight") + " tight, " +
         count("lenient") + " lenient, " + count("miss") + " miss), " + std::to_string(r.joint_names.size()) +
         " joints x " + std::to_string(py::len(r.times)) + " samples at " +
         py::repr(py::float_(r.fps)).cast<std::string>() + " fps, " + r.folder + (r.owns_folder ? " (temporary)" : "") +
         ">";
}

struct RenderArgs {
  pipeline::RenderJob job;
  std::pair<int, int> size;
  std::string quality;
  std::string camera;
};

pipeline::RenderJob ToJob(RenderArgs args) {
  pipeline::RenderJob& job = args.job;
  const auto [width, height] = args.size;
  if (width < 16 || height < 16 || width % 2 || height % 2 || width > 9999 || height > 9999)
    ThrowParams("size", "width and height must be even and in [16, 9999], got (" + std::to_string(width) + ", " +
                            std::to_string(height) + ")");
  if (!(job.lead_ms >= -160.0 && job.lead_ms <= 0.0))
    ThrowParams("lead_ms", "the lead must be in [-160, 0] ms, got " + FormatNumber(job.lead_ms));
  job.render.width = width;
  job.render.height = height;
  job.render.camera = args.camera;
  job.render.quality = render::ParseQuality(args.quality);
  // As gesture render sets them: the default scene by its full path, no stroke thumbnails kept.
  if (job.robot.empty()) job.robot = DataPath("robots/haru/scene.xml");
  job.keep_stroke_frames = false;
  return job;
}

// One scene, library, predictor and lag calibration for every render of the interpreter (a sweep over emotions
// in a notebook loads them once); reloaded when their files change, outputs as without it (RenderResources).
const std::shared_ptr<pipeline::RenderResources>& SharedResources() {
  static const auto resources = std::make_shared<pipeline::RenderResources>();
  return resources;
}

Render RunRender(pipeline::RenderJob job, bool owns_folder) {
  job.resources = SharedResources();
  JobResult result;
  try {
    result = RunWithoutGil([&] {
      JobResult r;
      r.prepared = pipeline::PrepareSpeechAndPrediction(job);
      r.out = pipeline::RenderPrepared(job, r.prepared);
      const std::string timeline_path = (fs::path(job.output_dir) / "timeline.json").string();
      r.timeline = ParseJsonText(ReadFile(timeline_path), timeline_path, "report.input");
      return r;
    });
  } catch (...) {
    if (owns_folder) {
      std::error_code ec;
      fs::remove_all(job.output_dir, ec);
    }
    throw;
  }
  Render r;
  r.folder = fs::absolute(job.output_dir).lexically_normal().string();
  r.owns_folder = owns_folder;
  r.emotion = std::string(EmotionName(job.emotion));
  r.text = result.prepared.speech.text;
  r.timing = JsonToPython(report::TimingReportToJson(result.out.report));
  r.timeline = JsonToPython(result.timeline);
  const interchange::JointMotion& motion = result.out.motion;
  r.joint_names = motion.joint_names;
  r.fps = motion.fps;
  r.trajectory = Matrix(motion.position, motion.joint_names.size());
  r.velocity = Matrix(motion.velocity, motion.joint_names.size());
  r.times = py::array_t<double>(motion.time_s.size(), motion.time_s.data());
  r.frames = job.video ? result.out.frames : 0;  // the playback counts its frames with or without pictures
  r.file_names = result.out.files;
  r.words = result.prepared.speech.words;
  r.predictions = result.prepared.predictions;
  return r;
}

}  // namespace

void BindRender(py::module_& module) {
  py::class_<Render>(module, "Render",
                     "One render: its folder of files (what `gesture render -o FOLDER` writes) and its results.\n"
                     "Without an output folder it lives in a temporary folder that close(), a `with` block's end\n"
                     "or the object's deletion removes.")
      .def_readonly("folder", &Render::folder, "The folder its files are in (absolute).")
      .def_readonly("owns_folder", &Render::owns_folder, "True while it holds a temporary folder of its own.")
      .def_readonly("emotion", &Render::emotion, "The emotion it was rendered in (canonical name).")
      .def_readonly("text", &Render::text, "What was spoken (gesture marks removed).")
      .def_readonly("timing", &Render::timing,
                    "The timing report: the dict json.load gives for its timing.json (docs/timing-checks.md).")
      .def_readonly("timeline", &Render::timeline,
                    "The scheduled timeline: the dict of its timeline.json (docs/timeline-format.md).")
      .def_readonly("trajectory", &Render::trajectory,
                    "Joint positions at the video rate: numpy float64, frames x joints (rad, m for prismatic\n"
                    "joints), columns in joint_names order; the motion of trajectory.bvh/.json.")
      .def_readonly("velocity", &Render::velocity, "Joint velocities, the same shape as trajectory (rad/s, m/s).")
      .def_readonly("times", &Render::times, "The time of each trajectory row in seconds from the start (numpy).")
      .def_readonly("joint_names", &Render::joint_names, "The trajectory's columns.")
      .def_readonly("fps", &Render::fps, "The trajectory's (and video's) frame rate.")
      .def_readonly("frames", &Render::frames, "Video frames rendered (0 with video=False).")
      .def_readonly("words", &Render::words, "The spoken words and their timings (gesture.Word).")
      .def_readonly("predictions", &Render::predictions,
                    "The per-word predictions it scheduled, marks applied (gesture.WordPrediction).")
      .def_property_readonly("files", &Files, "The files it wrote, in writing order: {name: path}.")
      .def_property_readonly(
          "passed", [](const Render& r) { return r.timing["summary"]["pass"].cast<bool>(); },
          "timing[\"summary\"][\"pass\"]: every stroke in the lenient band and, with video, the video's check.")
      .def(
          "joint",
          [](const Render& r, const std::string& name) -> py::object {
            for (size_t j = 0; j < r.joint_names.size(); ++j) {
              if (r.joint_names[j] == name)
                return r.trajectory[py::make_tuple(py::slice(py::none(), py::none(), py::none()), j)];
            }
            ThrowParams("name", "the trajectory has no joint '" + name + "'");
          },
          py::arg("name"), "One joint's column of the trajectory (a numpy view).")
      .def("close", &Render::Close, "Removes its temporary folder, if it owns one; the results stay.")
      .def("__enter__", [](py::object self) { return self; })
      .def("__exit__", [](Render& r, const py::args&) { r.Close(); })
      .def("__repr__", &Repr);

  module.def(
      "render",
      [](const std::string& text, const std::string& emotion, const std::optional<py::object>& output,
         const std::string& quality, bool video, const std::optional<py::object>& mapping,
         const std::optional<py::object>& model, const std::optional<py::object>& timings,
         const std::optional<py::object>& audio, std::pair<int, int> size, const std::string& camera, double fps,
         const std::string& voice, int rate_wpm, double lead_ms, bool lag_compensation, bool coarticulate, bool beats,
         const std::optional<py::object>& robot, const std::optional<py::object>& urdf, bool progress) {
        RenderArgs args{.size = size, .quality = quality, .camera = camera};
        pipeline::RenderJob& job = args.job;
        job.text = text;
        job.emotion = ParseEmotion(emotion);
        job.timings_path = PathArgument(timings);
        job.audio_path = PathArgument(audio);
        job.speech.voice = voice;
        job.speech.rate_wpm = rate_wpm;
        job.model = PathArgument(model);
        job.mapping = PathArgument(mapping);
        job.robot = PathArgument(robot);
        job.urdf = PathArgument(urdf);
        job.lead_ms = lead_ms;
        job.lag_compensation = lag_compensation;
        job.coarticulate = coarticulate;
        job.video = video;
        job.beats = beats;
        job.fps = fps;
        job.progress = progress;
        job.output_dir = PathArgument(output);
        pipeline::RenderJob checked = ToJob(std::move(args));
        const bool temporary = checked.output_dir.empty();
        if (temporary) checked.output_dir = MakeTemporaryFolder();
        return RunRender(std::move(checked), temporary);
      },
      py::arg("text") = "", py::arg("emotion") = "neutral", py::arg("output") = py::none(),
      py::arg("quality") = "draft", py::arg("video") = true, py::arg("mapping") = py::none(),
      py::arg("model") = py::none(), py::arg("timings") = py::none(), py::arg("audio") = py::none(),
      py::arg("size") = std::pair<int, int>(640, 480), py::arg("camera") = "three_quarter", py::arg("fps") = 30.0,
      py::arg("voice") = "en-us", py::arg("rate_wpm") = 160, py::arg("lead_ms") = -80.0,
      py::arg("lag_compensation") = true, py::arg("coarticulate") = true, py::arg("beats") = true,
      py::arg("robot") = py::none(), py::arg("urdf") = py::none(), py::arg("progress") = false,
      "The main job, as `gesture render`: speak `text` (or use `timings` + `audio`), predict gestures per word\n"
      "for `emotion`, schedule clips from `mapping` so each stroke lands on its word, play them on the\n"
      "simulated robot, render the video and measure every stroke.\n\n"
      "output: the folder to write (created if missing); None renders into a temporary folder the Render owns.\n"
      "quality: \"draft\" (the default here; the CLI's is review), \"review\" or \"final\". video=False simulates\n"
      "and measures only (no frames: the CLI's --no-video). model: None (models/default.json's), \"baseline\"\n"
      "or a model directory. size: (width, height), even, >= 16. progress=True prints the CLI's progress\n"
      "lines on stderr. The other arguments are the CLI's flags of the same names (--no-lag-compensation is\n"
      "lag_compensation=False). Releases the GIL; Ctrl-C stops it and leaves `output` as it was, as SIGINT\n"
      "does. Raises gesture.Error with the CLI's ids (render.params, speech.*, timings.*, markup.*, ...).");
}

}  // namespace gesture::python
