// Latency of the BERT sentence encoder with the all-MiniLM-L6-v2 shape (6 layers, hidden 384, 12 heads,
// intermediate 1536, vocabulary 30522) on random weights, one thread.
//   cmake -B build -DGESTURE_BUILD_BENCHMARKS=ON [-DGESTURE_PREDICTOR_ARCH_FLAGS=-march=native]
//   build/tests/bert/bert_bench
// BM_Encode/N: the model on N token ids ([CLS] + pieces + [SEP]; a 40-word sentence is 42 ids when every word
// is one piece, about 54 at all-MiniLM-L6-v2's ~1.3 pieces per English word). BM_Tokenize: WordPiece of a
// 40-word sentence. BM_Sentence: both, through BertSentenceEncoder::Encode (what the predictor calls).
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <random>
#include <sstream>

#include "bert/bert_encoder.h"

namespace {

using namespace gesture::bert;

const BertConfig& MiniLmConfig() {
  static const BertConfig config;  // defaults: all-MiniLM-L6-v2
  return config;
}

const BertModel& Model() {
  static const BertModel model(MiniLmConfig(), RandomBertWeights(MiniLmConfig(), 1));
  return model;
}

// 40 words, some needing several pieces, over a vocabulary of the real size (the words, their pieces, filler).
const char* kSentence =
    "When the little robot finally understood what the children wanted, it raised both arms, turned slowly "
    "toward the window and pointed at the enormous balloon drifting above the rooftops of the sleepy town today";

WordPieceTokenizer Tokenizer() {
  std::vector<std::string> vocab = {"[PAD]", "[UNK]", "[CLS]", "[SEP]", "[MASK]", ",", "."};
  std::istringstream words(
      "when the little robot finally under ##stood what children want ##ed it raise ##d both arms turn slow "
      "##ly toward window and point at en ##orm ##ous ball ##oon drift ##ing above roof ##tops of sleep ##y "
      "town today");
  for (std::string w; words >> w;) vocab.push_back(w);
  for (int i = static_cast<int>(vocab.size()); i < MiniLmConfig().vocab_size; ++i)
    vocab.push_back("w" + std::to_string(i));
  return WordPieceTokenizer(vocab, {});
}

void BM_Encode(benchmark::State& state) {
  Eigen::setNbThreads(1);
  const int n = static_cast<int>(state.range(0));
  std::mt19937 rng(3);
  std::vector<int> ids(static_cast<size_t>(n));
  for (int& id : ids) id = static_cast<int>(rng() % static_cast<unsigned>(MiniLmConfig().vocab_size));
  std::vector<float> out(384);
  const BertModel& model = Model();  // built before the timed loop
  for (auto _ : state) {
    model.Encode(ids, out);
    benchmark::DoNotOptimize(out.data());
  }
  const auto& c = MiniLmConfig();
  const double per_token = 2.0 * c.num_hidden_layers *
                           (4.0 * c.hidden_size * c.hidden_size + 2.0 * c.hidden_size * c.intermediate_size);
  const double attention = 2.0 * c.num_hidden_layers * 2.0 * n * n * c.hidden_size;
  state.counters["GFLOP"] = (per_token * n + attention) / 1e9;
  state.counters["GFLOPs"] =
      benchmark::Counter((per_token * n + attention) / 1e9, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_Encode)->Arg(42)->Arg(54)->Unit(benchmark::kMillisecond);

void BM_Tokenize(benchmark::State& state) {
  const WordPieceTokenizer tokenizer = Tokenizer();
  size_t n = 0;
  for (auto _ : state) {
    auto ids = tokenizer.Encode(kSentence, 256);
    n = ids.size();
    benchmark::DoNotOptimize(ids.data());
  }
  state.counters["tokens"] = static_cast<double>(n);
}
BENCHMARK(BM_Tokenize)->Unit(benchmark::kMicrosecond);

void BM_Sentence(benchmark::State& state) {
  Eigen::setNbThreads(1);
  static const BertSentenceEncoder encoder(Model(), Tokenizer(), 256);  // built before the timed loop
  std::vector<float> out(384);
  for (auto _ : state) {
    encoder.Encode(kSentence, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["tokens"] = static_cast<double>(encoder.TokenIds(kSentence).size());
}
BENCHMARK(BM_Sentence)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
