// Internal to the engine: what the tile kernel (perceiver_forward.cc) shares with the model's folding and the word
// scheduler (the row-wise LayerNorm, the parts a word's pass is cut into, the pool's halves, a word's outputs).
// Templates and one-line functions are defined here so that every caller can inline them.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "predictor/perceiver.h"
#include "predictor/row_math.h"

namespace gesture::predictor::detail {

// Row-major blocks (rows contiguous), row by row through row_math.h.
template <typename In, typename Out>
void LayerNormRows(const In& x, const LayerNormWeights& w, float eps, Out&& out) {
  const int cols = static_cast<int>(x.cols());
  for (Eigen::Index r = 0; r < x.rows(); ++r)
    rows::LayerNorm(x.row(r).data(), cols, w.weight.data(), w.bias.data(), eps, out.row(r).data());
}

// Which part of the words' pass ForwardTile runs. The pass is cut at every self-attention core (which needs the
// keys and values of all latent rows of a word) into segments; everything else is row-wise. A part is one segment
// (or all of them) for latent rows [row_begin, row_end) of each word.
struct PassPart {
  int segment = -1;  // -1: every segment
  int row_begin = 0, row_end = 0;
};

inline int PassSegments(const ArchitectureConfig& c) { return c.depth * c.self_blocks_per_depth + 1; }

// The latent rows whose LayerNorm outputs one partial sum of the mean pool covers: [0, N/2) and [N/2, N). Both the
// whole pass and the split one (Forward) sum the same rows in the same order, so results do not depend on which.
inline int PoolHalf(const ArchitectureConfig& c) { return c.num_latents / 2; }

// placement probability and intensity from the mean pool's two partial sums (rows of `partial`); out of line, as
// the kernel and the scheduler both call it once per word
void FinishWord(const PerceiverModel& model, const Matrix& partial, float* placement_probability, float* intensity);

// One part of the pass for the words of one tile (the sentence part is in the caller's arrays). `slot` holds what
// crosses segments (latents, queries, keys, values, the pool's partial sums); `t` is this thread's scratch (the
// same tile when one thread runs the whole pass). A part of fewer rows than N is for a single word. The whole
// pass (segment -1) writes the outputs; a split one leaves its pool partial in slot.partial.row(half) for
// FinishWord.
void ForwardTile(const PerceiverModel& model, const Matrix& first_max, const Matrix& first_sum,
                 const Matrix& first_weighted_values, const std::vector<Matrix>& sentence_keys,
                 const std::vector<Matrix>& sentence_values, PerceiverState::Tile& slot, PerceiverState::Tile& t,
                 const float* words, int num_words, PassPart part, float* placement_probability, float* intensity);

}  // namespace gesture::predictor::detail
