#include "predictor/config.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/file_util.h"
#include "core/json_util.h"

namespace gesture::predictor {
namespace {

using nlohmann::json;

[[noreturn]] void Fail(const std::string& file, const std::string& field, const std::string& message) {
  throw Error("model.config", message, {.file = file, .field = field});
}

const json* Member(const json& object, const char* key) {
  auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

// An integer within [min, max]; larger values (4294967304) are refused, never wrapped into an int.
void ReadInt(const json& object, const char* key, const std::string& prefix, const std::string& file, int& out, int min,
             int max) {
  if (const json* v = Member(object, key))
    out = JsonInt(*v, min, max, "model.config", {.file = file, .field = prefix + key});
}

void ReadDouble(const json& object, const char* key, const std::string& prefix, const std::string& file, double& out) {
  if (const json* v = Member(object, key)) {
    if (!v->is_number()) Fail(file, prefix + key, "expected a number");
    out = v->get<double>();
    if (!std::isfinite(out)) Fail(file, prefix + key, "expected a finite number");
  }
}

void ReadString(const json& object, const char* key, const std::string& prefix, const std::string& file,
                std::string& out) {
  if (const json* v = Member(object, key)) {
    if (!v->is_string()) Fail(file, prefix + key, "expected a string");
    out = v->get<std::string>();
  }
}

}  // namespace

void ArchitectureConfig::Validate(const std::string& file) const {
  auto positive = [&](int v, const char* name) {
    if (v < 1) Fail(file, std::string("architecture.") + name, "must be >= 1, got " + std::to_string(v));
  };
  positive(sentence_dim, "sentence_dim");
  positive(word_dim, "word_dim");
  positive(num_latents, "num_latents");
  positive(latent_dim, "latent_dim");
  positive(cross_heads, "cross_heads");
  positive(cross_head_dim, "cross_head_dim");
  positive(self_heads, "self_heads");
  positive(depth, "depth");
  if (self_blocks_per_depth < 0) Fail(file, "architecture.self_blocks_per_depth", "must be >= 0");
  positive(fourier_bands, "fourier_bands");
  positive(ffn_width, "ffn_width");
  if (static_cast<int64_t>(cross_heads) * cross_head_dim > kMaxDim)
    Fail(file, "architecture.cross_head_dim",
         "cross_heads x cross_head_dim = " + std::to_string(static_cast<int64_t>(cross_heads) * cross_head_dim) +
             " exceeds " + std::to_string(kMaxDim));
  if (latent_dim % self_heads != 0)
    Fail(file, "architecture.self_heads",
         "latent_dim " + std::to_string(latent_dim) + " is not divisible by self_heads " + std::to_string(self_heads));
  if (!(max_frequency >= 2.0 && max_frequency <= 1e6))
    Fail(file, "architecture.max_frequency", "must be within [2, 1e6]");
  if (!(layer_norm_eps > 0.0 && layer_norm_eps <= 1.0))
    Fail(file, "architecture.layer_norm_eps", "must be within (0, 1]");
}

ModelConfig ParseModelConfig(const json& j, const std::string& file) {
  if (!j.is_object()) Fail(file, "", "config must be a JSON object");
  ModelConfig c;
  ReadString(j, "format", "", file, c.format);
  if (c.format != "gesture-perceiver") Fail(file, "format", "expected \"gesture-perceiver\", got \"" + c.format + "\"");
  ReadInt(j, "version", "", file, c.version, 0, 1000000);
  if (c.version != 1) Fail(file, "version", "unsupported version " + std::to_string(c.version) + " (expected 1)");
  if (const json* v = Member(j, "trained")) {
    if (!v->is_boolean()) Fail(file, "trained", "expected true or false");
    c.trained = v->get<bool>();
  }
  ReadString(j, "description", "", file, c.description);
  ReadDouble(j, "placement_threshold", "", file, c.placement_threshold);
  if (!(c.placement_threshold >= 0.0 && c.placement_threshold <= 1.0))
    Fail(file, "placement_threshold", "must be within [0, 1]");

  if (const json* split = Member(j, "sentences")) {
    if (!split->is_object()) Fail(file, "sentences", "expected an object");
    ReadInt(*split, "max_words", "sentences.", file, c.sentences.max_words, 1, 100000);
    ReadDouble(*split, "pause_ms", "sentences.", file, c.sentences.pause_ms);
    if (!(c.sentences.pause_ms >= 0.0 && c.sentences.pause_ms <= 1e6))
      Fail(file, "sentences.pause_ms", "must be within [0, 1e6] milliseconds");
  }

  const json* arch = Member(j, "architecture");
  if (arch == nullptr || !arch->is_object()) Fail(file, "architecture", "missing object");
  auto& a = c.architecture;
  const std::string p = "architecture.";
  const int dim = ArchitectureConfig::kMaxDim;
  ReadInt(*arch, "sentence_dim", p, file, a.sentence_dim, 1, dim);
  ReadInt(*arch, "word_dim", p, file, a.word_dim, 1, dim);
  ReadInt(*arch, "num_latents", p, file, a.num_latents, 1, dim);
  ReadInt(*arch, "latent_dim", p, file, a.latent_dim, 1, dim);
  ReadInt(*arch, "cross_heads", p, file, a.cross_heads, 1, dim);
  // Absent: one head set spans the latent width (latent_dim / cross_heads); given, it is a width like the others.
  if (Member(*arch, "cross_head_dim") != nullptr) {
    ReadInt(*arch, "cross_head_dim", p, file, a.cross_head_dim, 1, dim);
  } else {
    a.cross_head_dim = a.latent_dim / a.cross_heads;
    if (a.cross_head_dim < 1)
      Fail(file, p + "cross_head_dim",
           "absent, so latent_dim / cross_heads = " + std::to_string(a.latent_dim) + " / " +
               std::to_string(a.cross_heads) + ", which leaves no width; give cross_head_dim in [1, " +
               std::to_string(dim) + "]");
  }
  ReadInt(*arch, "self_heads", p, file, a.self_heads, 1, dim);
  ReadInt(*arch, "depth", p, file, a.depth, 1, ArchitectureConfig::kMaxLayers);
  ReadInt(*arch, "self_blocks_per_depth", p, file, a.self_blocks_per_depth, 0, ArchitectureConfig::kMaxLayers);
  ReadInt(*arch, "fourier_bands", p, file, a.fourier_bands, 1, ArchitectureConfig::kMaxFourierBands);
  ReadDouble(*arch, "max_frequency", p, file, a.max_frequency);
  ReadInt(*arch, "ffn_width", p, file, a.ffn_width, 1, dim);
  ReadDouble(*arch, "layer_norm_eps", p, file, a.layer_norm_eps);
  a.Validate(file);

  if (const json* emb = Member(j, "embeddings")) {
    if (!emb->is_object()) Fail(file, "embeddings", "expected an object");
    if (const json* w = Member(*emb, "word")) {
      if (!w->is_object()) Fail(file, "embeddings.word", "expected an object");
      ReadString(*w, "format", "embeddings.word.", file, c.word_embeddings.format);
      ReadString(*w, "path", "embeddings.word.", file, c.word_embeddings.path);
      if (c.word_embeddings.format != "gwvc" && c.word_embeddings.format != "word2vec-binary" &&
          c.word_embeddings.format != "text")
        Fail(file, "embeddings.word.format", "expected gwvc, word2vec-binary or text");
    }
    if (const json* s = Member(*emb, "sentence")) {
      if (!s->is_object()) Fail(file, "embeddings.sentence", "expected an object");
      ReadString(*s, "type", "embeddings.sentence.", file, c.sentence_embeddings.type);
      if (const json* seed = Member(*s, "seed")) {
        if (!seed->is_number_unsigned()) Fail(file, "embeddings.sentence.seed", "expected a non-negative integer");
        c.sentence_embeddings.seed = seed->get<uint64_t>();
      }
      ReadString(*s, "path", "embeddings.sentence.", file, c.sentence_embeddings.path);
      if (c.sentence_embeddings.type == "precomputed" && c.sentence_embeddings.path.empty())
        Fail(file, "embeddings.sentence.path", "precomputed sentence embeddings need a path");
      if (c.sentence_embeddings.type == "bert" && c.sentence_embeddings.path.empty())
        Fail(file, "embeddings.sentence.path", "bert sentence embeddings need the path of a Hugging Face folder");
      if (c.sentence_embeddings.type != "precomputed" && c.sentence_embeddings.type != "projected-word-vectors" &&
          c.sentence_embeddings.type != "bert")
        Fail(file, "embeddings.sentence.type", "expected projected-word-vectors, precomputed or bert");
    }
  }
  return c;
}

ModelConfig LoadModelConfig(const std::string& path) { return ParseModelConfigText(ReadFile(path), path); }

ModelConfig ParseModelConfigText(const std::string& text, const std::string& path) {
  return ParseModelConfig(ParseJsonText(text, path, "model.config"), path);
}

json ModelConfigToJson(const ModelConfig& c) {
  const auto& a = c.architecture;
  json sentence = {{"type", c.sentence_embeddings.type}};
  if (c.sentence_embeddings.type == "precomputed" || c.sentence_embeddings.type == "bert")
    sentence["path"] = c.sentence_embeddings.path;
  else sentence["seed"] = c.sentence_embeddings.seed;
  return json{
      {"format", c.format},
      {"version", c.version},
      {"trained", c.trained},
      {"description", c.description},
      {"architecture",
       {{"sentence_dim", a.sentence_dim},
        {"word_dim", a.word_dim},
        {"num_latents", a.num_latents},
        {"latent_dim", a.latent_dim},
        {"cross_heads", a.cross_heads},
        {"cross_head_dim", a.cross_head_dim},
        {"self_heads", a.self_heads},
        {"depth", a.depth},
        {"self_blocks_per_depth", a.self_blocks_per_depth},
        {"fourier_bands", a.fourier_bands},
        {"max_frequency", a.max_frequency},
        {"ffn_width", a.ffn_width},
        {"layer_norm_eps", a.layer_norm_eps}}},
      {"placement_threshold", c.placement_threshold},
      {"sentences", {{"max_words", c.sentences.max_words}, {"pause_ms", c.sentences.pause_ms}}},
      {"embeddings",
       {{"word", {{"format", c.word_embeddings.format}, {"path", c.word_embeddings.path}}}, {"sentence", sentence}}}};
}

}  // namespace gesture::predictor
