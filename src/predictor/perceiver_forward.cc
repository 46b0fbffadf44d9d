// The optimized forward: the tile kernel (one word's or one tile's pass through the network on the gemm kernel)
// and Forward (the sentence part, then the words in one parallel region).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/error.h"
#include "predictor/perceiver.h"
#include "predictor/perceiver_kernels.h"
#include "predictor/row_math.h"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace gesture::predictor {
namespace {

template <typename M>
void GeluInPlace(M&& x) {
  const int cols = static_cast<int>(x.cols());
  for (Eigen::Index r = 0; r < x.rows(); ++r) rows::GeluInPlace(x.row(r).data(), cols);
}

// x.row(r) /= divisors(r)
template <typename M, typename V>
void DivideRows(M&& x, const V& divisors) {
  const int cols = static_cast<int>(x.cols());
  for (Eigen::Index r = 0; r < x.rows(); ++r) rows::Scale(x.row(r).data(), cols, 1.0f / divisors(r));
}

// s = exp(s - rowmax), row_max and row_sum = each row's maximum and the sum of its new values: the softmax without
// the division, which callers apply to the (narrower) product P V instead.
template <typename M, typename V>
void ExpRowsInPlace(M&& s, V& row_max, V& row_sum) {
  const int cols = static_cast<int>(s.cols());
  for (Eigen::Index r = 0; r < s.rows(); ++r) {
    float* row = s.row(r).data();
    row_max(r) = rows::Max(row, cols);
    row_sum(r) = rows::ExpShiftedInPlace(row, cols, row_max(r));
  }
}

template <typename M, typename V>
void SoftmaxRowsInPlace(M&& s, V& row_max, V& row_sum) {
  ExpRowsInPlace(s, row_max, row_sum);
  DivideRows(s, row_sum);
}

// out = x W^T + b (accumulate: out += x W^T + b; no bias when `bias` is null or empty) on the packed kernel; x and
// out are row-major blocks (rows contiguous, any row stride) of matching shapes. W: packed once (the model's
// weights) or per call (attention operands, PackBlock).
template <typename In, typename Out>
void Product(const In& x, const gemm::PackedView& w, Out&& out, bool accumulate = false,
             const RowVector* bias = nullptr) {
  eigen_assert(x.cols() == w.in && out.cols() == w.out && out.rows() == x.rows());
  gemm::LinearForward({x.data(), static_cast<int>(x.rows()), static_cast<int>(x.outerStride())}, w,
                      bias && bias->size() ? bias->data() : nullptr, {out.data(), static_cast<int>(out.outerStride())},
                      accumulate);
}
template <typename In, typename Out>
void Linear(const In& x, const gemm::PackedWeights& w, const RowVector& bias, Out&& out, bool accumulate = false) {
  Product(x, w.view(), std::forward<Out>(out), accumulate, &bias);
}

// The first 64-byte aligned float of `buffer` (its owner allocates at least 15 floats of slack for this).
float* Aligned64(std::vector<float>& buffer) {
  const auto p = reinterpret_cast<uintptr_t>(buffer.data());
  return reinterpret_cast<float*>((p + 63) / 64 * 64);
}
// The tile's operand buffer, 64-byte aligned.
float* Operand(PerceiverState::Tile& t) { return Aligned64(t.operand); }

// Packs a row-major block (transposed: as its transpose) for Product.
template <typename B>
gemm::PackedView PackBlock(const B& b, bool transposed, float* buffer) {
  const int rows = static_cast<int>(b.rows()), cols = static_cast<int>(b.cols());
  return transposed ? gemm::Pack(b.data(), cols, rows, static_cast<int>(b.outerStride()), true, buffer)
                    : gemm::Pack(b.data(), rows, cols, static_cast<int>(b.outerStride()), false, buffer);
}

// z += FFN(LN(z)) for the rows of z (a latent block); the tile's normed and hidden rows are scratch.
template <typename Z>
void FeedForward(const FeedForwardWeights& f, const PackedFeedForward& p, float eps, Z&& z, PerceiverState::Tile& t) {
  const Eigen::Index rows = z.rows();
  auto nr = t.normed.topRows(rows);
  auto hr = t.hidden.topRows(rows).leftCols(f.fc1.weight.rows());
  detail::LayerNormRows(z, f.norm, eps, nr);
  Linear(nr, p.fc1, f.fc1.bias, hr);
  GeluInPlace(hr);
  Linear(hr, p.fc2, f.fc2.bias, z, true);
}

// The word block of a first-layer softmax whose sentence block is cached (row max m_s, exp-sum l_s): with
// m = max(m_s, row max of S_w), scores become exp(S_w - m), row_scale = exp(m_s - m) and
// row_sum = rowsum exp(S_w - m) + row_scale l_s (the online-softmax merge). Vectors sized as the score rows.
template <typename S, typename C, typename V>
void MergeWithSentence(S&& scores, const C& sentence_max, const C& sentence_sum, V&& row_max, V&& row_scale,
                       V&& row_sum) {
  const int cols = static_cast<int>(scores.cols());
  for (Eigen::Index r = 0; r < scores.rows(); ++r) {
    float* row = scores.row(r).data();
    row_max(r) = std::max(rows::Max(row, cols), sentence_max(r));
    row_scale(r) = std::exp(sentence_max(r) - row_max(r));
    row_sum(r) = rows::ExpShiftedInPlace(row, cols, row_max(r)) + row_scale(r) * sentence_sum(r);
  }
}

// Column sums of rows [begin, end) of x into `sum`, row by row (a fixed order).
template <typename X, typename S>
void SumRows(const X& x, Eigen::Index begin, Eigen::Index end, S&& sum) {
  sum.setZero();
  for (Eigen::Index r = begin; r < end; ++r) sum += x.row(r);
}

}  // namespace

namespace detail {

void FinishWord(const PerceiverModel& model, const Matrix& partial, float* placement_probability, float* intensity) {
  const auto& wt = model.weights();
  const float inv_n = 1.0f / static_cast<float>(model.config().num_latents);
  float p = wt.placement_head.bias(0), i = wt.intensity_head.bias(0);
  for (Eigen::Index k = 0; k < partial.cols(); ++k) {
    const float pooled = (partial(0, k) + partial(1, k)) * inv_n;
    p += pooled * wt.placement_head.weight(0, k);
    i += pooled * wt.intensity_head.weight(0, k);
  }
  *placement_probability = 1.0f / (1.0f + std::exp(-p));
  *intensity = 1.0f / (1.0f + std::exp(-i));
}

// `slot` holds what crosses segments, `t` is this thread's scratch (perceiver_kernels.h).
void ForwardTile(const PerceiverModel& model, const Matrix& first_max, const Matrix& first_sum,
                 const Matrix& first_weighted_values, const std::vector<Matrix>& sentence_keys,
                 const std::vector<Matrix>& sentence_values, PerceiverState::Tile& slot, PerceiverState::Tile& t,
                 const float* words, int num_words, PassPart part, float* placement_probability, float* intensity) {
  const auto& c = model.config();
  const auto& wt = model.weights();
  const float eps = static_cast<float>(c.layer_norm_eps);
  const int n = c.num_latents, d = c.latent_dim, e = c.word_dim, s = c.sentence_dim;
  const int heads_x = c.cross_heads, dh_x = c.cross_head_dim, heads_s = c.self_heads, dh_s = c.self_head_dim();
  const int r0 = part.row_begin, nr = part.row_end - part.row_begin;  // latent rows of each word
  eigen_assert(nr == n || num_words == 1);
  const Eigen::Index rows = static_cast<Eigen::Index>(num_words) * nr;
  const Eigen::Index word_rows = static_cast<Eigen::Index>(num_words) * e;
  int segment = 0;
  auto active = [&] { return part.segment < 0 || part.segment == segment; };

  // Word tokens of the tile (position columns were filled once by the state).
  for (int w = 0; w < num_words; ++w) {
    for (int k = 0; k < e; ++k) t.word_tokens(w * e + k, 0) = words[static_cast<size_t>(w) * e + k];
  }
  auto row_max = t.row_max.head(nr);
  auto row_scale = t.row_scale.head(nr);
  auto row_sum = t.row_sum.head(nr);

  // slot rows of these parts: word w's latent r0 + i is row w * nr + i of the views (nr == N for several words)
  auto z = slot.latents.middleRows(r0, rows);
  for (int l = 0; l < c.depth; ++l) {
    const auto& layer = wt.layers[static_cast<size_t>(l)];
    const auto& x = layer.cross_attn;
    const auto& pl = model.packed().layers[static_cast<size_t>(l)];
    if (active()) {
      auto word_tokens = t.word_tokens.topRows(word_rows);
      auto word_normed = t.word_normed.topRows(word_rows);
      LayerNormRows(word_tokens, x.norm_inputs, eps, word_normed);
      auto attention = t.attention.topRows(rows).leftCols(c.cross_inner());

      if (l == 0 && heads_x == 1) {
        // One cross head (PerceiverModel): per latent only Y, the attention-weighted mean of the normalized
        // tokens, is formed (scores folded through the projections, the cached sentence part merged by the
        // online-softmax rule); z1 and the FFN's first product follow from Y through the folded weights.
        const int tokens = c.token_dim();
        auto weighted = t.attention.topRows(rows).leftCols(tokens);
        auto scores = t.scores.topRows(nr).leftCols(e);
        float* operand = Operand(t);
        for (int w = 0; w < num_words; ++w) {
          const auto word_w = word_normed.middleRows(w * e, e);
          Product(model.first_query_keys().middleRows(r0, nr), PackBlock(word_w, false, operand), scores);
          scores.colwise() += model.first_query_bias().segment(r0, nr);
          MergeWithSentence(scores, first_max.col(0).segment(r0, nr), first_sum.col(0).segment(r0, nr), row_max,
                            row_scale, row_sum);
          auto yw = weighted.middleRows(w * nr, nr);
          yw = row_scale.asDiagonal() * first_weighted_values.middleRows(r0, nr);
          Product(scores, PackBlock(word_w, true, operand), yw, true);
          DivideRows(yw, row_sum);
          z.middleRows(w * nr, nr) = model.first_latents_out().middleRows(r0, nr);
        }
        Linear(weighted, model.packed().first_value_out, RowVector(), z, true);
        // z1 += FFN(LN(z1)) with fc1 folded: hidden = GELU((first_hidden_latents + Y P^T) / sigma + first_hidden_bias)
        for (Eigen::Index r = 0; r < rows; ++r) {
          float mean = 0.0f;
          t.inv_std(r) = rows::MeanInvStd(z.row(r).data(), d, eps, mean);
        }
        auto hidden = t.hidden.topRows(rows).leftCols(c.ffn_width);
        Linear(weighted, model.packed().first_hidden_tokens, RowVector(), hidden);
        const Matrix& hidden_latents = model.first_hidden_latents();
        for (Eigen::Index r = 0; r < rows; ++r)
          rows::ShiftScaleGeluInPlace(hidden.row(r).data(), hidden_latents.row(r0 + r % nr).data(), t.inv_std(r),
                                      model.first_hidden_bias().data(), c.ffn_width);
        Linear(hidden, pl.cross_ffn.fc2, layer.cross_ffn.fc2.bias, z, true);
      } else if (l == 0) {
        Linear(word_normed, pl.k_proj, x.k_proj.bias, t.word_keys.topRows(word_rows));
        Linear(word_normed, pl.v_proj, x.v_proj.bias, t.word_values.topRows(word_rows).leftCols(c.cross_inner()));
        // Merge the cached sentence part with each word's part: softmax over [sentence | word] tokens computed
        // as two blocks sharing one row maximum.
        // products on the kernel, as all of this pass's: a row's result then does not depend on how many rows
        // the part has (PassPart)
        auto scores = t.scores.topRows(nr).leftCols(e);
        float* operand = Operand(t);
        for (int w = 0; w < num_words; ++w) {
          for (int h = 0; h < heads_x; ++h) {
            Product(model.first_queries().block(r0, h * dh_x, nr, dh_x),
                    PackBlock(t.word_keys.block(w * e, h * dh_x, e, dh_x), false, operand), scores);
            MergeWithSentence(scores, first_max.col(h).segment(r0, nr), first_sum.col(h).segment(r0, nr), row_max,
                              row_scale, row_sum);
            auto out = attention.block(w * nr, h * dh_x, nr, dh_x);
            out = row_scale.asDiagonal() * first_weighted_values.block(r0, h * dh_x, nr, dh_x);
            Product(scores, PackBlock(t.word_values.block(w * e, h * dh_x, e, dh_x), true, operand), out, true);
            DivideRows(out, row_sum);
          }
        }
        for (int w = 0; w < num_words; ++w) z.middleRows(w * nr, nr) = wt.latents.middleRows(r0, nr);
        Linear(attention, pl.out_proj, x.out_proj.bias, z, true);
      } else {
        Linear(word_normed, pl.k_proj, x.k_proj.bias, t.word_keys.topRows(word_rows));
        Linear(word_normed, pl.v_proj, x.v_proj.bias, t.word_values.topRows(word_rows).leftCols(c.cross_inner()));
        auto normed = t.normed.topRows(rows);
        auto queries = slot.queries.middleRows(r0, rows).leftCols(c.cross_inner());  // the word's: t's may be a slot
        LayerNormRows(z, x.norm_latents, eps, normed);
        Linear(normed, pl.q_proj, pl.q_bias, queries);  // pre-scaled by 1/sqrt(head_dim)
        const auto& sk = sentence_keys[static_cast<size_t>(l)];
        const auto& sv = sentence_values[static_cast<size_t>(l)];
        auto scores = t.scores.topRows(nr).leftCols(s + e);
        float* operand = Operand(t);
        for (int w = 0; w < num_words; ++w) {
          for (int h = 0; h < heads_x; ++h) {
            auto q = queries.block(w * nr, h * dh_x, nr, dh_x);
            Product(q, PackBlock(sk.middleCols(h * dh_x, dh_x), false, operand), scores.leftCols(s));
            Product(q, PackBlock(t.word_keys.block(w * e, h * dh_x, e, dh_x), false, operand), scores.rightCols(e));
            SoftmaxRowsInPlace(scores, row_max, row_sum);
            auto out = attention.block(w * nr, h * dh_x, nr, dh_x);
            Product(scores.leftCols(s), PackBlock(sv.middleCols(h * dh_x, dh_x), true, operand), out);
            Product(scores.rightCols(e), PackBlock(t.word_values.block(w * e, h * dh_x, e, dh_x), true, operand), out,
                    true);
          }
        }
        Linear(attention, pl.out_proj, x.out_proj.bias, z, true);
      }
      if (!(l == 0 && heads_x == 1)) FeedForward(layer.cross_ffn, pl.cross_ffn, eps, z, t);
    }

    for (size_t b = 0; b < layer.self_blocks.size(); ++b) {
      const auto& block = layer.self_blocks[b];
      const auto& pb = pl.self_blocks[b];
      // queries, keys and values cross into the next segment: they live in the slot. Keys and values alternate
      // between two buffers from block to block: the next block's are written in the segment that still reads these.
      auto queries = slot.queries.middleRows(r0, rows).leftCols(d);
      Matrix& keys = segment % 2 == 0 ? slot.keys : slot.keys_odd;
      Matrix& values = segment % 2 == 0 ? slot.values : slot.values_odd;
      if (active()) {
        auto normed = t.normed.topRows(rows);
        LayerNormRows(z, block.attn.norm, eps, normed);
        Linear(normed, pb.q_proj, pb.q_bias, queries);  // pre-scaled by 1/sqrt(head_dim)
        Linear(normed, pb.k_proj, block.attn.k_proj.bias, keys.middleRows(r0, rows));
        Linear(normed, pb.v_proj, block.attn.v_proj.bias, values.middleRows(r0, rows));
      }
      ++segment;  // the attention core: every latent row's keys and values of the word
      if (active()) {
        auto attention_s = t.attention.topRows(rows).leftCols(d);
        auto scores = t.scores.topRows(nr).leftCols(n);
        float* operand = Operand(t);
        for (int w = 0; w < num_words; ++w) {
          for (int h = 0; h < heads_s; ++h) {
            Product(queries.block(w * nr, h * dh_s, nr, dh_s),
                    PackBlock(keys.block(w * n, h * dh_s, n, dh_s), false, operand), scores);
            ExpRowsInPlace(scores, row_max, row_sum);
            auto out = attention_s.block(w * nr, h * dh_s, nr, dh_s);
            Product(scores, PackBlock(values.block(w * n, h * dh_s, n, dh_s), true, operand), out);
            DivideRows(out, row_sum);
          }
        }
        Linear(attention_s, pb.out_proj, block.attn.out_proj.bias, z, true);
        FeedForward(block.ffn, pb.ffn, eps, z, t);
      }
    }
  }
  if (!active()) return;

  // the final LayerNorm and the mean pool's partial sums over the two halves of the latent rows
  auto normed = t.normed.topRows(rows);
  LayerNormRows(z, wt.final_norm, eps, normed);
  const int half = PoolHalf(c);
  if (part.segment >= 0) {  // one segment of one word: its rows are within one half
    SumRows(normed, 0, nr, slot.partial.row(r0 < half ? 0 : 1));
    return;
  }
  for (int w = 0; w < num_words; ++w) {
    SumRows(normed, static_cast<Eigen::Index>(w) * n, static_cast<Eigen::Index>(w) * n + half, t.partial.row(0));
    SumRows(normed, static_cast<Eigen::Index>(w) * n + half, static_cast<Eigen::Index>(w + 1) * n, t.partial.row(1));
    FinishWord(model, t.partial, placement_probability + w, intensity + w);
  }
}

}  // namespace detail

namespace {

// Splits [0, total) into `parts` contiguous near-equal ranges; returns range `index`.
std::pair<int, int> Share(int total, int parts, int index) {
  const int64_t begin = static_cast<int64_t>(total) * index / parts,
                end = static_cast<int64_t>(total) * (index + 1) / parts;
  return {static_cast<int>(begin), static_cast<int>(end)};
}

constexpr int kSentenceRowBlocks = 8;  // the first layer's sentence attention, in blocks of latent rows

}  // namespace

void Forward(const PerceiverModel& model, PerceiverState& st, std::span<const float> sentence, const float* words,
             int num_words, std::span<float> placement_probability, std::span<float> intensity) {
  const auto& c = model.config();
  const auto& wt = model.weights();
  if (static_cast<int>(sentence.size()) != c.sentence_dim)
    throw Error("predictor.input", "sentence embedding has " + std::to_string(sentence.size()) +
                                       " numbers, model expects " + std::to_string(c.sentence_dim));
  if (num_words < 0 || static_cast<int>(placement_probability.size()) < num_words ||
      static_cast<int>(intensity.size()) < num_words)
    throw Error("predictor.input", "output spans must hold num_words values");
  if (num_words == 0) return;

  const float eps = static_cast<float>(c.layer_norm_eps);
  const int n = c.num_latents, e = c.word_dim, s = c.sentence_dim, heads_x = c.cross_heads, dh_x = c.cross_head_dim;
  const bool folded = heads_x == 1;
  for (int t = 0; t < s; ++t) st.sentence_tokens_(t, 0) = sentence[static_cast<size_t>(t)];

  // One parallel region: (1) the sentence keys/values, one (layer, K|V) job per thread in turn; (2) the first
  // layer's sentence attention, in a fixed number of blocks of latent rows; (3) the words: one at a time from a
  // shared counter, the last ones cut into tasks any thread may take (RunWordsSplittingTheLast), or with tiles of
  // several words, tiles. Work items are taken dynamically (a thread that the OS deschedules on a busy machine
  // does not hold the other back). Every product of a word's pass runs on the gemm kernel, whose rows do not
  // depend on each other, so a call's results depend neither on which thread ran what nor on the thread count or
  // the tile size, bit for bit (perceiver_test).
  auto body = [&](int tid, int nt) {
    PerceiverState::Tile& t = st.tiles_[static_cast<size_t>(tid)];
#ifdef _OPENMP
#pragma omp for schedule(dynamic, 1)
#endif
    for (int job = 0; job < 2 * c.depth; ++job) {
      const int l = job / 2;
      const auto& x = wt.layers[static_cast<size_t>(l)].cross_attn;
      Matrix& normed = st.sentence_normed_[static_cast<size_t>(job)];
      if (l == 0 && folded) {  // the folded first layer needs only the normalized tokens, packed for both products
        if (job == 0) {
          detail::LayerNormRows(st.sentence_tokens_, x.norm_inputs, eps, normed);
          float* keys = Aligned64(st.sentence_operands_);
          const size_t keys_size = (gemm::PackedSize(s, c.token_dim()) + 15) / 16 * 16;
          st.sentence_score_operand_ = PackBlock(normed, false, keys);
          st.sentence_value_operand_ = PackBlock(normed, true, keys + keys_size);
        }
        continue;
      }
      detail::LayerNormRows(st.sentence_tokens_, x.norm_inputs, eps, normed);
      const auto& pl = model.packed().layers[static_cast<size_t>(l)];
      if (job % 2 == 0) Linear(normed, pl.k_proj, x.k_proj.bias, st.sentence_keys_[static_cast<size_t>(l)]);
      else Linear(normed, pl.v_proj, x.v_proj.bias, st.sentence_values_[static_cast<size_t>(l)]);
    }
    // (implicit barrier) the first layer's sentence attention, in blocks of latent rows
    // as many blocks whatever the thread count, so results do not depend on it (Eigen's products, used with more
    // than one cross head, sum in an order that depends on their shape)
    const int row_blocks = std::min(n, kSentenceRowBlocks);
#ifdef _OPENMP
#pragma omp for schedule(dynamic, 1)
#endif
    for (int block = 0; block < row_blocks; ++block) {
      const auto [r0, r1] = Share(n, row_blocks, block);
      const Eigen::Index nr = r1 - r0;
      if (nr == 0) continue;
      auto scores = t.scores.topRows(nr).leftCols(s);
      auto row_max = t.row_max.head(nr);
      auto row_sum = t.row_sum.head(nr);
      for (int h = 0; h < heads_x; ++h) {
        if (folded) {  // scores through the folded keys (on the kernel, LN(T_s) packed above)
          Product(model.first_query_keys().middleRows(r0, nr), st.sentence_score_operand_, scores);
          scores.colwise() += model.first_query_bias().segment(r0, nr);
        } else {
          scores.noalias() = model.first_queries().block(r0, h * dh_x, nr, dh_x) *
                             st.sentence_keys_[0].middleCols(h * dh_x, dh_x).transpose();
        }
        ExpRowsInPlace(scores, row_max, row_sum);
        st.first_max_.col(h).segment(r0, nr) = row_max;
        st.first_sum_.col(h).segment(r0, nr) = row_sum;
        if (folded)  // the sentence part of Y: exp(S_s - m_s) LN(T_s)
          Product(scores, st.sentence_value_operand_, st.first_weighted_values_.middleRows(r0, nr));
        else
          st.first_weighted_values_.block(r0, h * dh_x, nr, dh_x).noalias() =
              scores * st.sentence_values_[0].middleCols(h * dh_x, dh_x);
      }
    }
    // (implicit barrier) the words
    if (nt > 1 && st.tile_words_ == 1) {
      st.RunWordsSplittingTheLast(model, tid, nt, words, num_words, placement_probability.data(), intensity.data());
      return;
    }
    // in tiles of at most tile_words; with several threads the tile count is a multiple of the thread count, so
    // the shares are even when every thread runs
    int tiles = (num_words + st.tile_words_ - 1) / st.tile_words_;
    if (nt > 1) tiles = std::min(num_words, (tiles + nt - 1) / nt * nt);
#ifdef _OPENMP
#pragma omp for schedule(dynamic, 1) nowait
#endif
    for (int k = 0; k < tiles; ++k) {
      const auto [first, end] = Share(num_words, tiles, k);
      detail::ForwardTile(model, st.first_max_, st.first_sum_, st.first_weighted_values_, st.sentence_keys_,
                          st.sentence_values_, t, t, words + static_cast<size_t>(first) * e, end - first, {-1, 0, n},
                          placement_probability.data() + first, intensity.data() + first);
    }
  };
  const int threads = std::clamp(Eigen::nbThreads(), 1, static_cast<int>(st.tiles_.size()));
  st.queue_->next_word.store(0, std::memory_order_relaxed);
  st.queue_->published.store(0, std::memory_order_relaxed);
  for (size_t k = 0; k < st.tiles_.size(); ++k) {
    PerceiverState::Split& split = st.queue_->splits[k];
    split.claim.store(PerceiverState::Split::kNoWord, std::memory_order_relaxed);
    split.done.store(0, std::memory_order_relaxed);
  }
#ifdef _OPENMP
  if (threads > 1 && !omp_in_parallel()) {
#pragma omp parallel num_threads(threads)
    body(omp_get_thread_num(), omp_get_num_threads());
    return;
  }
#endif
  body(0, 1);
}

}  // namespace gesture::predictor
