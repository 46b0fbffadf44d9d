#include "cli/output_folder.h"

#include <filesystem>

#include "core/error.h"

namespace gesture::cli {

void EnsureDirectory(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error("io.write", "cannot create output folder: " + ec.message(), {.file = dir});
}

}  // namespace gesture::cli
