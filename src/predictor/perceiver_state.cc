// PerceiverState: Forward's workspace, sized once (the sentence's arrays and one tile of words per thread).
#include <algorithm>
#include <memory>

#include "predictor/perceiver.h"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace gesture::predictor {
namespace {

int MaxThreads() {
#ifdef _OPENMP
  return std::max(omp_get_max_threads(), Eigen::nbThreads());
#else
  return 1;
#endif
}

}  // namespace

PerceiverState::PerceiverState(const PerceiverModel& model, int tile_words, int threads) {
  const auto& c = model.config();
  const int n = c.num_latents, d = c.latent_dim, inner = c.cross_inner(), tokens = c.token_dim();
  const int e = c.word_dim, words = std::max(1, tile_words);
  tile_words_ = words;
  sentence_tokens_.resize(c.sentence_dim, tokens);
  sentence_tokens_.rightCols(tokens - 1) = model.position_features().topRows(c.sentence_dim);
  sentence_normed_.assign(static_cast<size_t>(2 * c.depth), Matrix(c.sentence_dim, tokens));
  sentence_keys_.assign(static_cast<size_t>(c.depth), Matrix(c.sentence_dim, inner));
  sentence_values_.assign(static_cast<size_t>(c.depth), Matrix(c.sentence_dim, inner));
  first_max_.resize(n, c.cross_heads);
  first_sum_.resize(n, c.cross_heads);
  first_weighted_values_.resize(n, c.cross_heads == 1 ? tokens : inner);
  if (c.cross_heads == 1)
    sentence_operands_.resize(gemm::PackedSize(c.sentence_dim, tokens) + gemm::PackedSize(tokens, c.sentence_dim) + 32);
  // score rows 64-byte aligned (a multiple of 16 floats), so the softmax's vector loops need no scalar head or tail
  const int widest = (std::max({c.input_tokens(), n, c.sentence_dim}) + 15) / 16 * 16;
  tiles_.resize(static_cast<size_t>(threads > 0 ? threads : MaxThreads()));
  queue_ = std::make_unique<WordQueue>();
  queue_->splits = std::make_unique<Split[]>(tiles_.size());
  for (Tile& t : tiles_) {
    t.word_tokens.resize(words * e, tokens);
    for (int w = 0; w < words; ++w)
      t.word_tokens.block(w * e, 1, e, tokens - 1) = model.position_features().bottomRows(e);
    t.word_normed.resize(words * e, tokens);
    t.word_keys.resize(words * e, inner);
    t.word_values.resize(words * e, inner);
    t.latents.resize(words * n, d);
    t.normed.resize(words * n, d);
    t.queries.resize(words * n, std::max(d, inner));
    t.keys.resize(words * n, d);
    t.values.resize(words * n, d);
    if (c.depth * c.self_blocks_per_depth > 1) {
      t.keys_odd.resize(words * n, d);
      t.values_odd.resize(words * n, d);
    }
    t.attention.resize(words * n, std::max(d, inner));
    // row stride padded past a multiple of 4 KiB, so the kernel reads fc2's rows in place (gemm.cc)
    const int hidden_stride = (c.ffn_width + 15) / 16 * 16;
    t.hidden.resize(words * n, hidden_stride + (hidden_stride % 1024 == 0 ? 16 : 0));
    t.partial.resize(2, d);
    t.scores.resize(n, widest);
    t.row_max.resize(n);
    t.row_scale.resize(n);
    t.row_sum.resize(n);
    t.inv_std.resize(words * n);
    const int dh = c.self_head_dim();
    const int dh_x = c.cross_head_dim, s = c.sentence_dim;
    t.operand.resize(std::max({gemm::PackedSize(n, dh), gemm::PackedSize(dh, n), gemm::PackedSize(e, tokens),
                               gemm::PackedSize(tokens, e), gemm::PackedSize(s, dh_x), gemm::PackedSize(dh_x, s),
                               gemm::PackedSize(e, dh_x), gemm::PackedSize(dh_x, e)}) +
                     16);
  }
}

}  // namespace gesture::predictor
