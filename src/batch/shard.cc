#include "batch/shard.h"

#include <cstdlib>
#include <regex>

#include "core/error.h"

namespace gesture::batch {
namespace {

[[noreturn]] void Fail(const std::string& field, const std::string& message) {
  throw Error("batch.shard", message, {.field = field});
}

// A non-negative decimal integer from an environment variable.
long EnvInt(const std::function<const char*(const char*)>& getenv, const char* name, long fallback, bool required,
            const std::string& why) {
  const char* value = getenv(name);
  if (value == nullptr || *value == '\0') {
    if (required) Fail(name, "not set; " + why);
    return fallback;
  }
  static const std::regex kInt(R"(\d{1,9})");
  if (!std::regex_match(value, kInt)) Fail(name, std::string("expected a non-negative integer, got '") + value + "'");
  return std::atol(value);
}

}  // namespace

Shard ParseShard(const std::string& text) {
  static const std::regex kShard(R"((\d{1,9})/(\d{1,9}))");
  std::smatch match;
  if (!std::regex_match(text, match, kShard)) {
    Fail("shard", "expected I/N (shard I of N, 0 <= I < N) or 'auto', got '" + text + "'");
  }
  Shard shard{std::stoi(match[1]), std::stoi(match[2])};
  if (shard.count < 1) Fail("shard", "the shard count must be at least 1, got '" + text + "'");
  if (shard.index >= shard.count) {
    Fail("shard", "the shard index must be below the count (0-based: 0/" + std::to_string(shard.count) + " .. " +
                      std::to_string(shard.count - 1) + "/" + std::to_string(shard.count) + "), got '" + text + "'");
  }
  return shard;
}

Shard ShardFromEnvironment(const std::function<const char*(const char*)>& getenv) {
  const char* slurm_id = getenv("SLURM_ARRAY_TASK_ID");
  if (slurm_id != nullptr && *slurm_id != '\0') {
    const std::string why = "a Slurm job array sets it (sbatch --array=0-<N-1>)";
    const long id = EnvInt(getenv, "SLURM_ARRAY_TASK_ID", 0, true, why);
    const long count = EnvInt(getenv, "SLURM_ARRAY_TASK_COUNT", 0, true, why);
    const long min = EnvInt(getenv, "SLURM_ARRAY_TASK_MIN", 0, false, why);
    const long step = EnvInt(getenv, "SLURM_ARRAY_TASK_STEP", 1, false, why);
    if (count < 1) Fail("SLURM_ARRAY_TASK_COUNT", "must be at least 1");
    if (step < 1) Fail("SLURM_ARRAY_TASK_STEP", "must be at least 1");
    if (id < min || (id - min) % step != 0 || (id - min) / step >= count) {
      Fail("SLURM_ARRAY_TASK_ID", "task " + std::to_string(id) + " is not one of " + std::to_string(count) +
                                      " evenly spaced tasks from " + std::to_string(min) + " (step " +
                                      std::to_string(step) + "); use a range such as --array=0-" +
                                      std::to_string(count - 1) + " (a list like 1,4,9 cannot be mapped to shards)");
    }
    return {static_cast<int>((id - min) / step), static_cast<int>(count)};
  }
  const char* k8s_index = getenv("JOB_COMPLETION_INDEX");
  if (k8s_index != nullptr && *k8s_index != '\0') {
    const long index = EnvInt(getenv, "JOB_COMPLETION_INDEX", 0, true, "");
    const long count = EnvInt(getenv, "GESTURE_SHARD_COUNT", 0, true,
                              "a Kubernetes Indexed Job sets JOB_COMPLETION_INDEX but not the number of completions: "
                              "set GESTURE_SHARD_COUNT to the Job's spec.completions");
    if (count < 1) Fail("GESTURE_SHARD_COUNT", "must be at least 1");
    if (index >= count) {
      Fail("JOB_COMPLETION_INDEX", std::to_string(index) + " is not below GESTURE_SHARD_COUNT=" +
                                       std::to_string(count) + " (set it to the Job's spec.completions)");
    }
    return {static_cast<int>(index), static_cast<int>(count)};
  }
  Fail("shard",
       "'auto' found neither a Slurm job array (SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_COUNT) nor a "
       "Kubernetes Indexed Job (JOB_COMPLETION_INDEX with GESTURE_SHARD_COUNT); give the shard as I/N instead");
}

Shard ResolveShard(const std::string& text) {
  if (text.empty()) return {};
  if (text == "auto") return ShardFromEnvironment([](const char* name) { return std::getenv(name); });
  return ParseShard(text);
}

}  // namespace gesture::batch
