// Helpers shared by the predictor tests: temporary directories, error ids, tiny configs and vectors.
#pragma once

#include "support/error_id.h"
#include "support/temp_dir.h"

#include <gtest/gtest.h>

#include <functional>
#include <random>
#include <string>

#include "core/emotion.h"
#include "core/error.h"
#include "predictor/config.h"
#include "text/word_vectors.h"

namespace gesture::predictor::testing {

inline std::string TempDir() { return gesture::testing::TempDir("predictor"); }
using gesture::testing::WriteBytes;

using gesture::testing::ErrorId;

// A small architecture with the paper's input sizes unless told otherwise.
inline ArchitectureConfig SmallArchitecture(int depth, int blocks, int cross_heads = 1, int self_heads = 2) {
  ArchitectureConfig a;
  a.num_latents = 6;
  a.latent_dim = 8;
  a.cross_heads = cross_heads;
  a.cross_head_dim = 4;
  a.self_heads = self_heads;
  a.depth = depth;
  a.self_blocks_per_depth = blocks;
  a.fourier_bands = 3;
  a.ffn_width = 16;
  return a;
}

// Random 100-d vectors for the words of the test sentences and the eight emotion labels.
inline std::shared_ptr<const text::WordVectors> TestVectors(int dim = 100) {
  std::vector<std::string> words = {"the",  "ball", "was", "huge", "and", "it",  "rolled", "down",
                                    "hill", "do",   "not", "an",   "me",  "big", "small",  "house"};
  for (Emotion e : kAllEmotions) words.emplace_back(EmotionName(e));
  std::mt19937 rng(3);
  std::normal_distribution<float> normal(0.0f, 0.5f);
  std::vector<float> values(words.size() * static_cast<size_t>(dim));
  for (float& v : values) v = normal(rng);
  return std::make_shared<const text::WordVectors>(dim, words, values);
}

}  // namespace gesture::predictor::testing
