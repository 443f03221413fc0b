// The request cycle both drivers share: period, per-attempt deadline, bounded retries, and the
// accounting requests == delivered + lost + (busy ? 1 : 0) under any sequence of events.
#include <gtest/gtest.h>

#include <random>

#include "common/request_cycle.hpp"

namespace dss::drivers {
namespace {

constexpr RequestTiming kTiming{100, 30, 2};

TEST(RequestCycle, StartsOncePerPeriodCountedFromTheRequestStart) {
  RequestCycle c;
  EXPECT_TRUE(c.idle());
  EXPECT_FALSE(c.time_out(1000));  // nothing to time out
  ASSERT_TRUE(c.start_if_due(0, kTiming));
  EXPECT_TRUE(c.sending());
  EXPECT_FALSE(c.start_if_due(1, kTiming));  // one at a time
  c.sent();
  EXPECT_TRUE(c.awaiting());
  c.deliver(20, kTiming);
  EXPECT_TRUE(c.idle());
  EXPECT_FALSE(c.start_if_due(99, kTiming));  // next one a period after the first started
  EXPECT_TRUE(c.start_if_due(100, kTiming));
  c.sent();
  c.deliver(250, kTiming);                    // a slow reply: the next may start at once
  EXPECT_TRUE(c.start_if_due(250, kTiming));
  EXPECT_EQ(c.counters().requests, 3u);
  EXPECT_EQ(c.counters().delivered, 2u);
}

TEST(RequestCycle, RetriesAtMostMaxRetriesThenTheReadingIsLost) {
  RequestCycle c;
  ASSERT_TRUE(c.start_if_due(0, kTiming));
  c.sent();
  EXPECT_FALSE(c.time_out(29));
  ASSERT_TRUE(c.time_out(30));
  EXPECT_EQ(c.fail(30, kTiming), AttemptOutcome::kRetry);  // retry 1: the same request again
  EXPECT_TRUE(c.sending());
  EXPECT_FALSE(c.time_out(59));      // a fresh deadline per attempt
  c.sent();
  EXPECT_EQ(c.fail(40, kTiming), AttemptOutcome::kRetry);  // retry 2 (e.g. a NAK)
  c.sent();
  EXPECT_EQ(c.fail(45, kTiming), AttemptOutcome::kLost);  // no retries left
  EXPECT_TRUE(c.idle());
  EXPECT_EQ(c.fail(46, kTiming), AttemptOutcome::kIgnored);  // idle: nothing counted
  c.deliver(47, kTiming);             // a late reply to a given-up request delivers nothing
  const RequestCounters& n = c.counters();
  EXPECT_EQ(n.requests, 1u);
  EXPECT_EQ(n.retries, 2u);
  EXPECT_EQ(n.timeouts, 1u);
  EXPECT_EQ(n.lost, 1u);
  EXPECT_EQ(n.delivered, 0u);
  EXPECT_TRUE(c.start_if_due(100, kTiming));
}

TEST(RequestCycle, AccountingHoldsUnderRandomEvents) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> what(0, 5);
  RequestCycle c;
  std::uint64_t now = 0;
  for (int step = 0; step < 100000; ++step) {
    now += 7;
    switch (what(rng)) {
      case 0: c.start_if_due(now, kTiming); break;
      case 1: c.sent(); break;
      case 2: c.deliver(now, kTiming); break;
      case 3: c.fail(now, kTiming); break;
      case 4: if (c.time_out(now)) c.fail(now, kTiming); break;
      default: break;
    }
    const RequestCounters& n = c.counters();
    ASSERT_EQ(n.requests, n.delivered + n.lost + (c.busy() ? 1u : 0u)) << "step " << step;
    ASSERT_LE(n.retries, n.requests * kTiming.max_retries);
  }
  EXPECT_GT(c.counters().lost, 0u);
  EXPECT_GT(c.counters().delivered, 0u);
}

}  // namespace
}  // namespace dss::drivers
