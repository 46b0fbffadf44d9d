#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <numeric>
#include <random>
#include <thread>

#include "core/error.h"
#include "core/file_util.h"
#include "predictor/model_io.h"
#include "train/metrics.h"
#include "train/torch_allocator.h"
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

// Word examples grouped by sentence: the sentence feature rows and the word feature rows, gathered into
// batches of whole sentences on demand.
struct Examples {
  int sentence_dim = 0, word_dim = 0;
  std::vector<float> sentences;  // [S x sentence_dim]
  std::vector<float> words;      // [W x word_dim]
  std::vector<long> first_word;  // [S + 1]: sentence s has words first_word[s] .. first_word[s + 1] - 1
  std::vector<float> placement;  // [W] 0/1
  std::vector<float> intensity;  // [W]
  long size() const { return static_cast<long>(placement.size()); }
  long sentence_count() const { return static_cast<long>(first_word.size()) - 1; }
  long words_of(long s) const { return first_word[static_cast<size_t>(s) + 1] - first_word[static_cast<size_t>(s)]; }

  void Add(const SentenceFeatures& f, const Sentence& s) {
    if (first_word.empty()) first_word.push_back(0);
    if (f.num_words == 0) return;
    sentences.insert(sentences.end(), f.sentence.begin(), f.sentence.end());
    words.insert(words.end(), f.words.begin(), f.words.end());
    for (int k = 0; k < f.num_words; ++k) {
      placement.push_back(s.placement(static_cast<size_t>(k)) ? 1.0f : 0.0f);
      intensity.push_back(s.intensity[static_cast<size_t>(k)]);
    }
    first_word.push_back(size());
  }

  struct Batch {
    torch::Tensor sentences, words, sentence_of, placement, intensity;
    long word_count = 0;
  };
  // The given sentences: h_s rows [S x sentence_dim], e_n rows [W x word_dim], sentence_of [W] (0..S-1), labels.
  Batch Gather(const long* ids, long count, torch::Device device) const {
    long total = 0;
    for (long i = 0; i < count; ++i) total += words_of(ids[i]);
    Batch b;
    b.word_count = total;
    auto s = torch::empty({count, sentence_dim}, torch::kFloat32);
    auto w = torch::empty({total, word_dim}, torch::kFloat32);
    auto of = torch::empty({total}, torch::kInt64);
    auto y = torch::empty({total}, torch::kFloat32), yi = torch::empty({total}, torch::kFloat32);
    float *sp = s.data_ptr<float>(), *wp = w.data_ptr<float>(), *yp = y.data_ptr<float>(), *yip = yi.data_ptr<float>();
    int64_t* op = of.data_ptr<int64_t>();
    long row = 0;
    for (long i = 0; i < count; ++i) {
      const size_t id = static_cast<size_t>(ids[i]);
      std::copy_n(sentences.data() + id * static_cast<size_t>(sentence_dim), sentence_dim, sp + i * sentence_dim);
      const long first = first_word[id], n = words_of(ids[i]);
      std::copy_n(words.data() + static_cast<size_t>(first) * static_cast<size_t>(word_dim), n * word_dim,
                  wp + row * word_dim);
      for (long k = 0; k < n; ++k, ++row) {
        op[row] = i;
        yp[row] = placement[static_cast<size_t>(first + k)];
        yip[row] = intensity[static_cast<size_t>(first + k)];
      }
    }
    b.sentences = s.to(device);
    b.words = w.to(device);
    b.sentence_of = of.to(device);
    b.placement = y.to(device);
    b.intensity = yi.to(device);
    return b;
  }
};

// Mean loss of a batch, and the placement logits.
std::pair<torch::Tensor, torch::Tensor> Loss(const TorchPerceiver& model, const Examples::Batch& b,
                                             const torch::Tensor& pos_weight, double intensity_weight) {
  auto [placement_logit, intensity_logit] = model.ForwardSentences(b.sentences, b.words, b.sentence_of);
  namespace F = torch::nn::functional;
  auto bce = F::binary_cross_entropy_with_logits(placement_logit, b.placement,
                                                 F::BinaryCrossEntropyWithLogitsFuncOptions().pos_weight(pos_weight));
  auto mse = F::mse_loss(torch::sigmoid(intensity_logit), b.intensity);
  return {bce + intensity_weight * mse, placement_logit};
}

torch::Device ParseDevice(const std::string& name) {
  if (name == "cpu") return torch::kCPU;
  if (name == "cuda") {
    if (!torch::cuda::is_available())
      throw Error("train.device",
                  "cuda: this libtorch has no usable CUDA device (torch::cuda::is_available() "
                  "is false; Debian's libtorch is CPU-only): install a CUDA build of libtorch and "
                  "rebuild with -DGESTURE_WITH_TORCH=ON, or train on the cpu device",
                  {.field = "device"});
    return torch::kCUDA;
  }
  throw Error("train.device", "unknown device '" + name + "': expected cpu or cuda", {.field = "device"});
}

// Positive-class F1 of probability >= threshold.
double PositiveF1(const std::vector<double>& probability, const std::vector<int>& truth, double threshold) {
  long tp = 0, fp = 0, fn = 0;
  for (size_t i = 0; i < truth.size(); ++i) {
    const bool p = probability[i] >= threshold;
    tp += p && truth[i];
    fp += p && !truth[i];
    fn += !p && truth[i];
  }
  return tp ? 2.0 * static_cast<double>(tp) / static_cast<double>(2 * tp + fp + fn) : 0.0;
}

class ProgressBar {
 public:
  ProgressBar(bool enabled, int epochs) : enabled_(enabled), epochs_(epochs) {}
  void Update(int epoch, long done, long total, double loss, double words_per_second, double eta_s,
              bool force = false) {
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

predictor::Matrix TorchForward(const predictor::ArchitectureConfig& arch, const predictor::PerceiverWeights& weights,
                               const predictor::Matrix& inputs) {
  torch::NoGradGuard no_grad;
  TorchPerceiver model(arch, weights);
  return ProbabilityRows(model.Forward(TensorFromMatrix(inputs)));
}

predictor::Matrix TorchForwardSentences(const predictor::ArchitectureConfig& arch,
                                        const predictor::PerceiverWeights& weights, const predictor::Matrix& sentences,
                                        const predictor::Matrix& words, const std::vector<int64_t>& sentence_of) {
  torch::NoGradGuard no_grad;
  TorchPerceiver model(arch, weights);
  return ProbabilityRows(model.ForwardSentences(TensorFromMatrix(sentences), TensorFromMatrix(words),
                                                torch::tensor(sentence_of, torch::kInt64)));
}

GradientComparison CompareTorchKernelGradients(const predictor::ArchitectureConfig& arch,
                                               const predictor::PerceiverWeights& weights,
                                               const predictor::Matrix& sentences, const predictor::Matrix& words,
                                               const std::vector<int64_t>& sentence_of,
                                               const std::vector<float>& placement,
                                               const std::vector<float>& intensity) {
  Examples::Batch b;
  b.sentences = TensorFromMatrix(sentences);
  b.words = TensorFromMatrix(words);
  b.sentence_of = torch::tensor(sentence_of, torch::kInt64);
  b.placement = torch::tensor(placement, torch::kFloat32);
  b.intensity = torch::tensor(intensity, torch::kFloat32);
  b.word_count = words.rows();
  const auto pos_weight = torch::full({1}, 2.0f);
  auto gradients = [&](bool reference) {
    TorchPerceiver model(arch, weights);
    model.UseReferenceOps(reference);
    Loss(model, b, pos_weight, 1.0).first.backward();
    std::vector<torch::Tensor> out;
    for (const auto& p : model.parameters())
      out.push_back(p.grad().defined() ? p.grad().clone() : torch::zeros_like(p));
    return out;
  };
  const auto fast = gradients(false), reference = gradients(true);
  GradientComparison c;
  c.has_dnnl = TorchPerceiver::HasDnnlKernels();
  double diff = 0.0;
  for (size_t i = 0; i < fast.size(); ++i) {
    c.max_gradient = std::max(c.max_gradient, reference[i].abs().max().item<double>());
    diff = std::max(diff, (fast[i] - reference[i]).abs().max().item<double>());
  }
  c.relative_max_difference = c.max_gradient > 0.0 ? diff / c.max_gradient : diff;
  return c;
}

bool TorchCudaAvailable() { return torch::cuda::is_available(); }

double MeasureTrainingThroughput(const predictor::ArchitectureConfig& arch, int batch_words, int batches, int threads,
                                 int words_per_sentence) {
  const ScopedCachingCpuAllocator caching;  // as TrainModel trains
  SetThreads(threads);
  torch::manual_seed(1);
  TorchPerceiver model(arch, TrainingInitialWeights(arch, 1));
  torch::optim::AdamW optimizer(model.parameters(), torch::optim::AdamWOptions(3e-4));
  const int per = std::max(1, words_per_sentence);
  const int sentences = std::max(1, (batch_words + per - 1) / per);
  Examples::Batch b;
  b.sentences = torch::randn({sentences, arch.sentence_dim}) * 0.05;
  b.words = torch::randn({static_cast<int64_t>(sentences) * per, arch.word_dim}) * 0.3;
  b.sentence_of = torch::arange(sentences, torch::kInt64).repeat_interleave(per);
  b.placement = (torch::rand({b.words.size(0)}) > 0.9).to(torch::kFloat32);
  b.intensity = torch::rand({b.words.size(0)});
  b.word_count = b.words.size(0);
  auto pos_weight = torch::full({1}, 1.0f);
  auto step = [&]() {
    optimizer.zero_grad();
    Loss(model, b, pos_weight, 1.0).first.backward();
    optimizer.step();
  };
  step();  // warm-up
  const auto start = Clock::now();
  for (int i = 0; i < batches; ++i) step();
  return static_cast<double>(b.word_count) * batches / Seconds(start);
}

TrainReport TrainModel(const std::vector<Sentence>& train, predictor::ModelConfig config,
                       const FeatureExtractor& features, const std::string& out_dir, const TrainParams& params) {
  const auto& arch = config.architecture;
  arch.Validate();
  if (params.schedule != "cosine" && params.schedule != "constant")
    throw Error("train.params", "unknown learning-rate schedule '" + params.schedule + "': expected cosine or constant",
                {.field = "schedule"});
  const torch::Device device = ParseDevice(params.device);
  // keeps each step's ~0.3 GB of activations mapped between steps (without it: half the CPU time in page faults)
  const ScopedCachingCpuAllocator caching;
  SetThreads(params.threads);
  torch::manual_seed(params.seed);

  // validation split: whole recordings, stratified by emotion (StratifiedValidationRecordings) or by one hash;
  // with too few recordings for either, sentences by hash (a salt distinct from the train/test split)
  if (params.validation_split != "stratified" && params.validation_split != "hash")
    throw Error("train.params",
                "unknown validation split '" + params.validation_split + "': expected stratified or hash",
                {.field = "validation_split"});
  const std::vector<std::string> validation_recordings =
      params.validation_split == "stratified"
          ? StratifiedValidationRecordings(train, params.validation_percent, params.seed)
          : HashedValidationRecordings(train, params.validation_percent, params.seed);
  const bool by_sentence = validation_recordings.empty();
  auto is_validation = [&](const Sentence& s, size_t i) {
    if (params.validation_percent <= 0) return false;
    if (!by_sentence)
      return std::binary_search(validation_recordings.begin(), validation_recordings.end(), s.recording);
    return static_cast<int>(ValidationDraw(params.seed, s.recording + "#" + std::to_string(i)) % 100) <
           params.validation_percent;
  };
  Examples train_set{arch.sentence_dim, arch.word_dim, {}, {}, {0}, {}, {}};
  Examples val_set{arch.sentence_dim, arch.word_dim, {}, {}, {0}, {}, {}};
  for (size_t i = 0; i < train.size(); ++i) {
    const auto& s = train[i];
    (is_validation(s, i) ? val_set : train_set).Add(features.Encode(s), s);
  }
  if (train_set.size() == 0) throw Error("train.data", "no training words");
  if (val_set.size() == 0 && params.validation_percent > 0) throw Error("train.data", "no validation words");

  TrainReport report;
  report.train_words = train_set.size();
  report.validation_words = val_set.size();
  report.device = params.device;
  report.threads = at::get_num_threads();
  const double positives = std::accumulate(train_set.placement.begin(), train_set.placement.end(), 0.0);
  double pos_weight = 1.0;
  if (params.class_weighting) {
    pos_weight = params.pos_weight > 0.0
                     ? params.pos_weight
                     : (positives > 0 ? (static_cast<double>(train_set.size()) - positives) / positives : 1.0);
    pos_weight = std::min(pos_weight, params.max_pos_weight);
  }
  report.pos_weight = pos_weight;
  report.positive_classes = params.positive_classes;
  report.validation_split = by_sentence ? "sentences" : params.validation_split;
  const auto pos_weight_t = torch::full({1}, static_cast<float>(pos_weight)).to(device);

  TorchPerceiver model(arch,
                       TrainingInitialWeights(arch, params.seed,
                                              {.attention_logit = params.init_attention_logit,
                                               .value_gain = params.init_value_gain,
                                               .word_share = params.init_word_share}),
                       device);
  torch::optim::AdamW optimizer(model.parameters(),
                                torch::optim::AdamWOptions(params.learning_rate).weight_decay(params.weight_decay));

  std::mt19937_64 rng(params.seed);
  std::vector<long> order(static_cast<size_t>(train_set.sentence_count()));
  std::iota(order.begin(), order.end(), 0L);
  const long per_epoch = params.max_words_per_epoch > 0 ? std::min(params.max_words_per_epoch, train_set.size())
                                                        : train_set.size();
  // the schedule: warm-up over the first steps (at most a tenth of the run's estimated steps), then cosine over
  // the run's words (batches are whole sentences, so their count per epoch varies; words do not)
  const double words_per_sentence = static_cast<double>(train_set.size()) /
                                    static_cast<double>(train_set.sentence_count());
  const double words_per_batch =
      std::max(words_per_sentence, std::floor(params.batch_words / words_per_sentence) * words_per_sentence);
  const long estimated_steps =
      std::max(1L, static_cast<long>(static_cast<double>(per_epoch) * params.epochs / words_per_batch));
  const long warmup = std::min<long>(params.warmup_steps, estimated_steps / 10);
  const double total_words = static_cast<double>(per_epoch) * params.epochs;
  long warmup_words = 0;                             // words trained when the warm-up ended
  auto learning_rate = [&](long step, long words) {  // step 0-based, words trained before it
    if (warmup > 0 && step < warmup) {
      warmup_words = words;
      return params.learning_rate * static_cast<double>(step + 1) / static_cast<double>(warmup);
    }
    if (params.schedule != "cosine") return params.learning_rate;
    const double progress = std::clamp(
        static_cast<double>(words - warmup_words) / std::max(1.0, total_words - static_cast<double>(warmup_words)), 0.0,
        1.0);
    return params.learning_rate *
           (params.min_lr_fraction + (1.0 - params.min_lr_fraction) * 0.5 * (1.0 + std::cos(M_PI * progress)));
  };

  ProgressBar bar(params.progress, params.epochs);
  std::vector<torch::Tensor> best = model.Snapshot();
  std::vector<double> best_probability;
  std::vector<int> val_truth(val_set.placement.begin(), val_set.placement.end());
  double best_loss = std::numeric_limits<double>::infinity();
  int since_best = 0;
  const auto start = Clock::now();
  long words_trained = 0, step = 0;
  double train_seconds = 0.0, lr = 0.0;
  for (int epoch = 1; epoch <= params.epochs; ++epoch) {
    std::shuffle(order.begin(), order.end(), rng);
    const auto epoch_start = Clock::now();
    double loss_sum = 0.0;
    long done = 0;
    for (size_t next = 0; next < order.size() && done < per_epoch;) {
      // whole sentences up to batch_words words (at least one), within the epoch's cap
      size_t end = next;
      long words = 0;
      while (end < order.size() && (end == next || words + train_set.words_of(order[end]) <= params.batch_words) &&
             done + words < per_epoch)
        words += train_set.words_of(order[end++]);
      const auto batch = train_set.Gather(order.data() + next, static_cast<long>(end - next), device);
      next = end;
      lr = learning_rate(step, words_trained + done);
      for (auto& group : optimizer.param_groups()) static_cast<torch::optim::AdamWOptions&>(group.options()).lr(lr);
      optimizer.zero_grad();
      auto loss = Loss(model, batch, pos_weight_t, params.intensity_weight).first;
      loss.backward();
      if (params.gradient_clip > 0.0) torch::nn::utils::clip_grad_norm_(model.parameters(), params.gradient_clip);
      optimizer.step();
      ++step;
      loss_sum += loss.item<double>() * static_cast<double>(batch.word_count);
      done += batch.word_count;
      const double elapsed = Seconds(epoch_start);
      const double wps = static_cast<double>(done) / std::max(elapsed, 1e-9);
      const double eta =
          (static_cast<double>(per_epoch - done) + static_cast<double>(per_epoch) * (params.epochs - epoch)) / wps;
      bar.Update(epoch, done, per_epoch, loss_sum / static_cast<double>(done), wps, eta);
    }
    const double epoch_train_seconds = Seconds(epoch_start);
    train_seconds += epoch_train_seconds;
    words_trained += done;
    // validation loss and probabilities
    double val_sum = 0.0;
    std::vector<double> probability;
    probability.reserve(static_cast<size_t>(val_set.size()));
    {
      torch::NoGradGuard no_grad;
      for (long s = 0; s < val_set.sentence_count();) {
        std::vector<long> ids;
        long words = 0;
        for (; s < val_set.sentence_count() && words < 256; ++s) {
          ids.push_back(s);
          words += val_set.words_of(s);
        }
        const auto batch = val_set.Gather(ids.data(), static_cast<long>(ids.size()), device);
        auto [loss, logit] = Loss(model, batch, pos_weight_t, params.intensity_weight);
        val_sum += loss.item<double>() * static_cast<double>(batch.word_count);
        auto p = torch::sigmoid(logit).to(torch::kCPU).to(torch::kFloat64).contiguous();
        probability.insert(probability.end(), p.data_ptr<double>(), p.data_ptr<double>() + p.numel());
      }
    }
    EpochRecord rec;
    rec.epoch = epoch;
    rec.train_loss = loss_sum / static_cast<double>(std::max(done, 1L));
    rec.validation_loss = val_set.size() ? val_sum / static_cast<double>(val_set.size()) : rec.train_loss;
    rec.validation_f1 = val_set.size() ? PositiveF1(probability, val_truth, 0.5) : 0.0;
    rec.learning_rate = lr;
    rec.seconds = Seconds(epoch_start);
    rec.words_per_second = static_cast<double>(done) / epoch_train_seconds;
    report.history.push_back(rec);
    char line[240];
    std::snprintf(
        line, sizeof line,
        "epoch %d/%d  train loss %.4f  validation loss %.4f  validation F1 %.3f  lr %.2g  %.0f words/s  %.1f s%s",
        epoch, params.epochs, rec.train_loss, rec.validation_loss, rec.validation_f1, lr, rec.words_per_second,
        rec.seconds, rec.validation_loss < best_loss ? "  (best)" : "");
    bar.Line(line);
    if (rec.validation_loss < best_loss) {
      best_loss = rec.validation_loss;
      best = model.Snapshot();
      best_probability = std::move(probability);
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
  report.steps = step;
  report.best_validation_loss = best_loss;
  report.words_per_second = static_cast<double>(words_trained) / std::max(train_seconds, 1e-9);
  if (!best_probability.empty()) {
    const auto choice = ChoosePlacementThreshold(best_probability, val_truth);
    report.placement_threshold = choice.threshold;
    report.validation_f1_at_half = choice.f1_at_half;
    report.validation_f1_at_threshold = choice.f1;
    report.validation_predicted_rate = choice.predicted_rate;
    report.validation_label_rate = choice.label_rate;
    char line[200];
    std::snprintf(line, sizeof line, "placement threshold %.4g (validation F1 %.3f; %.3f at 0.5)", choice.threshold,
                  choice.f1, choice.f1_at_half);
    bar.Line(line);
  }
  config.placement_threshold = report.placement_threshold;
  config.trained = true;
  predictor::SaveModelDirectory(out_dir, config, model.ExportWeights());
  WriteFileAtomic(out_dir + "/train_report.json", report.ToJson().dump(2) + "\n");
  return report;
}

}  // namespace gesture::train
