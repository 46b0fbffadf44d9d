// Writes the binary seed inputs of the fuzz targets that cannot be plain copies of repository files (small enough
// to fuzz quickly): `make_seeds OUT_DIR` fills OUT_DIR/safetensors/ and OUT_DIR/vector_cache/. Every seed is made
// from real repository data: tensors of the shipped predictor model, words of the BEAT2 fixture transcript and,
// when present, their vectors from the GloVe cache that setup.sh builds.
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/file_util.h"
#include "core/paths.h"
#include "tensor/safetensors.h"
#include "text/word_vectors.h"
#include "text/words.h"

namespace fs = std::filesystem;
using namespace gesture;

namespace {

void Put(std::string& out, const void* p, size_t n) { out.append(static_cast<const char*>(p), n); }

// One tensor of every dtype the reader converts, each holding the first values of a real predictor tensor.
std::string MixedDtypes(const std::vector<float>& real) {
  struct Entry {
    const char* name;
    const char* dtype;
    int size;
  };
  const Entry entries[] = {{"f16", "F16", 2}, {"bf16", "BF16", 2}, {"f64", "F64", 8},
                           {"i64", "I64", 8}, {"i32", "I32", 4},   {"i16", "I16", 2},
                           {"i8", "I8", 1},   {"u8", "U8", 1},     {"mask", "BOOL", 1}};
  std::string data, header = "{\"__metadata__\":{\"format\":\"pt\"}";
  const size_t n = std::min<size_t>(6, real.size());
  for (const Entry& e : entries) {
    const size_t begin = data.size();
    for (size_t i = 0; i < n; ++i) {
      const float v = real[i] * 100.0f;
      const std::string d = e.dtype;
      if (d == "F16" || d == "BF16") {
        uint32_t bits;
        std::memcpy(&bits, &v, 4);
        const uint16_t h = d == "BF16" ? static_cast<uint16_t>(bits >> 16) : static_cast<uint16_t>(0x3C00u + i);
        Put(data, &h, 2);
      } else if (d == "F64") {
        const double x = v;
        Put(data, &x, 8);
      } else if (d == "I64") {
        const int64_t x = static_cast<int64_t>(v);
        Put(data, &x, 8);
      } else if (d == "I32") {
        const int32_t x = static_cast<int32_t>(v);
        Put(data, &x, 4);
      } else if (d == "I16") {
        const int16_t x = static_cast<int16_t>(v);
        Put(data, &x, 2);
      } else {
        const uint8_t x = d == "BOOL" ? (v > 0) : static_cast<uint8_t>(static_cast<int>(v) & 0x7F);
        Put(data, &x, 1);
      }
    }
    header += ",\"" + std::string(e.name) + "\":{\"dtype\":\"" + e.dtype + "\",\"shape\":[2," + std::to_string(n / 2) +
              "],\"data_offsets\":[" + std::to_string(begin) + "," + std::to_string(data.size()) + "]}";
  }
  header += "}";
  const uint64_t size = header.size();
  std::string out;
  Put(out, &size, 8);
  return out + header + data;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: make_seeds OUT_DIR\n";
    return 2;
  }
  const fs::path out = argv[1];
  try {
    fs::create_directories(out / "safetensors");
    fs::create_directories(out / "vector_cache");

    // safetensors: the shipped model's small tensors (F32), and the first values in every other dtype.
    const auto model = tensor::ReadSafetensors(DataPath("models/predictor/model.safetensors"));
    tensor::TensorMap small;
    std::vector<float> first;
    for (const auto& [name, t] : model.tensors) {
      if (t.values.size() <= 64) small[name] = t;
      if (first.empty() && t.values.size() >= 6) first = t.values;
    }
    WriteFileAtomic((out / "safetensors" / "predictor_small.safetensors").string(),
                    tensor::SerializeSafetensors(small, model.metadata));
    WriteFileAtomic((out / "safetensors" / "mixed_dtypes.safetensors").string(), MixedDtypes(first));

    // vector_cache: words of the BEAT2 transcript with their GloVe vectors when the cache exists, else with
    // vectors made from their letters; and the same words at dim 2.
    std::vector<std::string> words;
    for (const auto& w : text::SplitWords(ReadFile(DataPath("tests/data/beat2/beat_words.txt")))) {
      words.push_back(text::NormalizeWord(w.text));
      if (words.size() == 24) break;
    }
    const fs::path glove = DataPath("models/cache/glove-6b-100d.bin");
    std::vector<std::string> found;
    std::vector<float> values;
    int dim = 0;
    if (fs::exists(glove)) {
      const auto all = text::LoadVectorCache(glove.string());
      dim = all.dim();
      for (const auto& w : words)
        if (const float* v = all.Find(w)) {
          found.push_back(w);
          values.insert(values.end(), v, v + dim);
        }
    }
    if (found.empty()) {
      dim = 8;
      for (const auto& w : words) {
        found.push_back(w);
        for (int k = 0; k < dim; ++k) values.push_back(k < static_cast<int>(w.size()) ? w[k] / 128.0f : 0.0f);
      }
    }
    text::SaveVectorCache(text::WordVectors(dim, found, values), (out / "vector_cache" / "beat_words.bin").string());
    std::vector<float> narrow;
    for (size_t i = 0; i < found.size(); ++i) narrow.insert(narrow.end(), {values[i * dim], values[i * dim + 1]});
    text::SaveVectorCache(text::WordVectors(2, found, narrow), (out / "vector_cache" / "beat_words_dim2.bin").string());
    std::cout << "seeds written to " << out.string() << " (" << found.size() << " words, dim " << dim << ")\n";
  } catch (const Error& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  return 0;
}
