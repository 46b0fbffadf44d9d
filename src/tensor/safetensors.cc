#include "tensor/safetensors.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/file_util.h"
#include "core/json_util.h"

namespace gesture::tensor {
namespace {

float HalfToFloat(uint16_t h) {
  const uint32_t sign = (h & 0x8000u) << 16;
  uint32_t exponent = (h >> 10) & 0x1Fu;
  uint32_t mantissa = h & 0x3FFu;
  uint32_t bits;
  if (exponent == 0) {
    if (mantissa == 0) {
      bits = sign;
    } else {  // subnormal: renormalize
      exponent = 127 - 15 + 1;
      while ((mantissa & 0x400u) == 0) {
        mantissa <<= 1;
        --exponent;
      }
      mantissa &= 0x3FFu;
      bits = sign | (exponent << 23) | (mantissa << 13);
    }
  } else if (exponent == 0x1F) {
    bits = sign | 0x7F800000u | (mantissa << 13);
  } else {
    bits = sign | ((exponent + 127 - 15) << 23) | (mantissa << 13);
  }
  float f;
  std::memcpy(&f, &bits, 4);
  return f;
}

float BFloatToFloat(uint16_t b) {
  const uint32_t bits = static_cast<uint32_t>(b) << 16;
  float f;
  std::memcpy(&f, &bits, 4);
  return f;
}

int DtypeSize(const std::string& dtype) {
  if (dtype == "F32" || dtype == "I32") return 4;
  if (dtype == "F16" || dtype == "BF16" || dtype == "I16") return 2;
  if (dtype == "F64" || dtype == "I64") return 8;
  if (dtype == "I8" || dtype == "U8" || dtype == "BOOL") return 1;
  return 0;
}

template <typename T>
T Raw(const char* src, uint64_t i) {
  T v;
  std::memcpy(&v, src + sizeof(T) * i, sizeof(T));
  return v;
}

}  // namespace

int64_t ElementCount(const std::vector<int64_t>& shape) {
  int64_t n = 1;
  for (int64_t s : shape) {
    if (s < 0 || (s != 0 && n > INT64_MAX / s))
      throw Error("safetensors.shape", "shape " + ShapeString(shape) + " has more elements than an int64 holds");
    n *= s;
  }
  return n;
}

std::string ShapeString(const std::vector<int64_t>& shape) {
  std::string s = "[";
  for (size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + "]";
}

SafetensorsFile ReadSafetensors(const std::string& path) {
  return ParseSafetensors(ReadFile(path, kMaxDataFileBytes), path);
}

SafetensorsFile ParseSafetensors(const std::string& bytes, const std::string& path) {
  if (bytes.size() < 8)
    throw Error("safetensors.header", "file is shorter than the 8-byte header size", {.file = path});
  uint64_t header_size = 0;
  std::memcpy(&header_size, bytes.data(), 8);
  if (header_size > bytes.size() - 8)
    throw Error("safetensors.header",
                "header size " + std::to_string(header_size) + " runs past the end of the " +
                    std::to_string(bytes.size()) + "-byte file",
                {.file = path});
  const nlohmann::json header =
      ParseJsonText(std::string(bytes.begin() + 8, bytes.begin() + 8 + static_cast<std::ptrdiff_t>(header_size)), path,
                    "safetensors.header");
  if (!header.is_object()) throw Error("safetensors.header", "header is not a JSON object", {.file = path});
  const uint64_t data_begin = 8 + header_size;
  const uint64_t data_size = bytes.size() - data_begin;
  SafetensorsFile file;
  std::vector<std::pair<uint64_t, uint64_t>> ranges;
  for (const auto& [name, entry] : header.items()) {
    if (name == "__metadata__") {
      if (!entry.is_object())
        throw Error("safetensors.header", "__metadata__ must be an object", {.file = path, .field = name});
      for (const auto& [k, v] : entry.items()) {
        if (!v.is_string())
          throw Error("safetensors.header", "metadata values must be strings",
                      {.file = path, .field = "__metadata__." + k});
        file.metadata[k] = v.get<std::string>();
      }
      continue;
    }
    if (!entry.is_object() || !entry.contains("dtype") || !entry["dtype"].is_string() || !entry.contains("shape") ||
        !entry["shape"].is_array() || !entry.contains("data_offsets") || !entry["data_offsets"].is_array() ||
        entry["data_offsets"].size() != 2)
      throw Error("safetensors.header", "tensor entry needs \"dtype\", \"shape\" and two \"data_offsets\"",
                  {.file = path, .field = name});
    Tensor t;
    t.dtype = entry["dtype"].get<std::string>();
    // The byte count is formed with checked multiplication (a claimed shape of 2^62 must not wrap around), and
    // the offsets check below bounds it by the bytes the file really holds before anything is allocated.
    uint64_t count = 1;
    bool overflow = false;
    for (const auto& s : entry["shape"]) {
      if (!s.is_number_unsigned())
        throw Error("safetensors.header", "shape entries must be non-negative integers",
                    {.file = path, .field = name + ".shape"});
      const uint64_t extent = s.get<uint64_t>();
      if (extent > static_cast<uint64_t>(INT64_MAX) || (extent != 0 && count > UINT64_MAX / extent)) overflow = true;
      else count *= extent;
      t.shape.push_back(static_cast<int64_t>(std::min<uint64_t>(extent, INT64_MAX)));
    }
    if (overflow) count = 0;
    const int size = DtypeSize(t.dtype);
    if (size == 0)
      throw Error("safetensors.dtype",
                  "unsupported dtype " + t.dtype + " (expected F32, F16, BF16, F64, I64, I32, I16, I8, U8 or BOOL)",
                  {.file = path, .field = name + ".dtype"});
    const auto& off = entry["data_offsets"];
    if (!off[0].is_number_unsigned() || !off[1].is_number_unsigned())
      throw Error("safetensors.header", "data_offsets must be non-negative integers",
                  {.file = path, .field = name + ".data_offsets"});
    const uint64_t begin = off[0].get<uint64_t>(), end = off[1].get<uint64_t>();
    if (overflow || count > UINT64_MAX / static_cast<uint64_t>(size))
      throw Error("safetensors.shape",
                  "shape " + ShapeString(t.shape) + " x " + t.dtype + " overflows a 64-bit byte count (the file has " +
                      std::to_string(data_size) + " data bytes)",
                  {.file = path, .field = name + ".shape"});
    if (end < begin || end > data_size || end - begin != count * static_cast<uint64_t>(size))
      throw Error("safetensors.offsets",
                  "data_offsets [" + std::to_string(begin) + ", " + std::to_string(end) + ") do not hold " +
                      ShapeString(t.shape) + " x " + t.dtype + " within the " + std::to_string(data_size) +
                      " data bytes",
                  {.file = path, .field = name + ".data_offsets"});
    ranges.emplace_back(begin, end);
    t.values.resize(count);
    const char* src = bytes.data() + data_begin + begin;
    for (uint64_t i = 0; i < count; ++i) {
      float& out = t.values[i];
      if (t.dtype == "F32") out = static_cast<float>(Raw<float>(src, i));
      else if (t.dtype == "F64") out = static_cast<float>(Raw<double>(src, i));
      else if (t.dtype == "F16") out = HalfToFloat(Raw<uint16_t>(src, i));
      else if (t.dtype == "BF16") out = BFloatToFloat(Raw<uint16_t>(src, i));
      else if (t.dtype == "I64") out = static_cast<float>(Raw<int64_t>(src, i));
      else if (t.dtype == "I32") out = static_cast<float>(Raw<int32_t>(src, i));
      else if (t.dtype == "I16") out = static_cast<float>(Raw<int16_t>(src, i));
      else if (t.dtype == "I8") out = static_cast<float>(Raw<int8_t>(src, i));
      else out = static_cast<float>(Raw<uint8_t>(src, i));  // U8, BOOL
    }
    file.tensors.emplace(name, std::move(t));
  }
  std::sort(ranges.begin(), ranges.end());
  for (size_t i = 1; i < ranges.size(); ++i) {
    if (ranges[i].first < ranges[i - 1].second && ranges[i].second > ranges[i].first)
      throw Error("safetensors.offsets", "tensor byte ranges overlap", {.file = path});
  }
  // The format indexes the whole data buffer: bytes no tensor claims (junk appended, holes) mean the file is not
  // what its header describes.
  uint64_t covered = 0;
  for (const auto& [begin, end] : ranges) {
    if (begin > covered)
      throw Error("safetensors.offsets",
                  "data bytes [" + std::to_string(covered) + ", " + std::to_string(begin) + ") belong to no tensor",
                  {.file = path});
    covered = std::max(covered, end);
  }
  if (covered != data_size)
    throw Error("safetensors.trailing",
                std::to_string(data_size - covered) + " bytes after the last tensor's data (the header indexes " +
                    std::to_string(covered) + " of " + std::to_string(data_size) + " data bytes)",
                {.file = path});
  return file;
}

std::string SerializeSafetensors(const TensorMap& tensors, const std::map<std::string, std::string>& metadata) {
  nlohmann::ordered_json header = nlohmann::ordered_json::object();
  if (!metadata.empty()) header["__metadata__"] = metadata;
  uint64_t offset = 0;
  for (const auto& [name, t] : tensors) {
    if (static_cast<size_t>(ElementCount(t.shape)) != t.values.size())
      throw Error("safetensors.shape",
                  "tensor has " + std::to_string(t.values.size()) + " values for shape " + ShapeString(t.shape),
                  {.field = name});
    const uint64_t bytes = t.values.size() * 4;
    header[name] = {{"dtype", "F32"}, {"shape", t.shape}, {"data_offsets", {offset, offset + bytes}}};
    offset += bytes;
  }
  std::string json = header.dump();
  while ((json.size() + 8) % 8 != 0) json += ' ';  // keeps the data 8-byte aligned, as the reference writer does
  std::string out(8, '\0');
  const uint64_t n = json.size();
  std::memcpy(out.data(), &n, 8);
  out += json;
  for (const auto& [name, t] : tensors) out.append(reinterpret_cast<const char*>(t.values.data()), t.values.size() * 4);
  return out;
}

void WriteSafetensors(const std::string& path, const TensorMap& tensors,
                      const std::map<std::string, std::string>& metadata) {
  WriteFileAtomic(path, SerializeSafetensors(tensors, metadata));
}

}  // namespace gesture::tensor
