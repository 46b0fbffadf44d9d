#include "schedule/span_index.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace gesture::schedule {
namespace {

struct Span {
  double begin, end;
};

// What a scan of the whole list finds: it stops at the first span with begin > t; spans that have ended at t
// (end <= t) hold nothing.
std::vector<size_t> Holding(const std::vector<Span>& spans, double t) {
  std::vector<size_t> out;
  for (size_t i = 0; i < spans.size(); ++i) {
    if (spans[i].begin > t) break;
    if (t < spans[i].end) out.push_back(i);
  }
  return out;
}

TEST(SpanIndexTest, CandidatesHoldEverySpanAScanFinds) {
  // Nearly sorted by begin, overlapping, ending in any order (one long span among short ones).
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-80.0, 80.0), length(50.0, 900.0);
  std::vector<Span> spans;
  for (int i = 0; i < 400; ++i) {
    const double begin = 300.0 * i + jitter(rng);
    spans.push_back({begin, begin + (i == 37 ? 20000.0 : length(rng))});
  }
  SpanIndex index;
  for (const Span& s : spans) index.Add(s.begin, s.end);
  ASSERT_EQ(index.size(), spans.size());
  for (double t = -500.0; t < 300.0 * 400 + 2000.0; t += 7.3) {
    const SpanIndex::Range r = index.Candidates(t);
    ASSERT_LE(r.first, r.last) << t;
    std::vector<size_t> in_range;
    for (size_t i = r.first; i < r.last; ++i)
      if (spans[i].begin <= t && t < spans[i].end) in_range.push_back(i);
    EXPECT_EQ(in_range, Holding(spans, t)) << t;
    // Where the scan stops.
    size_t stop = 0;
    while (stop < spans.size() && !(spans[stop].begin > t)) ++stop;
    EXPECT_EQ(r.last, stop) << t;
  }
}

TEST(SpanIndexTest, TheRangeStaysShortHoweverLongTheList) {
  SpanIndex index;
  for (int i = 0; i < 100000; ++i) index.Add(300.0 * i, 300.0 * i + 1000.0);  // at most 4 overlap
  for (double t = 0.0; t < 300.0 * 100000; t += 997.0) {
    const SpanIndex::Range r = index.Candidates(t);
    EXPECT_LE(r.last - r.first, 4u) << t;
    EXPECT_GT(r.last, r.first) << t;
  }
}

TEST(SpanIndexTest, EmptyAndOutsideTheSpans) {
  SpanIndex empty;
  EXPECT_EQ(empty.Candidates(10.0).first, 0u);
  EXPECT_EQ(empty.Candidates(10.0).last, 0u);
  SpanIndex index;
  index.Add(100.0, 200.0);
  index.Add(150.0, 250.0);
  EXPECT_EQ(index.Candidates(50.0).last, 0u);              // before every span: nothing to scan
  const SpanIndex::Range after = index.Candidates(250.0);  // every span has ended (end is exclusive)
  EXPECT_EQ(after.first, after.last);
  const SpanIndex::Range both = index.Candidates(199.0);
  EXPECT_EQ(both.first, 0u);
  EXPECT_EQ(both.last, 2u);
  // A NaN instant stops no scan and ends no span: the whole list, as a scan would weigh it.
  const SpanIndex::Range nan = index.Candidates(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(nan.first, 0u);
  EXPECT_EQ(nan.last, 2u);
}

TEST(SpanIndexTest, CountsTheCandidatesItReturns) {
  SpanIndex index;
  index.Add(0.0, 100.0);
  index.Add(50.0, 150.0);
  const size_t before = SpanIndex::CandidatesOnThisThread();
  index.Candidates(75.0);   // both
  index.Candidates(120.0);  // the second
  index.Candidates(500.0);  // none
  EXPECT_EQ(SpanIndex::CandidatesOnThisThread() - before, 3u);
}

}  // namespace
}  // namespace gesture::schedule
