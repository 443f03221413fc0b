// The integrity Monte Carlo (`dss montecarlo --figure integrity`): its false-alarm rate is the
// configured one, misidentified stars seen in elevation are excluded, and valid fixes stay within
// their protection level at the configured risk.
#include <gtest/gtest.h>

#include <cmath>

#include "hil/fault_montecarlo.hpp"

using namespace dss;

TEST(FaultMonteCarlo, FalseAlarmRateIsTheConfiguredOneAndFaultsAreExcluded) {
  hil::FaultMonteCarloOptions o;
  o.frames = 2000;
  o.seed = 3;
  o.fault_rate = 0.0;
  o.class_rate[static_cast<std::size_t>(hil::StarFault::kMisidentified)] = 0.2;
  o.integrity.p_false_alarm = 0.05;  // large, so that 1 600 clean frames measure it to 15 %
  long frames = 0;
  const hil::FaultMonteCarloResult r = hil::run_fault_montecarlo(o, [&](const hil::FaultFrame&) { ++frames; }, {});
  const hil::FaultTally& clean = r.tally[static_cast<std::size_t>(hil::StarFault::kClean)];
  const hil::FaultTally& misid = r.tally[static_cast<std::size_t>(hil::StarFault::kMisidentified)];
  ASSERT_GT(clean.frames, 1000);
  ASSERT_GT(misid.detectable, 150);
  const double alarm = static_cast<double>(clean.alarms) / static_cast<double>(clean.frames);
  const double sd = std::sqrt(0.05 * 0.95 / static_cast<double>(clean.frames));
  std::printf("clean %ld frames: false alarms %.4f (configured 0.05 +- %.4f); misidentified %ld (%ld "
              "detectable): excluded %ld, missed %ld; valid beyond PL %ld + %ld\n",
              clean.frames, alarm, sd, misid.frames, misid.detectable, misid.detectable_excluded,
              misid.detectable_missed, clean.over_pl, misid.over_pl);
  EXPECT_NEAR(alarm, 0.05, 4.0 * sd);
  EXPECT_GE(misid.detectable_excluded, 0.95 * static_cast<double>(misid.detectable));
  EXPECT_EQ(frames, clean.frames + misid.frames);
  // Risk 1e-3 over 2 000 fixes: 2 expected beyond their protection level, 8 is far out.
  EXPECT_LE(clean.over_pl + misid.over_pl, 8);
  EXPECT_GT(r.median_pl_over_sigma, 1.5);
  EXPECT_LT(r.median_pl_over_sigma, 12.0);
}
