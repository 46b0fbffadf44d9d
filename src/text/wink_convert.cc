#include "text/wink_convert.h"

#include <fstream>
#include <nlohmann/json.hpp>

#include "core/error.h"

namespace gesture::text {
namespace {

// SAX handler that keeps only top-level "dimensions" and the arrays of the top-level "vectors" object.
class WinkHandler : public nlohmann::json_sax<nlohmann::json> {
 public:
  explicit WinkHandler(std::string path) : path_(std::move(path)) {}

  bool null() override { return Scalar(); }
  bool boolean(bool) override { return Scalar(); }
  bool number_integer(number_integer_t v) override { return Number(static_cast<double>(v)); }
  bool number_unsigned(number_unsigned_t v) override { return Number(static_cast<double>(v)); }
  bool number_float(number_float_t v, const string_t&) override { return Number(v); }
  bool string(string_t&) override { return Scalar(); }
  bool binary(binary_t&) override { return Scalar(); }
  bool start_object(std::size_t) override {
    ++depth_;
    if (depth_ == 2 && last_top_key_ == "vectors") {
      if (dim_ <= 0)
        throw Error("embeddings.shape", "\"dimensions\" must come before \"vectors\"",
                    {.file = path_, .field = "dimensions"});
      in_vectors_ = true;
    }
    return true;
  }
  bool end_object() override {
    if (depth_ == 2) in_vectors_ = false;
    --depth_;
    return true;
  }
  bool start_array(std::size_t) override {
    ++depth_;
    if (in_vectors_ && depth_ == 3) {
      collecting_ = true;
      count_in_array_ = 0;
      words_.push_back(word_);
    }
    return true;
  }
  bool end_array() override {
    if (collecting_ && depth_ == 3) {
      if (count_in_array_ < dim_)
        throw Error("embeddings.shape",
                    "vector of '" + word_ + "' has " + std::to_string(count_in_array_) +
                        " numbers, expected at least " + std::to_string(dim_),
                    {.file = path_, .field = "vectors." + word_});
      collecting_ = false;
    }
    --depth_;
    return true;
  }
  bool key(string_t& k) override {
    if (depth_ == 1) last_top_key_ = k;
    if (in_vectors_ && depth_ == 2) word_ = k;
    return true;
  }
  bool parse_error(std::size_t position, const std::string& last_token,
                   const nlohmann::detail::exception& ex) override {
    throw Error("embeddings.parse",
                "JSON syntax error at byte " + std::to_string(position) + " near '" + last_token + "': " + ex.what(),
                {.file = path_});
  }

  int dim() const { return dim_; }
  std::vector<std::string>& words() { return words_; }
  std::vector<float>& values() { return values_; }

 private:
  bool Scalar() {
    if (collecting_)
      throw Error("embeddings.parse", "non-numeric value in the vector of '" + word_ + "'",
                  {.file = path_, .field = "vectors." + word_});
    return true;
  }
  bool Number(double v) {
    if (collecting_) {
      if (count_in_array_ < dim_) values_.push_back(static_cast<float>(v));
      ++count_in_array_;
    } else if (depth_ == 1 && last_top_key_ == "dimensions") {
      dim_ = static_cast<int>(v);
      if (dim_ <= 0 || dim_ > 100000)
        throw Error("embeddings.shape", "\"dimensions\" must be a positive size",
                    {.file = path_, .field = "dimensions"});
    }
    return true;
  }

  std::string path_;
  int depth_ = 0;
  int dim_ = 0;
  bool in_vectors_ = false;
  bool collecting_ = false;
  int count_in_array_ = 0;
  std::string last_top_key_;
  std::string word_;
  std::vector<std::string> words_;
  std::vector<float> values_;
};

}  // namespace

WordVectors ReadWinkEmbeddings(const std::string& json_path) {
  std::ifstream in(json_path, std::ios::binary);
  if (!in) throw Error("io.read", "cannot open file", {.file = json_path});
  WinkHandler handler(json_path);
  nlohmann::json::sax_parse(in, &handler);
  if (handler.words().empty()) throw Error("embeddings.parse", "no \"vectors\" object found", {.file = json_path});
  return WordVectors(handler.dim(), std::move(handler.words()), std::move(handler.values()));
}

}  // namespace gesture::text
