// gesture.Library, Clip, LintReport and gesture.lint_library: loading, listing and linting a mapping (an animation
// library index and its clips), as `gesture lint --mapping` and the scheduler see it.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "animation/library.h"
#include "animation/robot_limits.h"
#include "core/emotion.h"
#include "core/paths.h"
#include "python/python_util.h"

namespace gesture::python {
namespace {

using animation::ClipPtr;

struct Library {
  std::shared_ptr<const animation::Library> library;
  std::string urdf;  // "" = the default robot's
};

struct LintReport {
  animation::LibraryReport report;
  std::string index;
};

std::string IndexPath(const std::string& path) { return path.empty() ? DataPath("animations/library.json") : path; }
std::string UrdfPath(const std::string& path) { return path.empty() ? DataPath("robots/haru/haru.urdf") : path; }

LintReport Lint(const std::string& index, const std::string& urdf) {
  return {.report = animation::LintLibrary(IndexPath(index), animation::LoadRobotLimits(UrdfPath(urdf))),
          .index = IndexPath(index)};
}

py::list Errors(const std::vector<Error>& errors) {
  py::list out;
  for (const Error& e : errors) out.append(ToPythonError(e));
  return out;
}

// Each time, seconds from the clip's start: one row of track values.
py::array_t<double> Sample(const animation::Clip& clip, const std::vector<double>& times) {
  const size_t joints = clip.tracks().size();
  py::array_t<double> out({times.size(), joints});
  auto rows = out.mutable_unchecked<2>();
  animation::ClipSample sample;
  for (size_t i = 0; i < times.size(); ++i) {
    clip.Sample(times[i], sample);
    for (size_t j = 0; j < joints; ++j) rows(i, j) = sample.values[j];
  }
  return out;
}

// pybind11 holds a clip as std::shared_ptr<Clip>; the bindings only read it.
std::shared_ptr<animation::Clip> Held(const ClipPtr& clip) { return std::const_pointer_cast<animation::Clip>(clip); }

py::list ClipList(const std::vector<ClipPtr>& clips) {
  py::list out;
  for (const ClipPtr& clip : clips) out.append(Held(clip));
  return out;
}

}  // namespace

void BindLibrary(py::module_& module) {
  // Clips are shared with the library that loaded them (a std::shared_ptr<const Clip> each).
  py::class_<animation::Clip, std::shared_ptr<animation::Clip>>(module, "Clip",
                                                                "One animation clip of a library (docs/animation-format.md).")
      .def_property_readonly("name", &animation::Clip::name, "Its name, as the library index lists it.")
      .def_property_readonly("source", &animation::Clip::source, "The file it was loaded from.")
      .def_property_readonly("duration_s", &animation::Clip::duration_s, "Its length in seconds.")
      .def_property_readonly("loop", &animation::Clip::loop, "True for the looping idle clip.")
      .def_property_readonly("stroke_joint", &animation::Clip::stroke_joint,
                             "The joint whose extremum is the stroke.")
      .def_property_readonly("emotion", [](const animation::Clip& c) { return c.metadata().emotion; },
                             "The emotion it was made for (\"\" for idle).")
      .def_property_readonly("intensity_bin", [](const animation::Clip& c) { return c.metadata().intensity_bin; },
                             "The intensity bin it was made for (\"\" for idle).")
      .def_property_readonly(
          "sync",
          [](const animation::Clip& c) {
            py::dict out;
            out["start"] = c.sync().start;
            out["ready"] = c.sync().ready;
            out["stroke"] = c.sync().stroke;
            out["relax"] = c.sync().relax;
            out["end"] = c.sync().end;
            return out;
          },
          "Its BML sync points in seconds from its start: start, ready, stroke, relax, end.")
      .def_property_readonly(
          "joints",
          [](const animation::Clip& c) {
            std::vector<std::string> out;
            for (const animation::Track& t : c.tracks()) out.push_back(t.joint);
            return out;
          },
          "The joints it moves, in the order of sample()'s columns.")
      .def("sample", &Sample, py::arg("times"),
           "The joint values (rad, or m for prismatic joints) at each of `times` (seconds from the clip's start):\n"
           "a numpy array len(times) x len(joints), interpolated as the player does.")
      .def("__repr__", [](const animation::Clip& c) {
        return "<gesture.Clip " + c.name() + " " + py::repr(py::float_(c.duration_s())).cast<std::string>() +
               " s, stroke at " + py::repr(py::float_(c.sync().stroke)).cast<std::string>() + " s on " +
               c.stroke_joint() + ">";
      });

  py::class_<LintReport>(module, "LintReport", "Every problem of a library index and its clips (gesture lint).")
      .def_readonly("index", &LintReport::index, "The library index that was checked.")
      .def_property_readonly("ok", [](const LintReport& r) { return r.report.issues.empty(); },
                             "True when there is no issue.")
      .def_property_readonly("issues", [](const LintReport& r) { return Errors(r.report.issues); },
                             "The problems, as gesture.Error objects (not raised), in index order.")
      .def_property_readonly("notes", [](const LintReport& r) { return Errors(r.report.notes); },
                             "Remarks that are not problems (library.single_variant, library.no_beats), as\n"
                             "gesture.Error objects.")
      .def_property_readonly("clip_count", [](const LintReport& r) { return r.report.clip_count; },
                             "Distinct clips that were read.")
      .def_property_readonly("entry_count", [](const LintReport& r) { return r.report.entry_count; },
                             "(emotion, bin) entries.")
      .def_property_readonly("clip_files", [](const LintReport& r) { return r.report.clip_files; },
                             "Every clip file the index names, valid or not.")
      .def("__bool__", [](const LintReport& r) { return r.report.issues.empty(); })
      .def("__repr__", [](const LintReport& r) {
        return "<gesture.LintReport " + r.index + ": " + std::to_string(r.report.issues.size()) + " issues, " +
               std::to_string(r.report.notes.size()) + " notes, " + std::to_string(r.report.clip_count) + " clips>";
      });

  module.def(
      "lint_library",
      [](const std::optional<py::object>& path, const std::optional<py::object>& urdf) {
        const std::string index = PathArgument(path);
        const std::string robot = PathArgument(urdf);
        return RunWithoutGil([&] { return Lint(index, robot); });
      },
      py::arg("path") = py::none(), py::arg("urdf") = py::none(),
      "Checks a library index and every clip it names against the robot's URDF limits, collecting every\n"
      "problem instead of stopping at the first (gesture lint --mapping PATH). `path`: None for\n"
      "animations/library.json; `urdf`: None for robots/haru/haru.urdf. Raises gesture.Error only for an\n"
      "unreadable URDF (robot.*); the library's problems are the report's issues.");

  py::class_<Library>(module, "Library",
                      "An animation library (mapping): intensity bins, clips per emotion x bin, the idle clip.")
      .def(py::init([](const std::optional<py::object>& path, const std::optional<py::object>& urdf) {
             const std::string index = PathArgument(path);
             const std::string robot = PathArgument(urdf);
             return RunWithoutGil([&] {
               return Library{.library = std::make_shared<const animation::Library>(
                                  animation::LoadLibrary({.index_path = index, .urdf_path = robot})),
                              .urdf = robot};
             });
           }),
           py::arg("path") = py::none(), py::arg("urdf") = py::none(),
           "Loads and validates a library index and its clips against the robot's URDF (None: the shipped\n"
           "animations/library.json and robots/haru/haru.urdf). Raises gesture.Error at the first problem\n"
           "(library.*, clip.*); lint_library() lists them all.")
      .def_property_readonly("name", [](const Library& l) { return l.library->name(); }, "The library's name.")
      .def_property_readonly("source", [](const Library& l) { return l.library->source(); }, "Its index file.")
      .def_property_readonly(
          "bins",
          [](const Library& l) {
            std::vector<std::tuple<std::string, double, double>> out;
            for (const animation::IntensityBin& b : l.library->bins()) out.emplace_back(b.name, b.min, b.max);
            return out;
          },
          "The intensity bins as (name, min, max): intensities in [min, max) fall in a bin, the last takes 1.")
      .def_property_readonly("clips", [](const Library& l) { return ClipList(l.library->all_clips()); },
                             "Every distinct clip, idle first, then in index order.")
      .def_property_readonly("idle", [](const Library& l) { return Held(l.library->idle()); }, "The looping idle clip.")
      .def(
          "clip",
          [](const Library& l, const std::string& name) {
            for (const ClipPtr& clip : l.library->all_clips())
              if (clip->name() == name) return Held(clip);
            throw Error("library.value", "the library has no clip '" + name + "'", {.field = "name"});
          },
          py::arg("name"), "The clip named `name`. Raises gesture.Error library.value when there is none.")
      .def(
          "clips_for",
          [](const Library& l, const std::string& emotion, const std::string& bin) {
            return ClipList(l.library->ClipsFor(ParseEmotion(emotion), bin));
          },
          py::arg("emotion"), py::arg("bin"),
          "The clips of one emotion x bin, in variant order. Raises gesture.Error for an unknown emotion or bin.")
      .def(
          "bin_for", [](const Library& l, double intensity) { return l.library->BinFor(intensity).name; },
          py::arg("intensity"), "The name of the bin an intensity (clamped to [0, 1]) falls in.")
      .def(
          "choose",
          [](const Library& l, const std::string& emotion, double intensity, int word_index,
             const std::string& previous_clip) {
            return Held(l.library->ChooseVariant(ParseEmotion(emotion), l.library->BinFor(intensity).name,
                                                 word_index, previous_clip));
          },
          py::arg("emotion"), py::arg("intensity"), py::arg("word_index") = 0, py::arg("previous_clip") = "",
          "The clip the scheduler plays for a gesture of this emotion and intensity on word `word_index`, after\n"
          "a gesture that played `previous_clip` (docs/animation-format.md, \"Variant choice\").")
      .def(
          "entries",
          [](const Library& l) {
            py::list rows;
            for (const Emotion emotion : kAllEmotions) {
              for (const animation::IntensityBin& bin : l.library->bins()) {
                for (const ClipPtr& clip : l.library->ClipsFor(emotion, bin.name)) {
                  py::dict row;
                  row["emotion"] = std::string(EmotionName(emotion));
                  row["bin"] = bin.name;
                  row["clip"] = clip->name();
                  row["duration_s"] = clip->duration_s();
                  row["stroke_s"] = clip->sync().stroke;
                  row["stroke_joint"] = clip->stroke_joint();
                  rows.append(row);
                }
              }
            }
            return rows;
          },
          "One dict per (emotion, bin, clip), emotions in gesture.EMOTIONS order: rows for pandas.DataFrame.")
      .def(
          "lint",
          [](const Library& l) {
            const std::string index = l.library->source();
            return RunWithoutGil([&] { return Lint(index, l.urdf); });
          },
          "lint_library() of this library's index and URDF.")
      .def("__repr__", [](const Library& l) {
        return "<gesture.Library " + l.library->name() + " (" + l.library->source() + "): " +
               std::to_string(l.library->all_clips().size()) + " clips, " +
               std::to_string(l.library->bins().size()) + " bins>";
      });
}

}  // namespace gesture::python
