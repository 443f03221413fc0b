// The reported 1-sigma uncertainties against the scatter of the fitted parameters over repeated
// campaigns, and the naive per-star J^T J s^2 against the same scatter.
#include <gtest/gtest.h>

#include <random>

#include "calib/calibrate.hpp"
#include "synthetic_campaign.hpp"

using namespace dss;
using namespace dss::calib;

TEST(CalibrateMonteCarlo, ReportedSigmaMatchesScatterAndNaiveUnderestimates) {
  constexpr int kRuns = 200;
  const CalibrationParams truth = synth::typical_errors();
  std::array<double, kNumParams> sum_z2{}, sum_err2{}, sum_sig2{}, sum_naive2{};
  for (int run = 0; run < kRuns; ++run) {
    std::mt19937_64 rng(1000 + static_cast<std::uint64_t>(run));
    synth::CampaignSpec spec;
    spec.truth = truth;
    spec.frames_per_orientation = 4;
    const Campaign c = synth::make_campaign(spec, rng);
    CalibrationResult r;
    std::string err;
    ASSERT_TRUE(calibrate(c, CalibrationParams{}, CalibrationOptions{}, r, err)) << err;
    for (std::size_t j = 0; j < kNumParams; ++j) {
      const double d = r.fitted.x[j] - truth.x[j];
      sum_z2[j] += d * d / (r.sigma[j] * r.sigma[j]);
      sum_err2[j] += d * d;
      sum_sig2[j] += r.sigma[j] * r.sigma[j];
      sum_naive2[j] += r.sigma_naive[j] * r.sigma_naive[j];
    }
  }
  // With 200 runs the RMS z-score of one parameter has a sampling spread of about 5 %.
  double worst_naive = 0.0, mean_ratio = 0.0, mean_naive = 0.0;
  for (std::size_t j = 0; j < kNumParams; ++j) {
    const double rms_z = std::sqrt(sum_z2[j] / kRuns);
    EXPECT_GT(rms_z, 0.8) << kParamNames[j];
    EXPECT_LT(rms_z, 1.2) << kParamNames[j];
    const double naive_ratio = std::sqrt(sum_naive2[j] / sum_err2[j]);
    worst_naive = std::fmax(worst_naive, naive_ratio);
    mean_naive += naive_ratio / kNumParams;
    mean_ratio += std::sqrt(sum_sig2[j] / sum_err2[j]) / kNumParams;
    std::printf("%-9s rms z %.2f  sigma/scatter %.2f  naive/scatter %.2f\n",
                std::string(kParamNames[j]).c_str(), rms_z, std::sqrt(sum_sig2[j] / sum_err2[j]),
                naive_ratio);
  }
  EXPECT_NEAR(mean_ratio, 1.0, 0.08);
  // Treating each star as independent underestimates every parameter's uncertainty.
  EXPECT_LT(mean_naive, 0.85);
  EXPECT_LT(worst_naive, 0.92);
}
