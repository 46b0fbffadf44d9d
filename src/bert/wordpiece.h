// The BERT-uncased tokenizer: BasicTokenizer (cleaning, CJK and punctuation splitting, lower-casing, accent
// stripping) followed by WordPiece (greedy longest-match-first with "##" continuations), as Hugging Face's
// BertTokenizer does for all-MiniLM-L6-v2 (docs/embeddings.md).
//
// Usage:
//   auto tok = gesture::bert::WordPieceTokenizer::FromFolder("models/all-MiniLM-L6-v2");  // vocab.txt (+ config)
//   std::vector<int> ids = tok.Encode("Don't stop!", 256);   // [CLS] don ' t stop ! [SEP]
//
// Rules (Unicode properties from ICU): text is cleaned (U+0000, U+FFFD and control characters, category C*
// except \t \n \r, are dropped; whitespace, \t \n \r and category Zs, becomes a space), every CJK ideograph gets
// spaces around it, the text is NFC-normalized and split at whitespace. Each word is lower-cased (full Unicode
// case mapping) and accent-stripped (NFD, then non-spacing marks Mn dropped) when the options say so, then split
// into runs of non-punctuation and single punctuation characters (ASCII 33-47, 58-64, 91-96, 123-126 and
// category P*). WordPiece: a word longer than max_input_chars_per_word code points is one [UNK]; otherwise the
// longest vocabulary prefix is taken, then the longest "##"-prefixed continuation, and so on; if some position
// has no match the whole word is one [UNK]. Encode adds [CLS] ... [SEP] and keeps at most max_tokens ids (the
// word pieces are cut at max_tokens - 2).
#pragma once

#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace gesture::bert {

struct TokenizerOptions {
  bool do_lower_case = true;
  bool strip_accents = true;  // Hugging Face: strip_accents null follows do_lower_case
  bool tokenize_chinese_chars = true;
  int max_input_chars_per_word = 100;
  std::string unk_token = "[UNK]", cls_token = "[CLS]", sep_token = "[SEP]";
};

// The BasicTokenizer words of `text` (UTF-8; invalid bytes count as U+FFFD and are dropped).
std::vector<std::string> BasicTokenize(std::string_view text, const TokenizerOptions& options);

class WordPieceTokenizer {
 public:
  // `vocab`: one token per line, id = line index (a repeated token keeps its last id, as Hugging Face's
  // load_vocab). Errors "bert.vocab" (empty vocabulary, or unk/cls/sep tokens missing), naming `source`.
  WordPieceTokenizer(std::vector<std::string> vocab, TokenizerOptions options, std::string source = "vocab");
  // Reads <dir>/vocab.txt and, when present, <dir>/tokenizer_config.json (do_lower_case, strip_accents,
  // tokenize_chinese_chars, unk_token, cls_token, sep_token; "bert.tokenizer_config" on a wrong type).
  static WordPieceTokenizer FromFolder(const std::string& directory);
  static std::vector<std::string> ReadVocab(const std::string& path);

  // Word pieces of the text, without [CLS]/[SEP] or truncation.
  std::vector<std::string> Pieces(std::string_view text) const;
  // [CLS] pieces [SEP] as ids, at most max_tokens (>= 2) of them.
  std::vector<int> Encode(std::string_view text, int max_tokens) const;

  int Id(const std::string& piece) const;  // -1 when absent
  const std::string& Piece(int id) const { return vocab_.at(static_cast<size_t>(id)); }
  int size() const { return static_cast<int>(vocab_.size()); }
  const TokenizerOptions& options() const { return options_; }

 private:
  void WordPieces(const std::string& word, std::vector<std::string>& out) const;

  std::vector<std::string> vocab_;
  std::unordered_map<std::string, int> ids_;
  TokenizerOptions options_;
  int unk_id_ = 0, cls_id_ = 0, sep_id_ = 0;
};

}  // namespace gesture::bert
