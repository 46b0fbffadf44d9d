#include "bert/wordpiece.h"

#include <unicode/locid.h>
#include <unicode/normalizer2.h>
#include <unicode/uchar.h>
#include <unicode/unistr.h>
#include <unicode/utf8.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/file_util.h"
#include "core/json_util.h"

namespace gesture::bert {
namespace {

using CodePoints = std::vector<UChar32>;

CodePoints Decode(std::string_view utf8) {
  CodePoints out;
  out.reserve(utf8.size());
  const auto* s = reinterpret_cast<const uint8_t*>(utf8.data());
  const int32_t n = static_cast<int32_t>(utf8.size());
  for (int32_t i = 0; i < n;) {
    UChar32 c;
    U8_NEXT(s, i, n, c);
    out.push_back(c < 0 ? 0xFFFD : c);
  }
  return out;
}

std::string Encode8(const CodePoints& cps) {
  std::string out;
  for (UChar32 c : cps) {
    char buf[4];
    int32_t len = 0;
    U8_APPEND_UNSAFE(buf, len, c);
    out.append(buf, static_cast<size_t>(len));
  }
  return out;
}

icu::UnicodeString ToIcu(const CodePoints& cps) {
  icu::UnicodeString s;
  for (UChar32 c : cps) s.append(c);
  return s;
}

CodePoints FromIcu(const icu::UnicodeString& s) {
  CodePoints out;
  for (int32_t i = 0; i < s.length();) {
    const UChar32 c = s.char32At(i);
    out.push_back(c);
    i += U16_LENGTH(c);
  }
  return out;
}

bool IsWhitespace(UChar32 c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || u_charType(c) == U_SPACE_SEPARATOR;
}

bool IsControl(UChar32 c) {
  if (c == '\t' || c == '\n' || c == '\r') return false;
  switch (u_charType(c)) {
    case U_CONTROL_CHAR:      // Cc
    case U_FORMAT_CHAR:       // Cf
    case U_UNASSIGNED:        // Cn
    case U_PRIVATE_USE_CHAR:  // Co
    case U_SURROGATE:         // Cs
      return true;
    default: return false;
  }
}

bool IsPunctuation(UChar32 c) {
  if ((c >= 33 && c <= 47) || (c >= 58 && c <= 64) || (c >= 91 && c <= 96) || (c >= 123 && c <= 126)) return true;
  switch (u_charType(c)) {
    case U_DASH_PUNCTUATION:       // Pd
    case U_START_PUNCTUATION:      // Ps
    case U_END_PUNCTUATION:        // Pe
    case U_CONNECTOR_PUNCTUATION:  // Pc
    case U_OTHER_PUNCTUATION:      // Po
    case U_INITIAL_PUNCTUATION:    // Pi
    case U_FINAL_PUNCTUATION:      // Pf
      return true;
    default: return false;
  }
}

// The CJK Unified Ideographs blocks BERT treats as words of their own (Hangul and kana are not among them).
bool IsCjk(UChar32 c) {
  return (c >= 0x4E00 && c <= 0x9FFF) || (c >= 0x3400 && c <= 0x4DBF) || (c >= 0x20000 && c <= 0x2A6DF) ||
         (c >= 0x2A700 && c <= 0x2B73F) || (c >= 0x2B740 && c <= 0x2B81F) || (c >= 0x2B820 && c <= 0x2CEAF) ||
         (c >= 0xF900 && c <= 0xFAFF) || (c >= 0x2F800 && c <= 0x2FA1F);
}

// Python's str.split() separators that survive cleaning (cleaning already turned the others into ' ').
bool IsSplitSpace(UChar32 c) { return c == ' ' || c == 0x2028 || c == 0x2029; }

std::vector<CodePoints> SplitWhitespace(const CodePoints& text) {
  std::vector<CodePoints> words;
  CodePoints current;
  for (UChar32 c : text) {
    if (IsSplitSpace(c)) {
      if (!current.empty()) words.push_back(std::move(current));
      current.clear();
    } else {
      current.push_back(c);
    }
  }
  if (!current.empty()) words.push_back(std::move(current));
  return words;
}

const icu::Normalizer2& Normalizer(bool nfc) {
  UErrorCode status = U_ZERO_ERROR;
  const icu::Normalizer2* n = nfc ? icu::Normalizer2::getNFCInstance(status) : icu::Normalizer2::getNFDInstance(status);
  if (U_FAILURE(status) || n == nullptr)
    throw Error("bert.unicode", std::string("ICU normalizer unavailable: ") + u_errorName(status));
  return *n;
}

icu::UnicodeString Normalize(const icu::Normalizer2& n, const icu::UnicodeString& s) {
  UErrorCode status = U_ZERO_ERROR;
  icu::UnicodeString out = n.normalize(s, status);
  if (U_FAILURE(status)) throw Error("bert.unicode", std::string("ICU normalization failed: ") + u_errorName(status));
  return out;
}

}  // namespace

std::vector<std::string> BasicTokenize(std::string_view text, const TokenizerOptions& o) {
  CodePoints cleaned;
  cleaned.reserve(text.size() + 8);
  for (UChar32 c : Decode(text)) {
    if (c == 0 || c == 0xFFFD || IsControl(c)) continue;
    if (IsWhitespace(c)) {
      cleaned.push_back(' ');
    } else if (o.tokenize_chinese_chars && IsCjk(c)) {
      cleaned.push_back(' ');
      cleaned.push_back(c);
      cleaned.push_back(' ');
    } else {
      cleaned.push_back(c);
    }
  }
  const CodePoints nfc = FromIcu(Normalize(Normalizer(true), ToIcu(cleaned)));
  std::vector<std::string> out;
  for (CodePoints word : SplitWhitespace(nfc)) {
    if (o.do_lower_case || o.strip_accents) {
      icu::UnicodeString u = ToIcu(word);
      if (o.do_lower_case) u.toLower(icu::Locale::getRoot());
      if (o.strip_accents) {
        word.clear();
        for (UChar32 c : FromIcu(Normalize(Normalizer(false), u)))
          if (u_charType(c) != U_NON_SPACING_MARK) word.push_back(c);
      } else {
        word = FromIcu(u);
      }
    }
    // Runs of non-punctuation, and every punctuation character alone; the pieces are split at whitespace again
    // (lower-casing can, in principle, produce a space-separated result).
    CodePoints run;
    auto flush = [&] {
      for (const CodePoints& w : SplitWhitespace(run)) out.push_back(Encode8(w));
      run.clear();
    };
    for (UChar32 c : word) {
      if (IsPunctuation(c)) {
        flush();
        out.push_back(Encode8({c}));
      } else {
        run.push_back(c);
      }
    }
    flush();
  }
  return out;
}

WordPieceTokenizer::WordPieceTokenizer(std::vector<std::string> vocab, TokenizerOptions options, std::string source)
    : vocab_(std::move(vocab)), options_(std::move(options)) {
  if (vocab_.empty()) throw Error("bert.vocab", "the vocabulary is empty", {.file = source});
  for (size_t i = 0; i < vocab_.size(); ++i) ids_[vocab_[i]] = static_cast<int>(i);
  auto special = [&](const std::string& token, const char* field) {
    const int id = Id(token);
    if (id < 0)
      throw Error("bert.vocab", "the vocabulary has no " + std::string(field) + " '" + token + "'",
                  {.file = source, .field = field});
    return id;
  };
  unk_id_ = special(options_.unk_token, "unk_token");
  cls_id_ = special(options_.cls_token, "cls_token");
  sep_id_ = special(options_.sep_token, "sep_token");
  if (options_.max_input_chars_per_word < 1)
    throw Error("bert.vocab", "max_input_chars_per_word must be >= 1", {.file = source});
}

std::vector<std::string> WordPieceTokenizer::ReadVocab(const std::string& path) {
  const std::string text = ReadFile(path);
  std::vector<std::string> vocab;
  size_t begin = 0;
  while (begin < text.size()) {
    size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    vocab.push_back(text.substr(begin, end - begin));  // only '\n' is stripped, as Hugging Face's load_vocab
    begin = end + 1;
  }
  return vocab;
}

WordPieceTokenizer WordPieceTokenizer::FromFolder(const std::string& directory) {
  const std::string vocab_path = directory + "/vocab.txt";
  if (!std::filesystem::exists(vocab_path))
    throw Error("bert.folder", "the BERT folder has no vocab.txt", {.file = vocab_path});
  TokenizerOptions o;
  const std::string config_path = directory + "/tokenizer_config.json";
  if (std::filesystem::exists(config_path)) {
    const nlohmann::json j = ParseJsonText(ReadFile(config_path), config_path, "bert.tokenizer_config");
    if (!j.is_object()) throw Error("bert.tokenizer_config", "not a JSON object", {.file = config_path});
    auto flag = [&](const char* key, bool& out) {
      auto it = j.find(key);
      if (it == j.end() || it->is_null()) return false;
      if (!it->is_boolean())
        throw Error("bert.tokenizer_config", "expected true or false", {.file = config_path, .field = key});
      out = it->get<bool>();
      return true;
    };
    auto token = [&](const char* key, std::string& out) {
      auto it = j.find(key);
      if (it == j.end() || it->is_null()) return;
      if (it->is_string()) out = it->get<std::string>();
      else if (it->is_object() && it->contains("content") && (*it)["content"].is_string())
        out = (*it)["content"].get<std::string>();
      else
        throw Error("bert.tokenizer_config", "expected a string or {\"content\": string}",
                    {.file = config_path, .field = key});
    };
    flag("do_lower_case", o.do_lower_case);
    o.strip_accents = o.do_lower_case;
    flag("strip_accents", o.strip_accents);
    flag("tokenize_chinese_chars", o.tokenize_chinese_chars);
    token("unk_token", o.unk_token);
    token("cls_token", o.cls_token);
    token("sep_token", o.sep_token);
  }
  return WordPieceTokenizer(ReadVocab(vocab_path), o, vocab_path);
}

int WordPieceTokenizer::Id(const std::string& piece) const {
  auto it = ids_.find(piece);
  return it == ids_.end() ? -1 : it->second;
}

void WordPieceTokenizer::WordPieces(const std::string& word, std::vector<std::string>& out) const {
  std::vector<size_t> bounds;  // byte offset of every code point, then the end
  const auto* s = reinterpret_cast<const uint8_t*>(word.data());
  const int32_t n = static_cast<int32_t>(word.size());
  for (int32_t i = 0; i < n;) {
    bounds.push_back(static_cast<size_t>(i));
    U8_FWD_1(s, i, n);
  }
  bounds.push_back(word.size());
  const size_t chars = bounds.size() - 1;
  if (chars > static_cast<size_t>(options_.max_input_chars_per_word)) {
    out.push_back(options_.unk_token);
    return;
  }
  const size_t first = out.size();
  std::string candidate;
  for (size_t start = 0; start < chars;) {
    size_t end = chars;
    bool found = false;
    for (; end > start; --end) {
      candidate = start > 0 ? "##" : "";
      candidate.append(word, bounds[start], bounds[end] - bounds[start]);
      if (ids_.count(candidate)) {
        found = true;
        break;
      }
    }
    if (!found) {
      out.resize(first);
      out.push_back(options_.unk_token);
      return;
    }
    out.push_back(candidate);
    start = end;
  }
}

std::vector<std::string> WordPieceTokenizer::Pieces(std::string_view text) const {
  std::vector<std::string> pieces;
  for (const std::string& word : BasicTokenize(text, options_)) WordPieces(word, pieces);
  return pieces;
}

std::vector<int> WordPieceTokenizer::Encode(std::string_view text, int max_tokens) const {
  if (max_tokens < 2) throw Error("bert.config", "a sequence needs room for [CLS] and [SEP] (max_tokens >= 2)");
  const std::vector<std::string> pieces = Pieces(text);
  const size_t kept = std::min(pieces.size(), static_cast<size_t>(max_tokens - 2));
  std::vector<int> ids;
  ids.reserve(kept + 2);
  ids.push_back(cls_id_);
  for (size_t i = 0; i < kept; ++i) ids.push_back(ids_.at(pieces[i]));
  ids.push_back(sep_id_);
  return ids;
}

}  // namespace gesture::bert
