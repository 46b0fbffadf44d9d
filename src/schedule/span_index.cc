#include "schedule/span_index.h"

#include <algorithm>

namespace gesture::schedule {

namespace {
thread_local size_t candidates_on_this_thread = 0;
}  // namespace

void SpanIndex::Add(double begin, double end) {
  latest_begin_.push_back(latest_begin_.empty() ? begin : std::max(latest_begin_.back(), begin));
  latest_end_.push_back(latest_end_.empty() ? end : std::max(latest_end_.back(), end));
}

SpanIndex::Range SpanIndex::Candidates(double t) const {
  // The first span with begin > t is the first whose prefix holds one (a NaN t: none, the scan goes to the end).
  const auto last =
      std::partition_point(latest_begin_.begin(), latest_begin_.end(), [t](double b) { return !(b > t); });
  // Every span of a prefix whose latest end is <= t has ended (a NaN t: none has).
  const auto ended = std::partition_point(latest_end_.begin(), latest_end_.end(), [t](double e) { return e <= t; });
  const size_t last_index = static_cast<size_t>(last - latest_begin_.begin());
  const Range r{std::min(static_cast<size_t>(ended - latest_end_.begin()), last_index), last_index};
  candidates_on_this_thread += r.last - r.first;
  return r;
}

size_t SpanIndex::CandidatesOnThisThread() { return candidates_on_this_thread; }

}  // namespace gesture::schedule
