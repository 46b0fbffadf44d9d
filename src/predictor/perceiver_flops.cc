// CountFlops: matrix-product FLOPs per word, of the network as defined and of what Forward executes.
#include <algorithm>

#include "predictor/perceiver.h"

namespace gesture::predictor {

FlopCount CountFlops(const ArchitectureConfig& c, int words_per_sentence) {
  const double n = c.num_latents, d = c.latent_dim, inner = c.cross_inner(), tokens = c.token_dim();
  const double m = c.input_tokens(), s = c.sentence_dim, e = c.word_dim, f = c.ffn_width;
  const double w = std::max(1, words_per_sentence);
  const double ffn = 2.0 * 2.0 * n * d * f;
  const double self_block = 4.0 * 2.0 * n * d * d + 2.0 * 2.0 * n * n * d + ffn;
  const double blocks = c.self_blocks_per_depth;
  FlopCount out;
  // model: every layer projects all M tokens to K and V, queries, scores + weighted sum, out projection
  const double cross = 2.0 * 2.0 * m * tokens * inner + 2.0 * n * d * inner + 2.0 * 2.0 * n * m * inner +
                       2.0 * n * inner * d;
  out.model = c.depth * (cross + ffn + blocks * self_block) + 2.0 * 2.0 * d;
  // executed: sentence keys/values (all layers) and first-layer sentence attention shared by w words;
  // first-layer queries once per model (not counted)
  double shared = c.depth * 2.0 * 2.0 * s * tokens * inner + 2.0 * 2.0 * n * s * inner;
  double first = 2.0 * 2.0 * e * tokens * inner + 2.0 * 2.0 * n * e * inner + 2.0 * n * inner * d + ffn;
  if (c.cross_heads == 1) {
    // folded first layer: sentence scores (Q W_k) LN(T_s)^T and its part of Y once per sentence (no first-layer
    // keys/values); per word the scores, Y, z1 = z0' + Y (W_o W_v)^T, and its FFN with fc1 folded to Y P^T
    shared = (c.depth - 1) * 2.0 * 2.0 * s * tokens * inner + 2.0 * 2.0 * n * s * tokens;
    first = 2.0 * 2.0 * n * e * tokens + 2.0 * n * tokens * d + 2.0 * n * tokens * f + 2.0 * n * f * d;
  }
  const double later = 2.0 * 2.0 * e * tokens * inner + 2.0 * n * d * inner + 2.0 * 2.0 * n * m * inner +
                       2.0 * n * inner * d;
  out.executed = shared / w + first + (c.depth - 1) * (later + ffn) + c.depth * blocks * self_block + 2.0 * 2.0 * d;
  return out;
}

}  // namespace gesture::predictor
