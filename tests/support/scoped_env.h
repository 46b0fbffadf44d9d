// An environment variable restored when a test's scope ends, whatever the test set meanwhile.
#pragma once

#include <cstdlib>
#include <optional>
#include <string>

namespace gesture::testing {

class ScopedEnv {
 public:
  // Saves `name`'s value (or that it is unset).
  explicit ScopedEnv(const char* name) : name_(name) {
    if (const char* old = std::getenv(name)) saved_ = old;
  }
  // Saves it, then sets it to `value`.
  ScopedEnv(const char* name, const std::string& value) : ScopedEnv(name) { setenv(name, value.c_str(), 1); }
  ~ScopedEnv() {
    if (saved_) {
      setenv(name_, saved_->c_str(), 1);
    } else {
      unsetenv(name_);
    }
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::optional<std::string> saved_;
};

}  // namespace gesture::testing
