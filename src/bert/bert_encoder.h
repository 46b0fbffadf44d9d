// Module bert: the BERT/MiniLM sentence encoder and its WordPiece tokenizer (the "bert" sentence provider).
// The "bert" sentence provider: a Hugging Face sentence-transformers folder (all-MiniLM-L6-v2 or another BERT
// MiniLM) run in C++: WordPiece tokens -> BertModel -> mean pooling -> L2 normalisation (docs/embeddings.md).
//
// Usage:
//   gesture::bert::BertSentenceEncoder sbert("models/all-MiniLM-L6-v2");
//   std::vector<float> h_s(sbert.dim());     // 384
//   sbert.Encode("The ball was huge.", h_s);
//
// The folder: config.json, model.safetensors, vocab.txt (required); tokenizer_config.json,
// sentence_bert_config.json (max_seq_length: 256 for all-MiniLM-L6-v2) and 1_Pooling/config.json (must ask for
// mean pooling) when present. Sequences are cut at min(max_seq_length, max_position_embeddings) tokens.
// Errors: "bert.folder" (a required file is missing), "bert.pooling" (a pooling other than mean), and those of
// LoadBertConfig, BertWeightsFromTensors, WordPieceTokenizer::FromFolder and ReadSafetensors.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "bert/bert_model.h"
#include "bert/wordpiece.h"
#include "text/sentence_encoder.h"

namespace gesture::bert {

class BertSentenceEncoder : public text::SentenceEncoder {
 public:
  explicit BertSentenceEncoder(const std::string& directory);
  BertSentenceEncoder(BertModel model, WordPieceTokenizer tokenizer, int max_tokens);

  int dim() const override { return model_.dim(); }
  void Encode(std::string_view sentence, std::span<float> out) const override;

  std::vector<int> TokenIds(std::string_view sentence) const { return tokenizer_.Encode(sentence, max_tokens_); }
  const BertModel& model() const { return model_; }
  const WordPieceTokenizer& tokenizer() const { return tokenizer_; }
  int max_tokens() const { return max_tokens_; }

 private:
  struct Loaded {
    BertModel model;
    WordPieceTokenizer tokenizer;
    int max_tokens;
  };
  static Loaded Load(const std::string& directory);
  explicit BertSentenceEncoder(Loaded loaded);

  BertModel model_;
  WordPieceTokenizer tokenizer_;
  int max_tokens_;
};

}  // namespace gesture::bert
