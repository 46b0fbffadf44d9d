#include "tensor/safetensors.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "core/file_util.h"
#include "test_util.h"

namespace gesture::tensor {
namespace {

using testing::ErrorId;
using testing::TempDir;
using testing::WriteBytes;

std::string WithHeader(const std::string& json, const std::string& data) {
  std::string out(8, '\0');
  const uint64_t n = json.size();
  std::memcpy(out.data(), &n, 8);
  return out + json + data;
}

TEST(SafetensorsTest, RoundTrip) {
  TensorMap tensors;
  tensors["b.weight"] = {.shape = {2, 3}, .values = {1, 2, 3, 4, 5, -6.5f}};
  tensors["a.bias"] = {.shape = {1}, .values = {0.25f}};
  tensors["scalar"] = {.shape = {}, .values = {7}};
  const std::string path = TempDir() + "/m.safetensors";
  WriteSafetensors(path, tensors, {{"format", "pt"}});
  const auto file = ReadSafetensors(path);
  EXPECT_EQ(file.metadata.at("format"), "pt");
  ASSERT_EQ(file.tensors.size(), 3u);
  for (const auto& [name, t] : tensors) {
    EXPECT_EQ(file.tensors.at(name).shape, t.shape) << name;
    EXPECT_EQ(file.tensors.at(name).values, t.values) << name;
    EXPECT_EQ(file.tensors.at(name).dtype, "F32");
  }
  const std::string bytes = gesture::ReadFile(path);
  uint64_t header = 0;
  std::memcpy(&header, bytes.data(), 8);
  EXPECT_EQ((8 + header) % 8, 0u);  // data 8-byte aligned
  EXPECT_EQ(bytes.size(), 8 + header + 4 * (6 + 1 + 1));
}

TEST(SafetensorsTest, ReadsF16BF16AndF64) {
  std::string data;
  for (uint16_t h : {uint16_t{0x3C00}, uint16_t{0xC000}, uint16_t{0x3800}, uint16_t{0x0001}})
    data.append(reinterpret_cast<const char*>(&h), 2);
  for (uint16_t b : {uint16_t{0x3F80}, uint16_t{0xC040}}) data.append(reinterpret_cast<const char*>(&b), 2);
  const double d = -0.125;
  data.append(reinterpret_cast<const char*>(&d), 8);
  const auto file = ParseSafetensors(WithHeader(R"({"h":{"dtype":"F16","shape":[4],"data_offsets":[0,8]},)"
                                                R"("b":{"dtype":"BF16","shape":[2],"data_offsets":[8,12]},)"
                                                R"("d":{"dtype":"F64","shape":[1],"data_offsets":[12,20]}})",
                                                data),
                                     "mem");
  EXPECT_EQ(file.tensors.at("h").values, (std::vector<float>{1.0f, -2.0f, 0.5f, std::ldexp(1.0f, -24)}));
  EXPECT_EQ(file.tensors.at("b").values, (std::vector<float>{1.0f, -3.0f}));
  EXPECT_EQ(file.tensors.at("d").values, (std::vector<float>{-0.125f}));
}

TEST(SafetensorsTest, ReadsIntegerDtypesAsFloat) {
  // e.g. the I64 embeddings.position_ids buffer of Hugging Face BERT checkpoints.
  std::string data;
  for (int64_t v : {int64_t{0}, int64_t{511}, int64_t{-3}}) data.append(reinterpret_cast<const char*>(&v), 8);
  const int32_t i32 = -70000;
  data.append(reinterpret_cast<const char*>(&i32), 4);
  data += std::string("\xff\x01", 2);  // I8 -1, U8 1
  const auto file = ParseSafetensors(WithHeader(R"({"p":{"dtype":"I64","shape":[1,3],"data_offsets":[0,24]},)"
                                                R"("i":{"dtype":"I32","shape":[1],"data_offsets":[24,28]},)"
                                                R"("s":{"dtype":"I8","shape":[1],"data_offsets":[28,29]},)"
                                                R"("u":{"dtype":"U8","shape":[1],"data_offsets":[29,30]}})",
                                                data),
                                     "mem");
  EXPECT_EQ(file.tensors.at("p").values, (std::vector<float>{0.0f, 511.0f, -3.0f}));
  EXPECT_EQ(file.tensors.at("p").dtype, "I64");
  EXPECT_EQ(file.tensors.at("i").values, (std::vector<float>{-70000.0f}));
  EXPECT_EQ(file.tensors.at("s").values, (std::vector<float>{-1.0f}));
  EXPECT_EQ(file.tensors.at("u").values, (std::vector<float>{1.0f}));
}

TEST(SafetensorsTest, MalformedFilesGiveDocumentedErrors) {
  const std::string four(16, '\0');
  EXPECT_EQ(ErrorId([] { ParseSafetensors("short", "m"); }), "safetensors.header");
  EXPECT_EQ(ErrorId([] { ParseSafetensors(std::string("\xff\xff\xff\xff\x00\x00\x00\x00", 8) + "{}", "m"); }),
            "safetensors.header");
  EXPECT_EQ(ErrorId([] { ParseSafetensors(WithHeader("{not json", ""), "m"); }), "safetensors.header");
  EXPECT_EQ(ErrorId([] { ParseSafetensors(WithHeader("[1,2]", ""), "m"); }), "safetensors.header");
  EXPECT_EQ(ErrorId([&] { ParseSafetensors(WithHeader(R"({"a":{"shape":[4],"data_offsets":[0,16]}})", four), "m"); }),
            "safetensors.header");
  EXPECT_EQ(ErrorId([&] {
              ParseSafetensors(WithHeader(R"({"a":{"dtype":"F8_E4M3","shape":[2],"data_offsets":[0,2]}})", four), "m");
            }),
            "safetensors.dtype");
  EXPECT_EQ(ErrorId([&] {
              ParseSafetensors(WithHeader(R"({"a":{"dtype":"F32","shape":[5],"data_offsets":[0,16]}})", four), "m");
            }),
            "safetensors.offsets");
  EXPECT_EQ(ErrorId([&] {
              ParseSafetensors(WithHeader(R"({"a":{"dtype":"F32","shape":[8],"data_offsets":[0,32]}})", four), "m");
            }),
            "safetensors.offsets");
  EXPECT_EQ(ErrorId([&] {
              ParseSafetensors(WithHeader(R"({"a":{"dtype":"F32","shape":[3],"data_offsets":[0,12]},)"
                                          R"("b":{"dtype":"F32","shape":[2],"data_offsets":[8,16]}})",
                                          four),
                               "m");
            }),
            "safetensors.offsets");
  TensorMap bad;
  bad["x"] = {.shape = {2, 2}, .values = {1, 2, 3}};
  EXPECT_EQ(ErrorId([&] { SerializeSafetensors(bad); }), "safetensors.shape");
}

// Issue 10: sizes come from what the file holds. A claimed shape is multiplied with overflow checks and must
// match bytes that exist; bytes no tensor claims (junk appended, holes) are refused.
TEST(SafetensorsTest, ClaimedSizesAreCheckedAndTheDataIsIndexedEntirely) {
  using gesture::testing::ErrorWhat;
  const std::string four(16, '\0');
  const std::string good = WithHeader(R"({"a":{"dtype":"F32","shape":[4],"data_offsets":[0,16]}})", four);
  EXPECT_EQ(ParseSafetensors(good, "m").tensors.at("a").values.size(), 4u);
  EXPECT_EQ(ErrorWhat([&] { ParseSafetensors(good + "JUNK", "m"); }),
            "[gesture.safetensors.trailing] m: 4 bytes after the last tensor's data (the header indexes 16 of 20 data "
            "bytes)");
  EXPECT_EQ(ErrorWhat([&] {
              ParseSafetensors(
                  WithHeader(R"({"a":{"dtype":"F32","shape":[4611686018427387904],"data_offsets":[0,16]}})", four),
                  "m");
            }),
            "[gesture.safetensors.shape] m: a.shape: shape [4611686018427387904] x F32 overflows a 64-bit byte count "
            "(the file has 16 data bytes)");
  EXPECT_EQ(ErrorWhat([&] {
              ParseSafetensors(
                  WithHeader(R"({"a":{"dtype":"F32","shape":[4294967296,4294967296,16],"data_offsets":[0,16]}})", four),
                  "m");
            }),
            "[gesture.safetensors.shape] m: a.shape: shape [4294967296, 4294967296, 16] x F32 overflows a 64-bit byte "
            "count (the file has 16 data bytes)");
  EXPECT_EQ(ErrorWhat([&] {
              ParseSafetensors(
                  WithHeader(R"({"a":{"dtype":"F32","shape":[1099511627776],"data_offsets":[0,16]}})", four), "m");
            }),
            "[gesture.safetensors.offsets] m: a.data_offsets: data_offsets [0, 16) do not hold [1099511627776] x F32 "
            "within the 16 data bytes");
  EXPECT_EQ(ErrorWhat([&] {
              ParseSafetensors(WithHeader(R"({"a":{"dtype":"F32","shape":[2],"data_offsets":[0,8]},)"
                                          R"("b":{"dtype":"F32","shape":[1],"data_offsets":[12,16]}})",
                                          four),
                               "m");
            }),
            "[gesture.safetensors.offsets] m: data bytes [8, 12) belong to no tensor");
  EXPECT_EQ(ErrorWhat([] {
              ElementCount({int64_t{1} << 40, int64_t{1} << 40});
            }),
            "[gesture.safetensors.shape] shape [1099511627776, 1099511627776] has more elements than an int64 holds");
}

}  // namespace
}  // namespace gesture::tensor
