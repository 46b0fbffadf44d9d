// Which spans of a list can hold an instant, in O(log n): what keeps sampling a long utterance linear in its
// length (docs/scheduling.md, "Cost of long inputs").
// The spans [begin, end) stay in their list's order (gestures by planned stroke, beat runs by time): nearly
// sorted by begin, free to overlap and to end in any order. Candidates(t) is the index range [first, last) that a
// scan of the whole list would find anything in: before `first` every span has ended (end <= t), and `last` is
// where the scan stops, the first span with begin > t. With spans of bounded length the range holds a few spans
// however long the list.
//
//   SpanIndex index;
//   for (const ScheduledGesture& g : gestures) index.Add(g.start_ms, g.end_ms);
//   const SpanIndex::Range r = index.Candidates(t_ms);
//   for (size_t i = r.first; i < r.last; ++i) ...  // the spans that may hold t_ms, in list order
#pragma once

#include <cstddef>
#include <vector>

namespace gesture::schedule {

class SpanIndex {
 public:
  struct Range {
    size_t first = 0;
    size_t last = 0;
  };
  void Add(double begin, double end);
  size_t size() const { return latest_begin_.size(); }
  Range Candidates(double t) const;
  // The spans all Candidates() calls on this thread have returned, together: a test's measure of the work per
  // sample, which must not grow with the length of the list.
  static size_t CandidatesOnThisThread();

 private:
  // The latest begin and the latest end among the first i + 1 spans: both never decrease, so both are searched
  // by bisection.
  std::vector<double> latest_begin_, latest_end_;
};

}  // namespace gesture::schedule
