// Shard selection: I/N parsing, item k -> shard k mod N, and --shard auto from Slurm / Kubernetes variables.
#include "batch/shard.h"

#include <gtest/gtest.h>

#include <map>
#include <set>

#include "core/error.h"

namespace gesture::batch {
namespace {

using Env = std::map<std::string, std::string>;

Shard FromEnv(const Env& env) {
  return ShardFromEnvironment([&](const char* name) -> const char* {
    const auto it = env.find(name);
    return it == env.end() ? nullptr : it->second.c_str();
  });
}

std::string EnvError(const Env& env) {
  try {
    FromEnv(env);
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "batch.shard");
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return "";
}

TEST(ShardTest, ParsesIndexOverCount) {
  const Shard s = ParseShard("2/3");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 3);
  EXPECT_EQ(s.Name(), "2/3");
  for (const char* bad : {"3/3", "1/0", "-1/3", "1", "a/b", "1/3x", ""}) {
    EXPECT_THROW(ParseShard(bad), Error) << bad;
  }
  EXPECT_EQ(ResolveShard("").count, 1);
}

TEST(ShardTest, ItemKBelongsToShardKModN) {
  const int n = 3;
  std::set<int> seen;
  for (int i = 0; i < n; ++i) {
    const Shard s{i, n};
    for (int k = 0; k < 10; ++k) {
      EXPECT_EQ(s.Owns(k), k % n == i);
      if (s.Owns(k)) {
        EXPECT_TRUE(seen.insert(k).second) << "item " << k << " in two shards";
      }
    }
  }
  EXPECT_EQ(seen.size(), 10u);
  EXPECT_TRUE(Shard{}.Owns(7));
}

TEST(ShardTest, SlurmArrayUsesIdMinusMinOverStep) {
  Shard s = FromEnv({{"SLURM_ARRAY_TASK_ID", "2"}, {"SLURM_ARRAY_TASK_COUNT", "3"}, {"SLURM_ARRAY_TASK_MIN", "0"}});
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 3);
  s = FromEnv({{"SLURM_ARRAY_TASK_ID", "5"}, {"SLURM_ARRAY_TASK_COUNT", "3"}, {"SLURM_ARRAY_TASK_MIN", "4"}});
  EXPECT_EQ(s.index, 1);  // --array=4-6
  s = FromEnv({{"SLURM_ARRAY_TASK_ID", "14"},
               {"SLURM_ARRAY_TASK_COUNT", "4"},
               {"SLURM_ARRAY_TASK_MIN", "10"},
               {"SLURM_ARRAY_TASK_STEP", "2"}});
  EXPECT_EQ(s.index, 2);  // --array=10-16:2
  EXPECT_EQ(s.count, 4);
  EXPECT_NE(EnvError({{"SLURM_ARRAY_TASK_ID", "2"}}).find("SLURM_ARRAY_TASK_COUNT: not set"), std::string::npos);
  EXPECT_NE(EnvError({{"SLURM_ARRAY_TASK_ID", "9"}, {"SLURM_ARRAY_TASK_COUNT", "3"}}).find("--array=0-2"),
            std::string::npos);
  EXPECT_NE(EnvError({{"SLURM_ARRAY_TASK_ID", "x"}, {"SLURM_ARRAY_TASK_COUNT", "3"}}).find("non-negative integer"),
            std::string::npos);
}

TEST(ShardTest, KubernetesIndexedJobNeedsTheCountVariable) {
  const Shard s = FromEnv({{"JOB_COMPLETION_INDEX", "1"}, {"GESTURE_SHARD_COUNT", "4"}});
  EXPECT_EQ(s.index, 1);
  EXPECT_EQ(s.count, 4);
  EXPECT_NE(EnvError({{"JOB_COMPLETION_INDEX", "1"}}).find("GESTURE_SHARD_COUNT: not set"), std::string::npos);
  EXPECT_NE(EnvError({{"JOB_COMPLETION_INDEX", "4"}, {"GESTURE_SHARD_COUNT", "4"}}).find("not below"),
            std::string::npos);
}

TEST(ShardTest, AutoWithoutAnArrayIsAClearError) {
  const std::string e = EnvError({});
  EXPECT_NE(e.find("SLURM_ARRAY_TASK_ID"), std::string::npos) << e;
  EXPECT_NE(e.find("JOB_COMPLETION_INDEX"), std::string::npos) << e;
  EXPECT_EQ(e.rfind("[gesture.batch.shard] shard: 'auto' found neither", 0), 0u) << e;
}

// The module names its own field; `gesture batch` prints it as --shard (src/cli/flag_wording.h).
TEST(ShardTest, ABadShardNamesTheShardField) {
  try {
    ParseShard("3/3");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "[gesture.batch.shard] shard: the shard index must be below the count (0-based: 0/3 .. 2/3), got '3/3'");
  }
}

}  // namespace
}  // namespace gesture::batch
