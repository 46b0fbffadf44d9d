// Which items of a manifest one process renders. Item k (0-based manifest order) belongs to shard k mod N:
// deterministic, independent of --jobs, and every shard gets items from the whole manifest. GL-free.
//
//   Shard s = ParseShard("1/3");                 // the second of three shards
//   Shard s = ShardFromEnvironment(std::getenv);  // --shard auto: Slurm job array or Kubernetes Indexed Job
//   if (s.Owns(item.index)) ...
#pragma once

#include <functional>
#include <string>

namespace gesture::batch {

struct Shard {
  int index = 0;  // 0 <= index < count
  int count = 1;
  bool Owns(int item_index) const { return item_index % count == index; }
  std::string Name() const { return std::to_string(index) + "/" + std::to_string(count); }
};

// "I/N" with 0 <= I < N (N >= 1). Throws Error "batch.shard" (field shard).
Shard ParseShard(const std::string& text);

// --shard auto, from environment variables (getenv: returns nullptr for unset variables):
//   Slurm job array:          index = (SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN) / SLURM_ARRAY_TASK_STEP,
//                             count = SLURM_ARRAY_TASK_COUNT (MIN defaults to 0, STEP to 1)
//   Kubernetes Indexed Job:   index = JOB_COMPLETION_INDEX, count = GESTURE_SHARD_COUNT (set it to the Job's
//                             completions; Kubernetes does not export it)
// Throws Error "batch.shard" naming the missing or inconsistent variable.
Shard ShardFromEnvironment(const std::function<const char*(const char*)>& getenv);

// "auto" -> ShardFromEnvironment(std::getenv), "" -> 0/1, else ParseShard.
Shard ResolveShard(const std::string& text);

}  // namespace gesture::batch
