// gesture_layering: checks the source tree's layering and keeps docs/architecture.md's module table generated.
//   gesture_layering [--source-root DIR]           print every layering problem and a stale table; exit 1 if any
//   gesture_layering [--source-root DIR] --write   rewrite the module table in docs/architecture.md, then check
//   gesture_layering [--source-root DIR] --table   print the module table only
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>

#include "core/file_util.h"
#include "layering.h"

namespace {

const char* kUsage = "usage: gesture_layering [--source-root DIR] [--write | --table]\n";

}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path root = GESTURE_SOURCE_ROOT;
  bool write = false;
  bool table_only = false;
  for (int k = 1; k < argc; ++k) {
    if (std::strcmp(argv[k], "--source-root") == 0 && k + 1 < argc) {
      root = argv[++k];
    } else if (std::strcmp(argv[k], "--write") == 0) {
      write = true;
    } else if (std::strcmp(argv[k], "--table") == 0) {
      table_only = true;
    } else {
      std::cerr << kUsage;
      return 2;
    }
  }
  const auto tree = gesture::layering::ReadSourceTree(root);
  const std::string table = gesture::layering::ModuleTable(tree);
  if (table_only) {
    std::cout << table;
    return 0;
  }
  try {
    const std::string doc_path = (root / "docs" / "architecture.md").string();
    const std::string doc = gesture::ReadFile(doc_path);
    std::string updated;
    std::string problem;
    if (!gesture::layering::ReplaceModuleTable(doc, table, &updated, &problem)) {
      std::cerr << doc_path << ": " << problem << "\n";
      return 1;
    }
    if (write && updated != doc) {
      gesture::WriteFileAtomic(doc_path, updated);
      std::cout << "wrote the module table of " << doc_path << "\n";
    } else if (!write && updated != doc) {
      std::cerr << doc_path
                << ": the module table differs from the one generated from src/; regenerate it with: " << argv[0]
                << " --write\n";
    }
    int count = 0;
    for (const auto& line : gesture::layering::CheckLayering(tree)) {
      std::cerr << line << "\n";
      ++count;
    }
    if (count > 0) std::cerr << count << " layering problem(s)\n";
    return count > 0 || (!write && updated != doc) ? 1 : 0;
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
}
