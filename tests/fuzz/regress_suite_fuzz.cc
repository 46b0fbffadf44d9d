// A regression suite's suite.json (regress/suite.h, docs/regression.md): written into a scratch suite folder and
// read by LoadSuite, the one reader of that file (it takes a folder, so the bytes go through the file).
#include "fuzz_support.h"
#include "regress/suite.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const gesture::fuzz::ScratchFile file("suite.json");
  file.Write(data, size);
  gesture::fuzz::RejectsCleanly([&] {
    const auto suite = gesture::regress::LoadSuite(file.dir());
    for (const auto& c : suite.cases) (void)suite.GoldenDir(c);
  });
  return 0;
}
