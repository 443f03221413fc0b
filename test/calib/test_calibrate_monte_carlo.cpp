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

// Without a known site: over 60 campaigns whose true dt and dphi are drawn from the priors the
// fit holds them with, the site's reported north and east sigmas match its scatter about the
// true site, and the orientation parameters' sigmas their scatter about the truth.
TEST(CalibrateMonteCarlo, FreeSiteSigmaMatchesTheSiteScatter) {
  constexpr int kRuns = 60;
  constexpr double kDtSigmaS = 0.1, kDphiSigmaRad = 1.0 * kRadPerArcsec;
  std::array<double, kNumParams> prior{};
  prior[kDt] = kDtSigmaS;
  prior[kDphi] = kDphiSigmaRad;
  double err2_n = 0, err2_e = 0, var_n = 0, var_e = 0;
  std::array<double, kNumParams> sum_z2{};
  for (int run = 0; run < kRuns; ++run) {
    std::mt19937_64 rng(5000 + static_cast<std::uint64_t>(run));
    std::normal_distribution<double> unit(0.0, 1.0);
    synth::CampaignSpec spec;
    spec.truth = synth::typical_errors();
    spec.truth.x[kDt] = kDtSigmaS * unit(rng);
    spec.truth.x[kDphi] = kDphiSigmaRad * unit(rng);
    const Campaign c = synth::make_campaign(spec, rng);
    Campaign start_site = c;
    ASSERT_TRUE(estimate_site(c, CalibrationParams{}, start_site.site));
    CalibrationOptions o;
    o.fit_site = true;
    o.held_prior_sigma = prior;
    CalibrationResult r;
    std::string err;
    ASSERT_TRUE(calibrate(start_site, CalibrationParams{}, o, r, err)) << err;
    const double n = (r.site.lat_rad - c.site.lat_rad) * meridian_radius_m(kWgs84, c.site.lat_rad);
    const double e = (r.site.lon_rad - c.site.lon_rad) *
                     prime_vertical_radius_m(kWgs84, c.site.lat_rad) * std::cos(c.site.lat_rad);
    err2_n += n * n;
    err2_e += e * e;
    var_n += r.site_cov_ne_m2(0, 0);
    var_e += r.site_cov_ne_m2(1, 1);
    for (std::size_t j = 0; j < kNumParams; ++j) {
      if (!r.fit[j]) continue;
      const double d = r.fitted.x[j] - spec.truth.x[j];
      sum_z2[j] += d * d / (r.sigma[j] * r.sigma[j]);
    }
  }
  const double ratio_n = std::sqrt(var_n / err2_n), ratio_e = std::sqrt(var_e / err2_e);
  std::printf("site: rms sigma north %.1f m, scatter %.1f m (ratio %.2f); east %.1f m, %.1f m (%.2f)\n",
              std::sqrt(var_n / kRuns), std::sqrt(err2_n / kRuns), ratio_n, std::sqrt(var_e / kRuns),
              std::sqrt(err2_e / kRuns), ratio_e);
  EXPECT_GT(ratio_n, 0.8);
  EXPECT_LT(ratio_n, 1.25);
  EXPECT_GT(ratio_e, 0.8);
  EXPECT_LT(ratio_e, 1.25);
  double mean_z = 0.0;
  for (std::size_t j = 0; j < kNumParams; ++j) {
    if (j == kDt || j == kDphi) continue;
    const double rms_z = std::sqrt(sum_z2[j] / kRuns);
    std::printf("%-9s rms z %.2f\n", std::string(kParamNames[j]).c_str(), rms_z);
    mean_z += rms_z / (kNumParams - 2);
  }
  EXPECT_NEAR(mean_z, 1.0, 0.12);
}
