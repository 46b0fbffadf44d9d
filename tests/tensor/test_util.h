// Helpers shared by the tensor tests: temporary directories and error ids.
#pragma once

#include "support/error_id.h"
#include "support/temp_dir.h"

#include <functional>
#include <string>

#include "core/error.h"

namespace gesture::tensor::testing {

inline std::string TempDir() { return gesture::testing::TempDir("tensor"); }
using gesture::testing::WriteBytes;

using gesture::testing::ErrorId;

}  // namespace gesture::tensor::testing
