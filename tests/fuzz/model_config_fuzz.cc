// A predictor model's config.json (predictor/config.h, docs/model-format.md): parsed and written back.
#include <nlohmann/json.hpp>

#include "fuzz_support.h"
#include "predictor/config.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text = gesture::fuzz::Bytes(data, size);
  gesture::fuzz::RejectsCleanly([&] {
    const auto config = gesture::predictor::ParseModelConfigText(text, "config.json");
    (void)gesture::predictor::ModelConfigToJson(config).dump();
  });
  return 0;
}
