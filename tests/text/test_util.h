// Small helpers shared by the text tests: a fresh temporary directory per test.
#pragma once

#include "support/temp_dir.h"

#include <gtest/gtest.h>

#include <string>

namespace gesture::text::testing {

inline std::string TempDir() { return gesture::testing::TempDir("text"); }
using gesture::testing::WriteBytes;

}  // namespace gesture::text::testing
