#include "bert/bert_model.h"

#include <unsupported/Eigen/SpecialFunctions>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <random>

#include "core/error.h"
#include "core/file_util.h"
#include "core/json_util.h"

namespace gesture::bert {
namespace {

using nlohmann::json;
using RowMajorMap = Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;

[[noreturn]] void Fail(const std::string& file, const std::string& field, const std::string& message) {
  throw Error("bert.config", message, {.file = file, .field = field});
}

void ReadInt(const json& j, const char* key, const std::string& file, int& out, bool required) {
  auto it = j.find(key);
  if (it == j.end()) {
    if (required) Fail(file, key, "missing (a BERT config.json has it)");
    return;
  }
  if (!it->is_number_integer()) Fail(file, key, "expected an integer");
  out = it->get<int>();
}

// In-place LayerNorm of every column (biased variance, as torch.nn.LayerNorm).
void LayerNormColumns(Eigen::Ref<Eigen::MatrixXf> x, const Eigen::VectorXf& weight, const Eigen::VectorXf& bias,
                      float eps) {
  const float inv_n = 1.0f / static_cast<float>(x.rows());
  for (Eigen::Index t = 0; t < x.cols(); ++t) {
    auto col = x.col(t);
    const float mean = col.sum() * inv_n;
    col.array() -= mean;
    const float var = col.squaredNorm() * inv_n;
    col = (col.array() * (1.0f / std::sqrt(var + eps)) * weight.array() + bias.array()).matrix();
  }
}

class TensorReader {
 public:
  TensorReader(const tensor::TensorMap& tensors, std::string prefix, const std::string& file)
      : tensors_(tensors), prefix_(std::move(prefix)), file_(file) {}

  const tensor::Tensor& Get(const std::string& name, const std::vector<int64_t>& shape) const {
    const std::string full = prefix_ + name;
    auto it = tensors_.find(full);
    if (it == tensors_.end())
      throw Error("bert.missing_tensor", "tensor '" + full + "' (shape " + tensor::ShapeString(shape) + ") is missing",
                  {.file = file_, .field = full});
    if (it->second.shape != shape)
      throw Error("bert.shape",
                  "tensor '" + full + "' has shape " + tensor::ShapeString(it->second.shape) + ", expected " +
                      tensor::ShapeString(shape),
                  {.file = file_, .field = full});
    for (size_t i = 0; i < it->second.values.size(); ++i)
      if (!std::isfinite(it->second.values[i]))
        throw Error("bert.nonfinite", "tensor '" + full + "' has a NaN or infinity at flat index " + std::to_string(i),
                    {.file = file_, .field = full});
    return it->second;
  }
  // A PyTorch Linear weight [out, in] as an Eigen [out x in] matrix.
  Eigen::MatrixXf Matrix(const std::string& name, int64_t out, int64_t in) const {
    return RowMajorMap(Get(name, {out, in}).values.data(), out, in);
  }
  // An embedding table [count, H] as [H x count] (column per entry: the same memory order).
  Eigen::MatrixXf Columns(const std::string& name, int64_t count, int64_t h) const {
    return Eigen::Map<const Eigen::MatrixXf>(Get(name, {count, h}).values.data(), h, count);
  }
  Eigen::VectorXf Vector(const std::string& name, int64_t n) const {
    return Eigen::Map<const Eigen::VectorXf>(Get(name, {n}).values.data(), n);
  }

 private:
  const tensor::TensorMap& tensors_;
  std::string prefix_;
  const std::string& file_;
};

std::string LayerName(size_t l, const char* rest) { return "encoder.layer." + std::to_string(l) + "." + rest; }

}  // namespace

void BertConfig::Validate(const std::string& file) const {
  auto positive = [&](int v, const char* name) {
    if (v < 1) Fail(file, name, "must be >= 1, got " + std::to_string(v));
  };
  positive(vocab_size, "vocab_size");
  positive(hidden_size, "hidden_size");
  positive(num_hidden_layers, "num_hidden_layers");
  positive(num_attention_heads, "num_attention_heads");
  positive(intermediate_size, "intermediate_size");
  positive(max_position_embeddings, "max_position_embeddings");
  positive(type_vocab_size, "type_vocab_size");
  if (hidden_size % num_attention_heads != 0)
    Fail(file, "num_attention_heads",
         "hidden_size " + std::to_string(hidden_size) + " is not divisible by num_attention_heads " +
             std::to_string(num_attention_heads));
  if (max_position_embeddings < 2) Fail(file, "max_position_embeddings", "must be >= 2 ([CLS] and [SEP])");
  if (!(layer_norm_eps > 0.0)) Fail(file, "layer_norm_eps", "must be > 0");
}

BertConfig ParseBertConfig(const json& j, const std::string& file) {
  if (!j.is_object()) Fail(file, "", "config must be a JSON object");
  BertConfig c;
  if (auto it = j.find("model_type"); it != j.end() && (!it->is_string() || it->get<std::string>() != "bert"))
    Fail(file, "model_type", "expected \"bert\" (the MiniLM sentence-transformers are BERT models)");
  if (auto it = j.find("hidden_act"); it != j.end() && (!it->is_string() || it->get<std::string>() != "gelu"))
    Fail(file, "hidden_act", "expected \"gelu\" (the exact erf GELU); other activations are not implemented");
  if (auto it = j.find("position_embedding_type");
      it != j.end() && (!it->is_string() || it->get<std::string>() != "absolute"))
    Fail(file, "position_embedding_type", "expected \"absolute\"");
  ReadInt(j, "vocab_size", file, c.vocab_size, true);
  ReadInt(j, "hidden_size", file, c.hidden_size, true);
  ReadInt(j, "num_hidden_layers", file, c.num_hidden_layers, true);
  ReadInt(j, "num_attention_heads", file, c.num_attention_heads, true);
  ReadInt(j, "intermediate_size", file, c.intermediate_size, true);
  ReadInt(j, "max_position_embeddings", file, c.max_position_embeddings, true);
  ReadInt(j, "type_vocab_size", file, c.type_vocab_size, false);
  if (auto it = j.find("layer_norm_eps"); it != j.end()) {
    if (!it->is_number()) Fail(file, "layer_norm_eps", "expected a number");
    c.layer_norm_eps = it->get<double>();
  }
  c.Validate(file);
  return c;
}

BertConfig LoadBertConfig(const std::string& path) {
  const json j = ParseJsonText(ReadFile(path), path, "bert.config");
  return ParseBertConfig(j, path);
}

BertWeights BertWeightsFromTensors(const tensor::TensorMap& tensors, const BertConfig& c, const std::string& file) {
  const std::string word = "embeddings.word_embeddings.weight";
  const std::string prefix = tensors.count(word) == 0 && tensors.count("bert." + word) ? "bert." : "";
  const TensorReader r(tensors, prefix, file);
  const int64_t h = c.hidden_size, inter = c.intermediate_size;
  BertWeights w;
  w.word = r.Columns(word, c.vocab_size, h);
  w.position = r.Columns("embeddings.position_embeddings.weight", c.max_position_embeddings, h);
  w.token_type = r.Columns("embeddings.token_type_embeddings.weight", c.type_vocab_size, h);
  w.embed_norm_weight = r.Vector("embeddings.LayerNorm.weight", h);
  w.embed_norm_bias = r.Vector("embeddings.LayerNorm.bias", h);
  for (size_t l = 0; l < static_cast<size_t>(c.num_hidden_layers); ++l) {
    BertLayerWeights L;
    L.qkv.resize(3 * h, h);
    L.qkv_bias.resize(3 * h);
    const char* parts[3] = {"attention.self.query", "attention.self.key", "attention.self.value"};
    for (int p = 0; p < 3; ++p) {
      L.qkv.middleRows(p * h, h) = r.Matrix(LayerName(l, parts[p]) + ".weight", h, h);
      L.qkv_bias.segment(p * h, h) = r.Vector(LayerName(l, parts[p]) + ".bias", h);
    }
    L.attn_out = r.Matrix(LayerName(l, "attention.output.dense.weight"), h, h);
    L.attn_out_bias = r.Vector(LayerName(l, "attention.output.dense.bias"), h);
    L.attn_norm_weight = r.Vector(LayerName(l, "attention.output.LayerNorm.weight"), h);
    L.attn_norm_bias = r.Vector(LayerName(l, "attention.output.LayerNorm.bias"), h);
    L.ffn_in = r.Matrix(LayerName(l, "intermediate.dense.weight"), inter, h);
    L.ffn_in_bias = r.Vector(LayerName(l, "intermediate.dense.bias"), inter);
    L.ffn_out = r.Matrix(LayerName(l, "output.dense.weight"), h, inter);
    L.ffn_out_bias = r.Vector(LayerName(l, "output.dense.bias"), h);
    L.out_norm_weight = r.Vector(LayerName(l, "output.LayerNorm.weight"), h);
    L.out_norm_bias = r.Vector(LayerName(l, "output.LayerNorm.bias"), h);
    w.layers.push_back(std::move(L));
  }
  return w;
}

tensor::TensorMap BertWeightsToTensors(const BertWeights& w, const BertConfig& c) {
  tensor::TensorMap out;
  const int64_t h = c.hidden_size;
  auto columns = [&](const std::string& name, const Eigen::MatrixXf& m) {  // [H x n] -> [n, H]
    out[name] = {.shape = {m.cols(), m.rows()}, .values = std::vector<float>(m.data(), m.data() + m.size())};
  };
  auto matrix = [&](const std::string& name, const Eigen::MatrixXf& m) {  // [out x in] -> [out, in] row-major
    const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rm = m;
    out[name] = {.shape = {m.rows(), m.cols()}, .values = std::vector<float>(rm.data(), rm.data() + rm.size())};
  };
  auto vector = [&](const std::string& name, const Eigen::VectorXf& v) {
    out[name] = {.shape = {v.size()}, .values = std::vector<float>(v.data(), v.data() + v.size())};
  };
  columns("embeddings.word_embeddings.weight", w.word);
  columns("embeddings.position_embeddings.weight", w.position);
  columns("embeddings.token_type_embeddings.weight", w.token_type);
  vector("embeddings.LayerNorm.weight", w.embed_norm_weight);
  vector("embeddings.LayerNorm.bias", w.embed_norm_bias);
  for (size_t l = 0; l < w.layers.size(); ++l) {
    const auto& L = w.layers[l];
    const char* parts[3] = {"attention.self.query", "attention.self.key", "attention.self.value"};
    for (int p = 0; p < 3; ++p) {
      matrix(LayerName(l, parts[p]) + ".weight", L.qkv.middleRows(p * h, h));
      vector(LayerName(l, parts[p]) + ".bias", L.qkv_bias.segment(p * h, h));
    }
    matrix(LayerName(l, "attention.output.dense.weight"), L.attn_out);
    vector(LayerName(l, "attention.output.dense.bias"), L.attn_out_bias);
    vector(LayerName(l, "attention.output.LayerNorm.weight"), L.attn_norm_weight);
    vector(LayerName(l, "attention.output.LayerNorm.bias"), L.attn_norm_bias);
    matrix(LayerName(l, "intermediate.dense.weight"), L.ffn_in);
    vector(LayerName(l, "intermediate.dense.bias"), L.ffn_in_bias);
    matrix(LayerName(l, "output.dense.weight"), L.ffn_out);
    vector(LayerName(l, "output.dense.bias"), L.ffn_out_bias);
    vector(LayerName(l, "output.LayerNorm.weight"), L.out_norm_weight);
    vector(LayerName(l, "output.LayerNorm.bias"), L.out_norm_bias);
  }
  return out;
}

BertWeights RandomBertWeights(const BertConfig& c, uint64_t seed, float scale) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  auto matrix = [&](int rows, int cols) {
    Eigen::MatrixXf m(rows, cols);
    for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = scale * normal(rng);
    return m;
  };
  auto vector = [&](int n, float base) {
    Eigen::VectorXf v(n);
    for (Eigen::Index i = 0; i < n; ++i) v[i] = base + 0.1f * normal(rng);
    return v;
  };
  const int h = c.hidden_size, inter = c.intermediate_size;
  BertWeights w;
  w.word = matrix(h, c.vocab_size);
  w.position = matrix(h, c.max_position_embeddings);
  w.token_type = matrix(h, c.type_vocab_size);
  w.embed_norm_weight = vector(h, 1.0f);
  w.embed_norm_bias = vector(h, 0.0f);
  for (int l = 0; l < c.num_hidden_layers; ++l) {
    BertLayerWeights L;
    L.qkv = matrix(3 * h, h);
    L.qkv_bias = vector(3 * h, 0.0f);
    L.attn_out = matrix(h, h);
    L.attn_out_bias = vector(h, 0.0f);
    L.attn_norm_weight = vector(h, 1.0f);
    L.attn_norm_bias = vector(h, 0.0f);
    L.ffn_in = matrix(inter, h);
    L.ffn_in_bias = vector(inter, 0.0f);
    L.ffn_out = matrix(h, inter);
    L.ffn_out_bias = vector(h, 0.0f);
    L.out_norm_weight = vector(h, 1.0f);
    L.out_norm_bias = vector(h, 0.0f);
    w.layers.push_back(std::move(L));
  }
  return w;
}

BertModel::BertModel(BertConfig config, BertWeights weights) : config_(config), weights_(std::move(weights)) {
  config_.Validate();
  const auto h = config_.hidden_size;
  if (weights_.word.rows() != h || weights_.word.cols() != config_.vocab_size ||
      weights_.position.cols() != config_.max_position_embeddings ||
      static_cast<int>(weights_.layers.size()) != config_.num_hidden_layers)
    throw Error("bert.config", "weights do not match the config's shapes");
  for (BertLayerWeights& L : weights_.layers) {
    packed_.push_back({PackedLinear(L.qkv, L.qkv_bias), PackedLinear(L.attn_out, L.attn_out_bias),
                       PackedLinear(L.ffn_in, L.ffn_in_bias), PackedLinear(L.ffn_out, L.ffn_out_bias)});
    L.qkv.resize(0, 0);  // packed_ holds them now
    L.attn_out.resize(0, 0);
    L.ffn_in.resize(0, 0);
    L.ffn_out.resize(0, 0);
  }
}

Eigen::MatrixXf BertModel::HiddenStates(std::span<const int> ids) const {
  const int n = static_cast<int>(ids.size());
  if (n < 1 || n > config_.max_position_embeddings)
    throw Error("bert.input", "a sequence of " + std::to_string(n) + " tokens (expected 1 .. " +
                                  std::to_string(config_.max_position_embeddings) + ")");
  const int h = config_.hidden_size, heads = config_.num_attention_heads, dh = config_.head_dim();
  const float eps = static_cast<float>(config_.layer_norm_eps);
  const float scale = 1.0f / std::sqrt(static_cast<float>(dh));

  // Token columns padded to PackedLinear's block; the padding columns stay zero and never mix into real ones
  // (the linear maps act per column, attention, LayerNorm and pooling use the first n).
  const int np = PackedLinear::PaddedTokens(n);
  Eigen::MatrixXf x = Eigen::MatrixXf::Zero(h, np);
  for (int t = 0; t < n; ++t) {
    if (ids[t] < 0 || ids[t] >= config_.vocab_size)
      throw Error("bert.input", "token id " + std::to_string(ids[t]) + " outside the vocabulary of " +
                                    std::to_string(config_.vocab_size));
    x.col(t) = weights_.word.col(ids[t]) + weights_.position.col(t) + weights_.token_type.col(0);
  }
  LayerNormColumns(x.leftCols(n), weights_.embed_norm_weight, weights_.embed_norm_bias, eps);

  Eigen::MatrixXf qkv(3 * h, n), scores(n, n);
  Eigen::MatrixXf context = Eigen::MatrixXf::Zero(h, np), a = Eigen::MatrixXf::Zero(h, np);
  Eigen::MatrixXf inner = Eigen::MatrixXf::Zero(config_.intermediate_size, np);
  for (size_t l = 0; l < packed_.size(); ++l) {
    const BertLayerWeights& L = weights_.layers[l];
    const PackedLayer& P = packed_[l];
    P.qkv.Apply(x.data(), n, qkv.data());  // + bias
    for (int head = 0; head < heads; ++head) {
      const auto q = qkv.middleRows(head * dh, dh);
      const auto k = qkv.middleRows(h + head * dh, dh);
      const auto v = qkv.middleRows(2 * h + head * dh, dh);
      scores.noalias() = k.transpose() * q;  // scores(j, i) = k_j . q_i: column i holds query i's logits
      for (int i = 0; i < n; ++i) {
        auto col = scores.col(i);
        col *= scale;
        const float m = col.maxCoeff();
        col = (col.array() - m).exp().matrix();
        col /= col.sum();
      }
      context.block(head * dh, 0, dh, n).noalias() = v * scores;
    }
    P.attn_out.Apply(context.data(), n, a.data());
    a.leftCols(n) += x.leftCols(n);
    LayerNormColumns(a.leftCols(n), L.attn_norm_weight, L.attn_norm_bias, eps);
    P.ffn_in.Apply(a.data(), n, inner.data());
    auto z = inner.leftCols(n).array();
    z = 0.5f * z * (1.0f + (z * static_cast<float>(M_SQRT1_2)).erf());
    P.ffn_out.Apply(inner.data(), n, x.data());
    x.leftCols(n) += a.leftCols(n);
    LayerNormColumns(x.leftCols(n), L.out_norm_weight, L.out_norm_bias, eps);
  }
  return x.leftCols(n);
}

void BertModel::Encode(std::span<const int> ids, std::span<float> out) const {
  if (out.size() != static_cast<size_t>(config_.hidden_size))
    throw Error("bert.input", "output has " + std::to_string(out.size()) + " numbers, the model gives " +
                                  std::to_string(config_.hidden_size));
  const Eigen::MatrixXf x = HiddenStates(ids);
  // The norm is taken on Eigen's own (aligned) storage: on a Map of the caller's buffer, vectorized reductions
  // peel a different number of leading elements depending on its address mod 64 (AVX-512), so two buffers with
  // the same input could get results differing in the last bit.
  Eigen::VectorXf v = x.rowwise().mean();
  v /= std::max(v.norm(), 1e-12f);
  std::copy(v.data(), v.data() + v.size(), out.begin());
}

}  // namespace gesture::bert
