// The words of a call on several threads: a shared word counter, and the last words cut into (segment, half of
// the latent rows) tasks that any thread may claim, so no thread waits idle for a word still running.
#include <algorithm>
#include <atomic>
#include <cstdint>

#include "predictor/perceiver.h"
#include "predictor/perceiver_kernels.h"

#if defined(__x86_64__) || defined(_M_X64)
#include <immintrin.h>
#endif

namespace gesture::predictor {
namespace {

void CpuRelax() {
#if defined(__x86_64__) || defined(_M_X64)
  _mm_pause();
#endif
}

}  // namespace

// Words of a call on several threads (tile of one word). Words are claimed one at a time from a shared counter,
// as the whole pass on the claiming thread's tile; but the last `nt` words of the call are each cut into tasks,
// (segment, half of the latent rows) in order, published on their owner's slot, so a thread that runs out of
// words takes the next task of a word still running instead of waiting for it at the region's end (with one
// word per thread, the threads ended a 20-word call ~1.1 ms apart on average, 6% of it). A task waits for the
// tasks of the word's previous segment; the task finishing last turns the pool's partial sums into the outputs.
// Results are the same as the whole pass's, bit for bit (ForwardTile; PassPart).
void PerceiverState::RunWordsSplittingTheLast(const PerceiverModel& model, int tid, int nt, const float* words,
                                              int num_words, float* placement_probability, float* intensity) {
  PerceiverState& st = *this;
  const auto& c = model.config();
  const int n = c.num_latents, e = c.word_dim, half = detail::PoolHalf(c);
  const int tasks = 2 * detail::PassSegments(c);
  const int split_from = std::max(0, num_words - nt);
  Tile& own = st.tiles_[static_cast<size_t>(tid)];
  auto pass = [&](Tile& slot, int word, detail::PassPart part, float* p, float* i) {
    detail::ForwardTile(model, st.first_max_, st.first_sum_, st.first_weighted_values_, st.sentence_keys_,
                        st.sentence_values_, slot, own, words + static_cast<size_t>(word) * e, 1, part, p, i);
  };
  // split k is thread k's: its word's slot is tiles_[k]
  auto run_task = [&](int k, int word, int task) {
    Split& split = st.queue_->splits[static_cast<size_t>(k)];
    const int segment = task / 2;
    while (split.done.load(std::memory_order_acquire) < 2 * segment) CpuRelax();
    Tile& slot = st.tiles_[static_cast<size_t>(k)];
    pass(slot, word, {segment, task % 2 == 0 ? 0 : half, task % 2 == 0 ? half : n}, nullptr, nullptr);
    if (split.done.fetch_add(1, std::memory_order_acq_rel) == tasks - 1)
      detail::FinishWord(model, slot.partial, placement_probability + word, intensity + word);
  };
  auto open = [&](int64_t claim) { return Split::Word(claim) >= 0 && Split::Task(claim) < tasks; };
  // claims and runs split k's tasks until none is left; false when there was none
  auto drain = [&](int k) {
    Split& split = st.queue_->splits[static_cast<size_t>(k)];
    bool ran = false;
    for (int64_t v = split.claim.load(std::memory_order_acquire); open(v);) {
      if (split.claim.compare_exchange_weak(v, v + 1, std::memory_order_acq_rel, std::memory_order_acquire)) {
        run_task(k, Split::Word(v), Split::Task(v));
        ran = true;
        v = split.claim.load(std::memory_order_acquire);
      }
    }
    return ran;
  };
  for (;;) {
    const int w = st.queue_->next_word.fetch_add(1, std::memory_order_relaxed);
    if (w >= num_words) break;
    if (w < split_from) {
      pass(own, w, {-1, 0, n}, placement_probability + w, intensity + w);
      continue;
    }
    Split& split = st.queue_->splits[static_cast<size_t>(tid)];
    // the slot's buffers are reused: every task of this thread's previous split word must have finished
    if (Split::Word(split.claim.load(std::memory_order_relaxed)) >= 0)
      while (split.done.load(std::memory_order_acquire) < tasks) CpuRelax();
    split.done.store(0, std::memory_order_relaxed);
    split.claim.store(static_cast<int64_t>(w) << 32, std::memory_order_release);
    st.queue_->published.fetch_add(1, std::memory_order_release);
    drain(tid);
  }
  // out of words: help the split words still running until every one is published and fully claimed
  const int splits = num_words - split_from;
  for (;;) {
    bool ran = false;
    for (int k = 1; k <= nt; ++k) ran |= drain((tid + k) % nt);
    if (!ran && st.queue_->published.load(std::memory_order_acquire) == splits) {
      bool any_open = false;
      for (int k = 0; k < nt; ++k)
        any_open |= open(st.queue_->splits[static_cast<size_t>(k)].claim.load(std::memory_order_acquire));
      if (!any_open) return;
    }
    if (!ran) CpuRelax();
  }
}

}  // namespace gesture::predictor
