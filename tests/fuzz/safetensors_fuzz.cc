// safetensors (tensor/safetensors.h, docs/model-format.md): parsed from bytes, and a parsed file re-serialized.
#include "fuzz_support.h"
#include "tensor/safetensors.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes = gesture::fuzz::Bytes(data, size);
  gesture::fuzz::RejectsCleanly([&] {
    const auto file = gesture::tensor::ParseSafetensors(bytes, "fuzz.safetensors");
    for (const auto& [name, t] : file.tensors) (void)gesture::tensor::ShapeString(t.shape);
    (void)gesture::tensor::SerializeSafetensors(file.tensors, file.metadata);
  });
  return 0;
}
