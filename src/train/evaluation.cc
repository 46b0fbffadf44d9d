#include "train/evaluation.h"

#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>

#include "core/error.h"
#include "core/file_util.h"
#include "core/json_util.h"
#include "predictor/lexical_baseline.h"

namespace gesture::train {

void WordScores::Add(const Sentence& s, const std::vector<double>& intensity, const std::vector<int>& placement) {
  for (size_t i = 0; i < s.intensity.size(); ++i) {
    truth_placement.push_back(s.placement(i) ? 1 : 0);
    truth_intensity.push_back(s.intensity[i]);
    predicted_placement.push_back(placement[i]);
    predicted_intensity.push_back(intensity[i]);
  }
}

EvalResult WordScores::Score(std::string name) const {
  return {std::move(name), ClassificationMetrics::Compute(truth_placement, predicted_placement),
          RegressionMetrics::Compute(truth_intensity, predicted_intensity)};
}

double EvalResult::predicted_positive_rate() const {
  return placement.count == 0 ? 0.0
                              : static_cast<double>(placement.true_positive + placement.false_positive) /
                                    static_cast<double>(placement.count);
}

double EvalResult::label_positive_rate() const {
  return placement.count == 0 ? 0.0
                              : static_cast<double>(placement.true_positive + placement.false_negative) /
                                    static_cast<double>(placement.count);
}

EvalResult EvaluatePredictor(predictor::Predictor& predictor, const std::vector<Sentence>& test, std::string name,
                             std::optional<double> threshold) {
  WordScores scores;
  std::vector<double> intensity;
  std::vector<int> placement;
  for (const auto& s : test) {
    const auto out = predictor.Predict(s.text, s.emotion);
    if (out.size() != s.intensity.size())
      throw Error("eval.words", predictor.name() + " returned " + std::to_string(out.size()) + " words for '" + s.text +
                                    "' (" + s.recording + "), expected " + std::to_string(s.intensity.size()));
    intensity.clear();
    placement.clear();
    for (const auto& p : out) {
      intensity.push_back(p.intensity);
      placement.push_back((threshold ? p.placement_probability >= *threshold : p.placement) ? 1 : 0);
    }
    scores.Add(s, intensity, placement);
  }
  return scores.Score(std::move(name));
}

EvalResult EvaluateMajority(const std::vector<Sentence>& train, const std::vector<Sentence>& test) {
  long positive = 0, total = 0;
  double sum = 0.0;
  for (const auto& s : train)
    for (size_t i = 0; i < s.intensity.size(); ++i) {
      positive += s.placement(i) ? 1 : 0;
      sum += s.intensity[i];
      ++total;
    }
  const int majority = 2 * positive > total ? 1 : 0;
  const double mean = total ? sum / static_cast<double>(total) : 0.0;
  WordScores scores;
  for (const auto& s : test)
    scores.Add(s, std::vector<double>(s.intensity.size(), mean), std::vector<int>(s.intensity.size(), majority));
  return scores.Score("majority class");
}

nlohmann::json PredictionsTemplate(const std::vector<Sentence>& test) {
  nlohmann::json sentences = nlohmann::json::array();
  for (const auto& s : test) {
    nlohmann::json words = nlohmann::json::array();
    for (const auto& w : s.words) words.push_back(w);
    sentences.push_back({{"recording", s.recording},
                         {"emotion", std::string(EmotionName(s.emotion))},
                         {"text", s.text},
                         {"words", words},
                         {"intensity", std::vector<std::nullptr_t>(s.words.size(), nullptr)}});
  }
  return {{"format", "gesture-word-intensities"}, {"version", 1}, {"sentences", sentences}};
}

EvalResult EvaluatePredictionsFile(const std::string& path, const std::vector<Sentence>& test, std::string name) {
  const auto json = ParseJsonText(ReadFile(path), path, "eval.predictions");
  if (!json.is_object() || !json.contains("sentences") || !json["sentences"].is_array())
    throw Error("eval.predictions", "expected a JSON object with a \"sentences\" array", {.file = path});
  // key: recording + '\n' + text; entries without a recording match any recording by text
  std::multimap<std::string, std::vector<double>> by_recording, by_text;
  const auto& entries = json["sentences"];
  for (size_t i = 0; i < entries.size(); ++i) {
    const auto& e = entries[i];
    const std::string field = "sentences[" + std::to_string(i) + "]";
    if (!e.is_object() || !e.contains("text") || !e["text"].is_string() || !e.contains("intensity") ||
        !e["intensity"].is_array())
      throw Error("eval.predictions", "each entry needs \"text\" (string) and \"intensity\" (array of numbers)",
                  {.file = path, .field = field});
    std::vector<double> values;
    for (size_t k = 0; k < e["intensity"].size(); ++k) {
      const auto& v = e["intensity"][k];
      if (!v.is_number() || v.get<double>() < 0.0 || v.get<double>() > 1.0)
        throw Error("eval.predictions", "intensity must be a number in 0..1",
                    {.file = path, .field = field + ".intensity[" + std::to_string(k) + "]"});
      values.push_back(v.get<double>());
    }
    const std::string text = e["text"].get<std::string>();
    if (e.contains("recording") && e["recording"].is_string())
      by_recording.emplace(e["recording"].get<std::string>() + "\n" + text, std::move(values));
    else by_text.emplace(text, std::move(values));
  }
  WordScores scores;
  for (const auto& s : test) {
    std::vector<double> values;
    auto it = by_recording.find(s.recording + "\n" + s.text);
    if (it != by_recording.end()) {
      values = std::move(it->second);
      by_recording.erase(it);  // repeated sentences in one recording take entries in order
    } else if (auto jt = by_text.find(s.text); jt != by_text.end()) {
      values = jt->second;
    } else {
      throw Error("eval.predictions_missing",
                  "no prediction for test sentence '" + s.text + "' of recording " + s.recording +
                      " (write a template with: gesture eval --data ROOT --write-template FILE)",
                  {.file = path});
    }
    if (values.size() != s.intensity.size())
      throw Error("eval.predictions",
                  "sentence '" + s.text + "' has " + std::to_string(s.intensity.size()) + " words but " +
                      std::to_string(values.size()) + " intensities",
                  {.file = path});
    std::vector<int> placement;
    for (double v : values) placement.push_back(v > 0.5 ? 1 : 0);
    scores.Add(s, values, placement);
  }
  return scores.Score(name.empty() ? "predictions " + path : std::move(name));
}

std::string MarkdownTable(const std::vector<EvalResult>& rows) {
  std::string out =
      "| predictor | acc | macro P | macro R | macro F1 | weighted P | weighted R | weighted F1 | pos P | pos R | "
      "pos F1 | predicted + | labels + | MAE | MSE | RMSE | R2 | Pearson | Spearman |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  char buf[64];
  auto pct = [&](double v) {
    std::snprintf(buf, sizeof buf, " %.2f |", 100.0 * v);
    return std::string(buf);
  };
  auto num = [&](double v) {
    std::snprintf(buf, sizeof buf, " %.3f |", v);
    return std::string(buf);
  };
  for (const auto& r : rows) {
    const auto& p = r.placement;
    out += "| " + r.name + " |" + pct(p.accuracy) + pct(p.macro.precision) + pct(p.macro.recall) + pct(p.macro.f1) +
           pct(p.weighted.precision) + pct(p.weighted.recall) + pct(p.weighted.f1) + pct(p.positive.precision) +
           pct(p.positive.recall) + pct(p.positive.f1) + pct(r.predicted_positive_rate()) +
           pct(r.label_positive_rate()) + num(r.intensity.mae) + num(r.intensity.mse) + num(r.intensity.rmse) +
           num(r.intensity.r2) + num(r.intensity.pearson) + num(r.intensity.spearman) + "\n";
  }
  return out;
}

nlohmann::json ToJson(const EvalResult& r) {
  return {{"name", r.name},
          {"placement", ToJson(r.placement)},
          {"predicted_positive_rate", r.predicted_positive_rate()},
          {"label_positive_rate", r.label_positive_rate()},
          {"intensity", ToJson(r.intensity)}};
}

std::vector<Sentence> SampleSentences(const std::vector<Sentence>& sentences, int max_sentences) {
  if (max_sentences <= 0 || sentences.size() <= static_cast<size_t>(max_sentences)) return sentences;
  std::vector<Sentence> sample;
  const size_t step = sentences.size() / static_cast<size_t>(max_sentences);
  for (size_t i = 0; i < sentences.size() && static_cast<int>(sample.size()) < max_sentences; i += step)
    sample.push_back(sentences[i]);
  return sample;
}

Beat2Dataset LoadEvalDataset(const std::string& root, const EvalParams& params) {
  Beat2Dataset data = LoadBeat2Dataset(root, params.dataset);
  if (params.max_sentences > 0 && data.test.size() > static_cast<size_t>(params.max_sentences)) {
    data.test = SampleSentences(data.test, params.max_sentences);
    data.test_stats = ComputeStats(data.test);
  }
  return data;
}

std::vector<EvalResult> EvaluateAtStoredThreshold(predictor::Predictor& predictor, const std::vector<Sentence>& test) {
  const auto threshold = predictor.placement_threshold();
  if (!threshold || *threshold == 0.5) return {EvaluatePredictor(predictor, test, predictor.name())};
  char label[64];
  std::snprintf(label, sizeof label, " @ %.3g (stored)", *threshold);
  return {EvaluatePredictor(predictor, test, predictor.name() + label),
          EvaluatePredictor(predictor, test, predictor.name() + " @ 0.5", 0.5)};
}

std::vector<EvalResult> Evaluate(const Beat2Dataset& data, const EvalParams& params, std::ostream& log) {
  if (data.test.empty()) throw Error("eval.data", "the test split of " + data.root + " is empty", {.file = data.root});
  std::vector<EvalResult> rows;
  if (!params.model.empty()) {
    auto predictor = predictor::LoadPredictor(params.model);
    if (!predictor->meaningful()) log << "warning: " << predictor->name() << " is an UNTRAINED model\n";
    for (EvalResult& row : EvaluateAtStoredThreshold(*predictor, data.test)) rows.push_back(std::move(row));
  }
  if (params.baselines) {
    rows.push_back(EvaluateMajority(data.train, data.test));
    auto lexical = predictor::MakeLexicalBaseline();
    rows.push_back(EvaluatePredictor(*lexical, data.test, "lexical baseline"));
  }
  for (const auto& path : params.predictions) rows.push_back(EvaluatePredictionsFile(path, data.test));
  return rows;
}

nlohmann::json EvalReportToJson(const Beat2Dataset& data, const std::vector<EvalResult>& rows) {
  nlohmann::json out = {{"data", data.root},
                        {"test",
                         {{"recordings", data.test_stats.recordings},
                          {"sentences", data.test_stats.sentences},
                          {"words", data.test_stats.words},
                          {"positive_words", data.test_stats.positive_words}}},
                        {"results", nlohmann::json::array()}};
  for (const auto& r : rows) out["results"].push_back(ToJson(r));
  return out;
}

}  // namespace gesture::train
