// The C++ encoder against the independent PyTorch reference (tests/bert/bert_reference.py): the committed random
// 2-layer MiniLM-shaped folder tests/data/bert-tiny and its reference.json (tokens and float64 vectors).
#include "bert/bert_encoder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/file_util.h"
#include "tensor/safetensors.h"
#include "test_util.h"

namespace gesture::bert {
namespace {

using testing::CaughtError;
using testing::ErrorId;
using testing::TinyFolder;

nlohmann::json Reference() { return nlohmann::json::parse(ReadFile(TinyFolder() + "/reference.json")); }

std::string CopyOfTiny() {
  const std::string dir = testing::TempDir() + "/bert-tiny";
  std::filesystem::copy(TinyFolder(), dir, std::filesystem::copy_options::recursive);
  return dir;
}

TEST(BertEncoderTest, MatchesTheTorchReferenceTo1e5) {
  const BertSentenceEncoder encoder(TinyFolder());
  EXPECT_EQ(encoder.dim(), 32);
  EXPECT_EQ(encoder.max_tokens(), 40);  // sentence_bert_config.json max_seq_length, below the 64 positions
  const nlohmann::json ref = Reference();
  ASSERT_GE(ref["sentences"].size(), 10u);
  std::vector<float> v(32);
  double worst = 0;
  for (const auto& s : ref["sentences"]) {
    const std::string text = s["text"].get<std::string>();
    const std::vector<int> ids = encoder.TokenIds(text);
    EXPECT_EQ(ids, s["ids"].get<std::vector<int>>()) << text;
    std::vector<std::string> pieces;
    for (int id : ids) pieces.push_back(encoder.tokenizer().Piece(id));
    EXPECT_EQ(pieces, s["tokens"].get<std::vector<std::string>>()) << text;
    encoder.Encode(text, v);
    const auto expected = s["embedding"].get<std::vector<double>>();
    ASSERT_EQ(expected.size(), v.size());
    for (size_t k = 0; k < v.size(); ++k) {
      EXPECT_NEAR(v[k], expected[k], 1e-5) << text << " [" << k << "]";
      worst = std::max(worst, std::abs(v[k] - expected[k]));
    }
  }
  std::cout << "max |C++ - reference| over all sentences: " << worst << "\n";
  // The reference vectors are distinct, so a constant or input-independent encoder cannot pass.
  const auto a = ref["sentences"][0]["embedding"].get<std::vector<double>>();
  const auto b = ref["sentences"][1]["embedding"].get<std::vector<double>>();
  double dot = 0;
  for (size_t k = 0; k < a.size(); ++k) dot += a[k] * b[k];
  EXPECT_LT(dot, 0.99);
}

TEST(BertEncoderTest, LongSentenceIsTruncatedAtMaxSeqLength) {
  const BertSentenceEncoder encoder(TinyFolder());
  std::string text;
  for (int i = 0; i < 30; ++i) text += "the ball ";
  const auto ids = encoder.TokenIds(text);
  ASSERT_EQ(ids.size(), 40u);
  EXPECT_EQ(encoder.tokenizer().Piece(ids.front()), "[CLS]");
  EXPECT_EQ(encoder.tokenizer().Piece(ids.back()), "[SEP]");
}

TEST(BertEncoderTest, PrefixedCheckpointGivesTheSameVectors) {
  const std::string dir = CopyOfTiny();
  auto file = tensor::ReadSafetensors(dir + "/model.safetensors");
  tensor::TensorMap prefixed;
  for (auto& [name, t] : file.tensors) prefixed["bert." + name] = std::move(t);
  tensor::WriteSafetensors(dir + "/model.safetensors", prefixed);
  const BertSentenceEncoder plain(TinyFolder()), bert(dir);
  std::vector<float> a(32), b(32);
  plain.Encode("The ball was huge.", a);
  bert.Encode("The ball was huge.", b);
  EXPECT_EQ(a, b);
}

TEST(BertEncoderTest, FolderErrorsNameTheFile) {
  EXPECT_EQ(ErrorId([] { BertSentenceEncoder("/nonexistent/minilm"); }), "bert.folder");
  {
    const std::string dir = CopyOfTiny();
    std::filesystem::remove(dir + "/model.safetensors");
    const Error e = CaughtError([&] { BertSentenceEncoder{dir}; });
    EXPECT_EQ(e.id(), "bert.folder");
    EXPECT_EQ(e.where().file, dir + "/model.safetensors");
  }
  {
    const std::string dir = CopyOfTiny();
    auto file = tensor::ReadSafetensors(dir + "/model.safetensors");
    file.tensors["encoder.layer.1.attention.self.value.weight"].shape = {16, 64};
    tensor::WriteSafetensors(dir + "/model.safetensors", file.tensors);
    const Error e = CaughtError([&] { BertSentenceEncoder{dir}; });
    EXPECT_EQ(e.id(), "bert.shape");
    EXPECT_NE(e.message().find("'encoder.layer.1.attention.self.value.weight' has shape [16, 64], expected [32, 32]"),
              std::string::npos)
        << e.message();
  }
  {
    const std::string dir = CopyOfTiny();
    WriteFileAtomic(dir + "/1_Pooling/config.json",
                    R"({"pooling_mode_cls_token": true, "pooling_mode_mean_tokens": false})");
    EXPECT_EQ(ErrorId([&] { BertSentenceEncoder{dir}; }), "bert.pooling");
  }
  {
    const std::string dir = CopyOfTiny();
    WriteFileAtomic(dir + "/config.json", R"({"model_type": "bert", "hidden_size": 32})");
    const Error e = CaughtError([&] { BertSentenceEncoder{dir}; });
    EXPECT_EQ(e.id(), "bert.config");
    EXPECT_EQ(e.where().field, "vocab_size");
  }
}

}  // namespace
}  // namespace gesture::bert
