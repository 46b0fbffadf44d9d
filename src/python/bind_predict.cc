// gesture.predict (one text or a batch) and WordPrediction: what `gesture predict` computes, as objects.
#include <pybind11/stl.h>

#include <filesystem>
#include <map>
#include <memory>
#include <mutex>

#include "animation/library.h"
#include "core/emotion.h"
#include "core/interrupt.h"
#include "core/types.h"
#include "predictor/predictor.h"
#include "python/python_util.h"
#include "schedule/overrides.h"
#include "text/markup.h"
#include "text/words.h"

namespace gesture::python {
namespace {

// A loaded predictor, kept for the next call with the same model: loading the Perceiver's word vectors takes
// longer than predicting. Predict is not thread-safe, so each has its own lock.
struct CachedPredictor {
  std::mutex mutex;
  std::unique_ptr<predictor::Predictor> predictor;
};

std::shared_ptr<CachedPredictor> PredictorFor(const std::string& spec) {
  // A model directory by its absolute path, so a later chdir does not pick another cached model.
  std::string key = spec;
  if (!spec.empty() && spec != "baseline" && spec != "lexical") {
    std::error_code ec;
    const std::filesystem::path absolute = std::filesystem::absolute(spec, ec);
    if (!ec) key = absolute.lexically_normal().string();
  }
  static std::mutex cache_mutex;
  static std::map<std::string, std::shared_ptr<CachedPredictor>> cache;
  const std::lock_guard<std::mutex> lock(cache_mutex);
  if (auto found = cache.find(key); found != cache.end()) return found->second;
  auto entry = std::make_shared<CachedPredictor>();
  entry->predictor = predictor::LoadPredictor(spec);
  cache.emplace(key, entry);
  return entry;
}

// `gesture predict` for one text: the marks removed (and applied), one prediction per word.
std::vector<WordPrediction> PredictOne(CachedPredictor& cached, const std::string& text, Emotion emotion,
                                       const std::string& mapping, const std::string& field) {
  const text::MarkedText marked = text::ParseMarkup(text, {.source = field});
  if (text::SplitWords(marked.text).empty())
    throw Error("predict.text", "text has no words to predict (a word is a run of letters or digits)",
                {.field = field});
  std::vector<WordPrediction> predictions;
  {
    const std::lock_guard<std::mutex> lock(cached.mutex);
    predictions = cached.predictor->Predict(marked.text, emotion);
  }
  if (marked.overrides.empty()) return predictions;
  // The library gives the bins' intensities and checks clip= and bin= names, as gesture predict does.
  const animation::Library library = animation::LoadLibrary({.index_path = mapping});
  return schedule::ApplyOverrides(std::move(predictions), marked.overrides, emotion, library);
}

std::string PredictionRepr(const WordPrediction& p) {
  return "WordPrediction(word=" + py::repr(py::str(p.word)).cast<std::string>() +
         ", index=" + std::to_string(p.word_index) + ", placement=" + (p.placement ? "True" : "False") +
         ", probability=" + py::repr(py::float_(p.placement_probability)).cast<std::string>() +
         ", intensity=" + py::repr(py::float_(p.intensity)).cast<std::string>() + ")";
}

}  // namespace

void BindPredict(py::module_& module) {
  py::class_<WordPrediction>(module, "WordPrediction",
                             "The predictor's answer for one word: whether an iconic gesture goes there and how "
                             "intensely.")
      .def_readonly("word", &WordPrediction::word, "The word as written in the text.")
      .def_readonly("index", &WordPrediction::word_index, "Its position among the text's words, from 0.")
      .def_readonly("placement", &WordPrediction::placement,
                    "True when a gesture is placed on the word (probability >= the model's threshold, or the "
                    "baseline's rule; a gesture mark overrides it).")
      .def_readonly("probability", &WordPrediction::placement_probability, "P(iconic gesture on this word), 0..1.")
      .def_readonly("intensity", &WordPrediction::intensity, "The predicted gesture intensity, 0..1.")
      .def(
          "to_dict",
          [](const WordPrediction& p) {
            py::dict out;
            out["word"] = p.word;
            out["index"] = p.word_index;
            out["placement"] = p.placement;
            out["probability"] = p.placement_probability;
            out["intensity"] = p.intensity;
            return out;
          },
          "The fields as a dict (a row for pandas.DataFrame).")
      .def("__repr__", &PredictionRepr)
      .def("__eq__", [](const WordPrediction& a, const WordPrediction& b) {
        return a.word == b.word && a.word_index == b.word_index && a.placement == b.placement &&
               a.placement_probability == b.placement_probability && a.intensity == b.intensity;
      });

  module.def(
      "predict",
      [](const std::string& text, const std::string& emotion, const std::optional<py::object>& model,
         const std::optional<py::object>& mapping) {
        const Emotion parsed = ParseEmotion(emotion);
        const std::string spec = PathArgument(model);
        const std::string library = PathArgument(mapping);
        return RunWithoutGil([&] { return PredictOne(*PredictorFor(spec), text, parsed, library, "text"); });
      },
      py::arg("text"), py::arg("emotion") = "neutral", py::arg("model") = py::none(), py::arg("mapping") = py::none(),
      "Predicts, for every word of `text`, whether the robot makes an iconic gesture there and how intensely.\n\n"
      "`emotion` is one of gesture.EMOTIONS (\"happiness\" is joy). `model`: None for the default predictor\n"
      "(what models/default.json names), \"baseline\" for the lexical baseline, or a model directory. The text\n"
      "may carry gesture marks (docs/markup.md); they are removed and applied, with `mapping` (default\n"
      "animations/library.json) giving the bins of clip= and bin= marks. Loaded models are kept for the next\n"
      "call. Raises gesture.Error: emotion.unknown, predict.text (no words), markup.*, the model's errors.");
  module.def(
      "predict",
      [](const std::vector<std::string>& texts, const std::string& emotion, const std::optional<py::object>& model,
         const std::optional<py::object>& mapping) {
        const Emotion parsed = ParseEmotion(emotion);
        const std::string spec = PathArgument(model);
        const std::string library = PathArgument(mapping);
        return RunWithoutGil([&] {
          const std::shared_ptr<CachedPredictor> cached = PredictorFor(spec);
          std::vector<std::vector<WordPrediction>> out;
          for (size_t i = 0; i < texts.size(); ++i) {
            ThrowIfInterrupted();  // Ctrl-C between texts
            out.push_back(PredictOne(*cached, texts[i], parsed, library, "texts[" + std::to_string(i) + "]"));
          }
          return out;
        });
      },
      py::arg("texts"), py::arg("emotion") = "neutral", py::arg("model") = py::none(),
      py::arg("mapping") = py::none(),
      "The batch form: one list of predictions per text of `texts`, in order, with one model load. Errors name\n"
      "the text as the field \"texts[i]\".");
  module.def(
      "model_name",
      [](const std::optional<py::object>& model) {
        const std::string spec = PathArgument(model);
        return RunWithoutGil([&] { return PredictorFor(spec)->predictor->name(); });
      },
      py::arg("model") = py::none(),
      "The predictor `model` selects, as prediction.json names it: \"lexical-baseline\" or \"perceiver DIR\".");
}

}  // namespace gesture::python
