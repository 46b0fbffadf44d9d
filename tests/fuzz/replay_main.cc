// Replays inputs through a fuzz target without libFuzzer, in the normal build (ctest fuzz_replay.<name>):
//   fuzz_replay_<name> PATH...   every regular file of each folder PATH (not recursive), or PATH itself when a file
// Runs LLVMFuzzerTestOneInput on each, in name order. The target catches gesture::Error (a clean rejection); any
// other exception escaping it is reported with the input's path and makes the run fail (exit 1), and a crash
// ends it as a crash would end the program. A PATH that does not exist fails too, so a moved corpus is noticed.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  std::vector<fs::path> inputs;
  for (int i = 1; i < argc; ++i) {
    const fs::path path = argv[i];
    std::error_code ec;
    if (fs::is_directory(path, ec)) {
      for (const auto& entry : fs::directory_iterator(path))
        if (entry.is_regular_file()) inputs.push_back(entry.path());
    } else if (fs::is_regular_file(path, ec)) {
      inputs.push_back(path);
    } else {
      std::fprintf(stderr, "fuzz_replay: no such file or folder: %s\n", path.c_str());
      return 2;
    }
  }
  std::sort(inputs.begin(), inputs.end());
  int failures = 0;
  for (const fs::path& path : inputs) {
    std::ifstream in(path, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in.good() && !in.eof()) {
      std::fprintf(stderr, "fuzz_replay: cannot read %s\n", path.c_str());
      return 2;
    }
    // The last input is named before each run, so a crash's log says which one it was.
    std::fprintf(stderr, "fuzz_replay: %s\n", path.c_str());
    try {
      LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "FAIL %s: exception escaped the reader: %s\n", path.c_str(), e.what());
      ++failures;
    } catch (...) {
      std::fprintf(stderr, "FAIL %s: a non-std exception escaped the reader\n", path.c_str());
      ++failures;
    }
  }
  std::printf("fuzz_replay: %zu inputs, %d failed\n", inputs.size(), failures);
  if (inputs.empty()) {
    std::fprintf(stderr, "fuzz_replay: no inputs\n");
    return 2;
  }
  return failures ? 1 : 0;
}
