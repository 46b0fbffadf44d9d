// The `gesture` module: its docstring, version, the emotions, gesture.Error, and each area's bindings.
#include <pybind11/stl.h>

#include "core/emotion.h"
#include "core/paths.h"
#include "python/python_util.h"

namespace py = pybind11;

PYBIND11_MODULE(gesture, module) {
  using namespace gesture::python;
  module.doc() =
      "The gesture testbed from Python: predict gestures per word, speak, render on the simulated robot, and "
      "check stroke timing.\n\n"
      "The same modules as the `gesture` command line, without a subprocess: results come back as Python\n"
      "objects (the timing report as the dict of timing.json, trajectories as numpy arrays), errors as\n"
      "gesture.Error with the CLI's ids. Long calls release the GIL and stop cleanly on Ctrl-C.\n\n"
      "    import gesture\n"
      "    r = gesture.render(\"The huge wave crashed on the tiny boat.\", \"surprise\", video=False)\n"
      "    [(g[\"word\"], g[\"delta_ms\"]) for g in r.timing[\"gestures\"]]\n\n"
      "docs/python.md has the whole API and a notebook-style example.";
  module.attr("__version__") = GESTURE_VERSION;
  py::tuple emotions(gesture::kAllEmotions.size());
  for (size_t i = 0; i < gesture::kAllEmotions.size(); ++i)
    emotions[i] = py::str(std::string(gesture::EmotionName(gesture::kAllEmotions[i])));
  module.attr("EMOTIONS") = emotions;
  module.def(
      "data_root", [] { return gesture::DataRoot(); },
      "The folder robots/, animations/ and models/ are read from: $GESTURE_ROOT if set, else the checkout the\n"
      "module was built from.");
  RegisterError(module);
  BindPredict(module);
  BindSpeech(module);
  BindLibrary(module);
  BindCheck(module);
#ifdef GESTURE_HAVE_RENDER
  BindRender(module);
#endif
}
