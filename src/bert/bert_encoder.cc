#include "bert/bert_encoder.h"

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/file_util.h"
#include "core/json_util.h"
#include "tensor/safetensors.h"

namespace gesture::bert {
namespace {

std::string Required(const std::string& directory, const char* name) {
  const std::string path = directory + "/" + name;
  if (!std::filesystem::is_directory(directory))
    throw Error("bert.folder",
                "not a directory (expected a Hugging Face BERT folder: config.json, "
                "model.safetensors, vocab.txt)",
                {.file = directory});
  if (!std::filesystem::exists(path))
    throw Error("bert.folder", std::string("the BERT folder has no ") + name, {.file = path});
  return path;
}

nlohmann::json OptionalJson(const std::string& path, const char* id) {
  if (!std::filesystem::exists(path)) return nullptr;
  nlohmann::json j = ParseJsonText(ReadFile(path), path, id);
  if (!j.is_object()) throw Error(id, "not a JSON object", {.file = path});
  return j;
}

int MaxTokens(const std::string& directory, const BertConfig& config) {
  int max_tokens = config.max_position_embeddings;
  const std::string path = directory + "/sentence_bert_config.json";
  const nlohmann::json j = OptionalJson(path, "bert.config");
  if (j.is_object()) {
    if (auto it = j.find("max_seq_length"); it != j.end()) {
      if (!it->is_number_integer() || it->get<int>() < 2)
        throw Error("bert.config", "expected an integer >= 2", {.file = path, .field = "max_seq_length"});
      max_tokens = std::min(max_tokens, it->get<int>());
    }
  }
  return max_tokens;
}

void CheckPooling(const std::string& directory) {
  const std::string path = directory + "/1_Pooling/config.json";
  const nlohmann::json j = OptionalJson(path, "bert.pooling");
  if (!j.is_object()) return;
  for (const auto& [key, value] : j.items()) {
    if (key.rfind("pooling_mode_", 0) != 0 || !value.is_boolean()) continue;
    const bool want = key == "pooling_mode_mean_tokens";
    if (value.get<bool>() != want)
      throw Error("bert.pooling", "only mean pooling (pooling_mode_mean_tokens alone) is implemented",
                  {.file = path, .field = key});
  }
}

}  // namespace

BertSentenceEncoder::BertSentenceEncoder(const std::string& directory) : BertSentenceEncoder(Load(directory)) {}

BertSentenceEncoder::BertSentenceEncoder(Loaded loaded)
    : BertSentenceEncoder(std::move(loaded.model), std::move(loaded.tokenizer), loaded.max_tokens) {}

// In a fixed order, so the first problem of a folder is the one reported: folder and config.json, weights,
// vocabulary and tokenizer config, pooling config, max_seq_length.
BertSentenceEncoder::Loaded BertSentenceEncoder::Load(const std::string& directory) {
  const BertConfig config = LoadBertConfig(Required(directory, "config.json"));
  const std::string weights_path = Required(directory, "model.safetensors");
  BertModel model = [&] {
    const auto file = tensor::ReadSafetensors(weights_path);
    return BertModel(config, BertWeightsFromTensors(file.tensors, config, weights_path));
  }();
  Required(directory, "vocab.txt");
  WordPieceTokenizer tokenizer = WordPieceTokenizer::FromFolder(directory);
  if (tokenizer.size() > config.vocab_size)
    throw Error("bert.vocab",
                "vocab.txt has " + std::to_string(tokenizer.size()) + " tokens, config.json's vocab_size is " +
                    std::to_string(config.vocab_size),
                {.file = directory + "/vocab.txt"});
  CheckPooling(directory);
  const int max_tokens = MaxTokens(directory, config);
  return Loaded{std::move(model), std::move(tokenizer), max_tokens};
}

BertSentenceEncoder::BertSentenceEncoder(BertModel model, WordPieceTokenizer tokenizer, int max_tokens)
    : model_(std::move(model)),
      tokenizer_(std::move(tokenizer)),
      max_tokens_(max_tokens > 0 ? std::min(max_tokens, model_.config().max_position_embeddings)
                                 : model_.config().max_position_embeddings) {}

void BertSentenceEncoder::Encode(std::string_view sentence, std::span<float> out) const {
  const std::vector<int> ids = TokenIds(sentence);
  model_.Encode(ids, out);
}

}  // namespace gesture::bert
