// Module tensor: the safetensors reader and writer the predictor and the BERT encoder share.
// Reader and writer of the safetensors format (Hugging Face), so PyTorch state_dicts load directly. Shared by the
// predictor (model directories) and the BERT sentence encoder (Hugging Face folders), hence its own module.
//
// Usage:
//   gesture::tensor::TensorMap tensors;
//   tensors["latents"] = {.shape = {128, 256}, .values = std::vector<float>(128 * 256)};
//   gesture::tensor::WriteSafetensors("model.safetensors", tensors, {{"format", "pt"}});
//   auto file = gesture::tensor::ReadSafetensors("model.safetensors");   // values converted to float
//
// Layout: u64 little-endian header size N, N bytes of JSON {"<name>": {"dtype": "F32", "shape": [..],
// "data_offsets": [begin, end]}, ..., "__metadata__": {"k": "v"}}, then the raw little-endian tensor bytes,
// offsets relative to the end of the header. Read: F32, F16, BF16, F64 and the integer dtypes I64, I32, I16, I8,
// U8, BOOL (converted to float; integers exact up to 2^24, e.g. BERT's position_ids buffer). Write: F32.
// Errors (docs/model-format.md): "safetensors.header" (too short, header size past the end, invalid JSON,
// an entry without dtype/shape/data_offsets), "safetensors.dtype" (a dtype other than those above),
// "safetensors.offsets" (byte range not matching shape x dtype size, past the data, overlapping, or data bytes
// no tensor claims), "safetensors.shape" (a shape whose element count overflows or exceeds the file's data),
// "safetensors.trailing" (bytes after the last tensor's data: the data buffer must be indexed entirely).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace gesture::tensor {

struct Tensor {
  std::string dtype = "F32";   // as stored in the file; values are always float here
  std::vector<int64_t> shape;  // row-major (C order), as PyTorch
  std::vector<float> values;
};

using TensorMap = std::map<std::string, Tensor>;

struct SafetensorsFile {
  TensorMap tensors;
  std::map<std::string, std::string> metadata;
};

SafetensorsFile ReadSafetensors(const std::string& path);
// Parses a whole file already in memory; `path` only names it in errors.
SafetensorsFile ParseSafetensors(const std::string& bytes, const std::string& path);
// Writes every tensor as F32 (whatever its dtype field says), atomically. Throws "safetensors.shape" when a
// tensor's values do not match its shape.
void WriteSafetensors(const std::string& path, const TensorMap& tensors,
                      const std::map<std::string, std::string>& metadata = {});
std::string SerializeSafetensors(const TensorMap& tensors, const std::map<std::string, std::string>& metadata = {});

int64_t ElementCount(const std::vector<int64_t>& shape);
std::string ShapeString(const std::vector<int64_t>& shape);  // "[128, 256]"

}  // namespace gesture::tensor
