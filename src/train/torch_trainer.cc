#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "core/error.h"
#include "core/file_util.h"
#include "predictor/model_io.h"
#include "train/torch_model.h"
#include "train/trainer.h"

namespace gesture::train {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }

std::string Duration(double s) {
  char buf[32];
  if (s >= 3600) std::snprintf(buf, sizeof buf, "%dh%02dm", static_cast<int>(s / 3600), static_cast<int>(s / 60) % 60);
  else std::snprintf(buf, sizeof buf, "%dm%02ds", static_cast<int>(s / 60), static_cast<int>(s) % 60);
  return buf;
}

void SetThreads(int threads) {
  const int n = threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  at::set_num_threads(n);
}

// Word examples: the sentence feature row and the word feature row, gathered into batches on demand.
struct Examples {
  int sentence_dim = 0, word_dim = 0;
  std::vector<float> sentences;   // [S x sentence_dim]
  std::vector<float> words;       // [W x word_dim]
  std::vector<int> sentence_of;   // [W]
  std::vector<float> placement;   // [W] 0/1
  std::vector<float> intensity;   // [W]
  long size() const { return static_cast<long>(sentence_of.size()); }

  void Add(const SentenceFeatures& f, const Sentence& s) {
    const int index = static_cast<int>(sentences.size() / static_cast<size_t>(sentence_dim));
    sentences.insert(sentences.end(), f.sentence.begin(), f.sentence.end());
    words.insert(words.end(), f.words.begin(), f.words.end());
    for (int k = 0; k < f.num_words; ++k) {
      sentence_of.push_back(index);
      placement.push_back(s.placement(static_cast<size_t>(k)) ? 1.0f : 0.0f);
      intensity.push_back(s.intensity[static_cast<size_t>(k)]);
    }
  }

  // Rows p_n = (h_s, e_n) of the given examples.
  void Gather(const long* ids, long count, torch::Tensor& x, torch::Tensor& y, torch::Tensor& yi) const {
    const int m = sentence_dim + word_dim;
    x = torch::empty({count, m}, torch::kFloat32);
    y = torch::empty({count}, torch::kFloat32);
    yi = torch::empty({count}, torch::kFloat32);
    float* xp = x.data_ptr<float>();
    for (long i = 0; i < count; ++i) {
      const long w = ids[i];
      const float* s = sentences.data() + static_cast<size_t>(sentence_of[static_cast<size_t>(w)]) * sentence_dim;
      std::copy(s, s + sentence_dim, xp + i * m);
      const float* e = words.data() + static_cast<size_t>(w) * word_dim;
      std::copy(e, e + word_dim, xp + i * m + sentence_dim);
      y.data_ptr<float>()[i] = placement[static_cast<size_t>(w)];
      yi.data_ptr<float>()[i] = intensity[static_cast<size_t>(w)];
    }
  }
};

torch::Tensor Loss(const TorchPerceiver& model, const torch::Tensor& x, const torch::Tensor& y, const torch::Tensor& yi,
                   const torch::Tensor& pos_weight, double intensity_weight) {
  auto [placement_logit, intensity_logit] = model.Forward(x);
  namespace F = torch::nn::functional;
  auto bce = F::binary_cross_entropy_with_logits(placement_logit, y,
                                                 F::BinaryCrossEntropyWithLogitsFuncOptions().pos_weight(pos_weight));
  auto mse = F::mse_loss(torch::sigmoid(intensity_logit), yi);
  return bce + intensity_weight * mse;
}

class ProgressBar {
 public:
  ProgressBar(bool enabled, int epochs) : enabled_(enabled), epochs_(epochs) {}
  void Update(int epoch, long done, long total, double loss, double words_per_second, double eta_s, bool force = false) {
    if (!enabled_) return;
    if (!force && Seconds(last_) < 0.5) return;
    last_ = Clock::now();
    const int width = 30;
    const int filled = total ? static_cast<int>(width * done / total) : width;
    std::string bar(static_cast<size_t>(filled), '#');
    bar.resize(width, '.');
    std::fprintf(stderr, "\r[%s] epoch %d/%d %3d%%  loss %.4f  %.0f words/s  ETA %s   ", bar.c_str(), epoch, epochs_,
                 total ? static_cast<int>(100 * done / total) : 100, loss, words_per_second, Duration(eta_s).c_str());
    std::fflush(stderr);
  }
  void Line(const std::string& text) {
    if (!enabled_) return;
    std::fprintf(stderr, "\r%s\n", text.c_str());
  }

 private:
  bool enabled_;
  int epochs_;
  Clock::time_point last_ = Clock::now() - std::chrono::seconds(1);
};

}  // namespace

nlohmann::json TrainReport::ToJson() const {
  nlohmann::json h = nlohmann::json::array();
  for (const auto& e : history)
    h.push_back({{"epoch", e.epoch},
                 {"train_loss", e.train_loss},
                 {"validation_loss", e.validation_loss},
                 {"seconds", e.seconds},
                 {"words_per_second", e.words_per_second}});
  return {{"best_epoch", best_epoch},         {"best_validation_loss", best_validation_loss},
          {"pos_weight", pos_weight},         {"train_words", train_words},
          {"validation_words", validation_words}, {"words_per_second", words_per_second},
          {"history", h}};
}

predictor::Matrix TorchForward(const predictor::ArchitectureConfig& arch, const predictor::PerceiverWeights& weights,
                               const predictor::Matrix& inputs) {
  torch::NoGradGuard no_grad;
  TorchPerceiver model(arch, weights);
  auto x = torch::from_blob(const_cast<float*>(inputs.data()), {inputs.rows(), inputs.cols()}, torch::kFloat32).clone();
  auto [p, i] = model.Forward(x);
  p = torch::sigmoid(p).contiguous();
  i = torch::sigmoid(i).contiguous();
  predictor::Matrix out(inputs.rows(), 2);
  for (Eigen::Index r = 0; r < inputs.rows(); ++r) {
    out(r, 0) = p.data_ptr<float>()[r];
    out(r, 1) = i.data_ptr<float>()[r];
  }
  return out;
}

double MeasureTrainingThroughput(const predictor::ArchitectureConfig& arch, int batch_words, int batches, int threads) {
  SetThreads(threads);
  torch::manual_seed(1);
  TorchPerceiver model(arch, predictor::RandomWeights(arch, 1));
  torch::optim::AdamW optimizer(model.parameters(), torch::optim::AdamWOptions(3e-4));
  auto x = torch::randn({batch_words, arch.input_tokens()}) * 0.1;
  auto y = (torch::rand({batch_words}) > 0.9).to(torch::kFloat32);
  auto yi = torch::rand({batch_words});
  auto pos_weight = torch::full({1}, 5.0f);
  auto step = [&]() {
    optimizer.zero_grad();
    Loss(model, x, y, yi, pos_weight, 1.0).backward();
    optimizer.step();
  };
  step();  // warm-up
  const auto start = Clock::now();
  for (int b = 0; b < batches; ++b) step();
  return static_cast<double>(batch_words) * batches / Seconds(start);
}

TrainReport TrainModel(const std::vector<Sentence>& train, predictor::ModelConfig config,
                       const FeatureExtractor& features, const std::string& out_dir, const TrainParams& params) {
  const auto& arch = config.architecture;
  arch.Validate();
  SetThreads(params.threads);
  torch::manual_seed(params.seed);

  // validation split: by recording (hash with a salt distinct from the train/test split)
  auto is_validation = [&](const std::string& key) {
    return static_cast<int>(Fnv1a64("validation:" + std::to_string(params.seed) + ":" + key) % 100) <
           params.validation_percent;
  };
  Examples train_set{arch.sentence_dim, arch.word_dim}, val_set{arch.sentence_dim, arch.word_dim};
  bool by_sentence = false;
  {
    bool any_val = false, any_train = false;
    for (const auto& s : train) (is_validation(s.recording) ? any_val : any_train) = true;
    by_sentence = !(any_val && any_train);  // too few recordings: hold out sentences instead
  }
  for (size_t i = 0; i < train.size(); ++i) {
    const auto& s = train[i];
    const bool val = params.validation_percent > 0 &&
                     is_validation(by_sentence ? s.recording + "#" + std::to_string(i) : s.recording);
    (val ? val_set : train_set).Add(features.Encode(s), s);
  }
  if (train_set.size() == 0) throw Error("train.data", "no training words");
  if (val_set.size() == 0 && params.validation_percent > 0) throw Error("train.data", "no validation words");

  TrainReport report;
  report.train_words = train_set.size();
  report.validation_words = val_set.size();
  const double positives = std::accumulate(train_set.placement.begin(), train_set.placement.end(), 0.0);
  double pos_weight = 1.0;
  if (params.class_weighting) {
    pos_weight = params.pos_weight > 0.0 ? params.pos_weight
                                         : (positives > 0 ? (static_cast<double>(train_set.size()) - positives) / positives : 1.0);
    pos_weight = std::min(pos_weight, params.max_pos_weight);
  }
  report.pos_weight = pos_weight;
  const auto pos_weight_t = torch::full({1}, static_cast<float>(pos_weight));

  TorchPerceiver model(arch, predictor::RandomWeights(arch, params.seed));
  torch::optim::AdamW optimizer(
      model.parameters(), torch::optim::AdamWOptions(params.learning_rate).weight_decay(params.weight_decay));

  std::mt19937_64 rng(params.seed);
  std::vector<long> order(static_cast<size_t>(train_set.size()));
  std::iota(order.begin(), order.end(), 0L);
  const long per_epoch = params.max_words_per_epoch > 0 ? std::min(params.max_words_per_epoch, train_set.size())
                                                        : train_set.size();
  ProgressBar bar(params.progress, params.epochs);
  std::vector<torch::Tensor> best = model.Snapshot();
  double best_loss = std::numeric_limits<double>::infinity();
  int since_best = 0;
  const auto start = Clock::now();
  long words_trained = 0;
  double train_seconds = 0.0;
  torch::Tensor x, y, yi;
  for (int epoch = 1; epoch <= params.epochs; ++epoch) {
    std::shuffle(order.begin(), order.end(), rng);
    const auto epoch_start = Clock::now();
    double loss_sum = 0.0;
    long done = 0;
    for (long b = 0; b < per_epoch; b += params.batch_words) {
      const long count = std::min<long>(params.batch_words, per_epoch - b);
      train_set.Gather(order.data() + b, count, x, y, yi);
      optimizer.zero_grad();
      auto loss = Loss(model, x, y, yi, pos_weight_t, params.intensity_weight);
      loss.backward();
      optimizer.step();
      loss_sum += loss.item<double>() * static_cast<double>(count);
      done += count;
      const double elapsed = Seconds(epoch_start);
      const double wps = static_cast<double>(done) / std::max(elapsed, 1e-9);
      const double eta = (static_cast<double>(per_epoch - done) + static_cast<double>(per_epoch) * (params.epochs - epoch)) / wps;
      bar.Update(epoch, done, per_epoch, loss_sum / static_cast<double>(done), wps, eta);
    }
    const double epoch_train_seconds = Seconds(epoch_start);
    train_seconds += epoch_train_seconds;
    words_trained += done;
    // validation loss
    double val_sum = 0.0;
    {
      torch::NoGradGuard no_grad;
      std::vector<long> ids(static_cast<size_t>(val_set.size()));
      std::iota(ids.begin(), ids.end(), 0L);
      for (long b = 0; b < val_set.size(); b += 256) {
        const long count = std::min<long>(256, val_set.size() - b);
        val_set.Gather(ids.data() + b, count, x, y, yi);
        val_sum += Loss(model, x, y, yi, pos_weight_t, params.intensity_weight).item<double>() * static_cast<double>(count);
      }
    }
    EpochRecord rec;
    rec.epoch = epoch;
    rec.train_loss = loss_sum / static_cast<double>(std::max(done, 1L));
    rec.validation_loss = val_set.size() ? val_sum / static_cast<double>(val_set.size()) : rec.train_loss;
    rec.seconds = Seconds(epoch_start);
    rec.words_per_second = static_cast<double>(done) / epoch_train_seconds;
    report.history.push_back(rec);
    char line[200];
    std::snprintf(line, sizeof line, "epoch %d/%d  train loss %.4f  validation loss %.4f  %.0f words/s  %.1f s%s", epoch,
                  params.epochs, rec.train_loss, rec.validation_loss, rec.words_per_second, rec.seconds,
                  rec.validation_loss < best_loss ? "  (best)" : "");
    bar.Line(line);
    if (rec.validation_loss < best_loss) {
      best_loss = rec.validation_loss;
      best = model.Snapshot();
      report.best_epoch = epoch;
      since_best = 0;
    } else if (++since_best >= params.patience) {
      bar.Line("early stopping: no validation improvement for " + std::to_string(params.patience) + " epochs");
      break;
    }
    if (params.max_seconds > 0.0 && Seconds(start) > params.max_seconds) {
      bar.Line("stopping: time budget of " + std::to_string(static_cast<int>(params.max_seconds)) + " s used");
      break;
    }
  }
  model.Restore(best);
  report.best_validation_loss = best_loss;
  report.words_per_second = static_cast<double>(words_trained) / std::max(train_seconds, 1e-9);
  config.trained = true;
  predictor::SaveModelDirectory(out_dir, config, model.ExportWeights());
  WriteFileAtomic(out_dir + "/train_report.json", report.ToJson().dump(2) + "\n");
  return report;
}

}  // namespace gesture::train
