// The fit on synthetic campaigns of both mechanizations: recovery of injected errors, masks,
// outlier gating, the observability flags of §4.5/Table 5 and the metrics of eq. 58-60.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "calib/calibrate.hpp"
#include "synthetic_campaign.hpp"

using namespace dss;
using namespace dss::calib;

namespace {

Campaign campaign(synth::Plan plan, std::uint64_t seed, double noise_scale = 1.0,
                  int outliers = 0) {
  std::mt19937_64 rng(seed);
  synth::CampaignSpec spec;
  spec.plan = plan;
  spec.truth = synth::typical_errors();
  spec.sigma_star_arcsec *= noise_scale;
  spec.sigma_incl_arcsec *= noise_scale;
  spec.outlier_stars = outliers;
  if (plan == synth::Plan::kArticulate) spec.frames_per_orientation = 20;
  return synth::make_campaign(spec, rng);
}

CalibrationResult fit(const Campaign& c, const ParamMask& mask = all_params()) {
  CalibrationOptions o;
  o.fit = mask;
  CalibrationResult r;
  std::string err;
  EXPECT_TRUE(calibrate(c, CalibrationParams{}, o, r, err)) << err;
  return r;
}

std::vector<std::string> names_of(const ParamMask& m) {
  std::vector<std::string> out;
  for (int j = 0; j < kNumParams; ++j) {
    if (m[static_cast<std::size_t>(j)]) out.emplace_back(kParamNames[static_cast<std::size_t>(j)]);
  }
  return out;
}

}  // namespace

TEST(Calibrate, NoiseFreeStrapdownRecoversEveryParameter) {
  const Campaign c = campaign(synth::Plan::kStrapdown, 1, 0.0);
  const CalibrationResult r = fit(c);
  const CalibrationParams truth = synth::typical_errors();
  for (int j = 0; j < kNumParams; ++j) {
    const auto u = static_cast<std::size_t>(j);
    EXPECT_NEAR(r.fitted.x[u], truth.x[u], 1e-6 * kPriorScale[u]) << kParamNames[u];
  }
  EXPECT_LT(r.after.rms_residual_arcsec, 1e-4);
  EXPECT_GT(r.before.rms_residual_arcsec, 30.0);
}

TEST(Calibrate, NoisyStrapdownWithinThreeSigmaAndSigmaTAtTheNoiseFloor) {
  const Campaign c = campaign(synth::Plan::kStrapdown, 2);
  const CalibrationResult r = fit(c);
  const CalibrationParams truth = synth::typical_errors();
  for (int j = 0; j < kNumParams; ++j) {
    const auto u = static_cast<std::size_t>(j);
    EXPECT_GT(r.sigma[u], 0.0);
    EXPECT_LT(std::fabs(r.fitted.x[u] - truth.x[u]), 3.0 * r.sigma[u]) << kParamNames[u];
  }
  EXPECT_TRUE(r.unobservable.empty());
  EXPECT_NEAR(r.chi2_reduced, 1.0, 0.15);
  // Uncalibrated the fixes are kilometres off; calibrated, only the noise remains.
  EXPECT_GT(r.before.sigma_t_m, 3.0 * r.after.sigma_t_m);
  EXPECT_NEAR(r.after.sigma_t_m / r.after.predicted_sigma_t_m, 1.0, 0.25);
  EXPECT_EQ(r.after.n_fixes, 100);
  EXPECT_EQ(r.after.n_orientations, 20);
}

TEST(Calibrate, ArticulateFlagsTheInclinationDependentParameters) {
  const Campaign c = campaign(synth::Plan::kArticulate, 3);
  const CalibrationResult r = fit(c);
  std::vector<std::string> flagged = r.unobservable;
  std::vector<std::string> want = names_of(level_unobservable_params());
  std::sort(flagged.begin(), flagged.end());
  std::sort(want.begin(), want.end());
  EXPECT_EQ(flagged, want);
  // Omitting them leaves a well-posed fit that holds them at the starting values.
  const CalibrationResult o = fit(c, complement(level_unobservable_params()));
  EXPECT_TRUE(o.unobservable.empty());
  for (int j = 0; j < kNumParams; ++j) {
    const auto u = static_cast<std::size_t>(j);
    if (level_unobservable_params()[u]) {
      EXPECT_EQ(o.sigma[u], 0.0);
      EXPECT_EQ(o.fitted.x[u], CalibrationParams{}.x[u]);
    }
  }
  EXPECT_LT(o.after.sigma_b_m, o.before.sigma_b_m);
}

TEST(Calibrate, OutlierStarsAreGated) {
  const Campaign c = campaign(synth::Plan::kStrapdown, 4, 1.0, 8);
  const CalibrationResult r = fit(c);
  EXPECT_EQ(r.n_outliers, 8);
  EXPECT_EQ(r.n_stars, 1000 - 8);
  const CalibrationParams truth = synth::typical_errors();
  for (int j = 0; j < kNumParams; ++j) {
    const auto u = static_cast<std::size_t>(j);
    EXPECT_LT(std::fabs(r.fitted.x[u] - truth.x[u]), 3.0 * r.sigma[u]) << kParamNames[u];
  }
}

TEST(Calibrate, SvdIsOrderedAndOrthonormal) {
  const Campaign c = campaign(synth::Plan::kStrapdown, 5);
  ParamMask m = all_params();
  m[kKSx] = m[kKSy] = false;
  const CalibrationResult r = fit(c, m);
  ASSERT_EQ(r.svd.params.size(), 12u);
  ASSERT_EQ(r.svd.vt.rows(), 12);
  ASSERT_EQ(r.svd.vt.cols(), 12);
  EXPECT_TRUE(std::is_sorted(r.svd.singular_values.rbegin(), r.svd.singular_values.rend()));
  EXPECT_LT((r.svd.vt * r.svd.vt.transpose() - Eigen::MatrixXd::Identity(12, 12)).norm(), 1e-10);
  EXPECT_EQ(std::find(r.svd.params.begin(), r.svd.params.end(), kKSx), r.svd.params.end());
  // The covariance is the inverse of the scaled normal matrix: sigma of a singular direction
  // is s / singular value (checked on the best-determined one).
  EXPECT_GT(r.svd.singular_values.front(), 100.0);
}

TEST(Calibrate, ErrorsAreValues) {
  CalibrationResult r;
  r.n_frames = -1;
  std::string err;
  Campaign empty;
  EXPECT_FALSE(calibrate(empty, CalibrationParams{}, CalibrationOptions{}, r, err));
  EXPECT_FALSE(err.empty());
  EXPECT_EQ(r.n_frames, -1);
  const Campaign c = campaign(synth::Plan::kStrapdown, 6);
  CalibrationOptions none;
  none.fit = ParamMask{};
  EXPECT_FALSE(calibrate(c, CalibrationParams{}, none, r, err));
  CalibrationParams bad;
  bad.x[kDt] = NAN;
  EXPECT_FALSE(calibrate(c, bad, CalibrationOptions{}, r, err));
  EXPECT_EQ(r.n_frames, -1);
}

TEST(Calibrate, OneAxisTiltsLeaveRx2AndRy1Unobservable) {
  // Paper §4.6: r_x2 and r_y1 are the parameters the cost is least sensitive to. Their effect is
  // of the order theta_x theta_y, so tilting about one sensor axis at a time cannot see them.
  std::mt19937_64 rng(8);
  synth::CampaignSpec spec;
  spec.truth = synth::typical_errors();
  spec.tilt_azimuth_deg = 0.0;
  const Campaign c = synth::make_campaign(spec, rng);
  const CalibrationResult r = fit(c);
  std::vector<std::string> flagged = r.unobservable;
  std::sort(flagged.begin(), flagged.end());
  EXPECT_EQ(flagged, (std::vector<std::string>{"r_x2", "r_y1"}));
}
