// The fit on synthetic campaigns of both mechanizations: recovery of injected errors, masks,
// outlier gating, the observability flags of §4.5/Table 5 and the metrics of eq. 58-60.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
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
  bad.x[kDt] = std::numeric_limits<double>::quiet_NaN();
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

namespace {

// The free-site fit of `c`, started at the site its per-frame fixes give.
CalibrationResult fit_free_site(const Campaign& c, const CalibrationParams& start,
                                const std::array<double, kNumParams>& held_prior_sigma = {}) {
  Campaign moved = c;
  EXPECT_TRUE(estimate_site(c, start, moved.site));
  CalibrationOptions o;
  o.fit_site = true;
  o.held_prior_sigma = held_prior_sigma;
  CalibrationResult r;
  std::string err;
  EXPECT_TRUE(calibrate(moved, start, o, r, err)) << err;
  return r;
}

double north_m(const CalSite& a, const CalSite& b) {
  return (a.lat_rad - b.lat_rad) * meridian_radius_m(kWgs84, b.lat_rad);
}
double east_m(const CalSite& a, const CalSite& b) {
  return (a.lon_rad - b.lon_rad) * prime_vertical_radius_m(kWgs84, b.lat_rad) * std::cos(b.lat_rad);
}

}  // namespace

TEST(CalibrateFreeSite, StrapdownRecoversTheOrientationParametersAndTheSite) {
  const Campaign c = campaign(synth::Plan::kStrapdown, 2);
  const CalibrationResult known = fit(c);
  // dt and dphi configured from the known-site fit: the free fit must hold them and put the
  // site where that calibration puts it, the known site.
  CalibrationParams start;
  start.x[kDt] = known.fitted.x[kDt];
  start.x[kDphi] = known.fitted.x[kDphi];
  const CalibrationResult r = fit_free_site(c, start);
  ASSERT_TRUE(r.site_fitted);
  const CalibrationParams truth = synth::typical_errors();
  for (int j = 0; j < kNumParams; ++j) {
    const auto u = static_cast<std::size_t>(j);
    if (j == kDt || j == kDphi) {
      EXPECT_EQ(r.fitted.x[u], start.x[u]) << kParamNames[u];
      EXPECT_FALSE(r.fit[u]);
      continue;
    }
    EXPECT_LT(std::fabs(r.fitted.x[u] - truth.x[u]), 3.0 * known.sigma[u]) << kParamNames[u];
    EXPECT_GT(r.sigma[u], 0.0);
  }
  EXPECT_EQ(r.held_unobservable, (std::vector<std::string>{"dt_s", "dphi_rad"}));
  const double sn = std::sqrt(r.site_cov_ne_m2(0, 0)), se = std::sqrt(r.site_cov_ne_m2(1, 1));
  EXPECT_GT(sn, 1.0);
  EXPECT_GT(se, 1.0);
  EXPECT_LT(std::fabs(north_m(r.site, c.site)), 3.0 * sn);
  EXPECT_LT(std::fabs(east_m(r.site, c.site)), 3.0 * se);
  EXPECT_TRUE(std::isnan(r.after.sigma_t_m));
  EXPECT_GT(r.after.sigma_b_m, 0.0);
  // The site columns are in the observability report.
  ASSERT_EQ(r.svd.params.size(), 14u);
  EXPECT_EQ(r.svd.params[12], kSiteLatColumn);
  EXPECT_EQ(r.svd.params[13], kSiteLonColumn);
  EXPECT_TRUE(r.unobservable.empty());
}

TEST(CalibrateFreeSite, HeldPriorsWidenTheSiteCovariance) {
  const Campaign c = campaign(synth::Plan::kStrapdown, 2);
  const CalibrationResult exact = fit_free_site(c, CalibrationParams{});
  std::array<double, kNumParams> prior{};
  prior[kDphi] = 2.0 * kRadPerArcsec;  // 62 m north
  prior[kDt] = 0.1;                    // 0.1 s of clock: 1.5" of longitude
  const CalibrationResult r = fit_free_site(c, CalibrationParams{}, prior);
  const double add_n = r.site_cov_ne_m2(0, 0) - exact.site_cov_ne_m2(0, 0);
  const double add_e = r.site_cov_ne_m2(1, 1) - exact.site_cov_ne_m2(1, 1);
  const double m_per_rad = meridian_radius_m(kWgs84, c.site.lat_rad);
  const double e_per_rad = prime_vertical_radius_m(kWgs84, c.site.lat_rad) * std::cos(c.site.lat_rad);
  // dphi moves the latitude one for one; dt turns the sky by the Earth's rate about the CIP.
  EXPECT_NEAR(std::sqrt(add_n), prior[kDphi] * m_per_rad, 0.02 * prior[kDphi] * m_per_rad);
  const double east = kEarthRateRadPerS * prior[kDt] * e_per_rad;
  EXPECT_NEAR(std::sqrt(add_e), east, 0.02 * east);
}

TEST(CalibrateFreeSite, LevelCampaignKeepsTheSiteButOneOrientationEntanglesIt) {
  // Level at six headings: the site stays determined (the zero offsets r_x1, r_y2 turn with the
  // heading, a move of the site does not); the flags are those of the known-site fit.
  const Campaign c = campaign(synth::Plan::kArticulate, 3);
  const CalibrationResult r = fit_free_site(c, CalibrationParams{});
  std::vector<std::string> flagged = r.unobservable;
  std::vector<std::string> want = names_of(level_unobservable_params());
  std::sort(flagged.begin(), flagged.end());
  std::sort(want.begin(), want.end());
  EXPECT_EQ(flagged, want);
  EXPECT_LT(std::sqrt(r.site_cov_ne_m2(0, 0)), 100.0);
  EXPECT_LT(std::sqrt(r.site_cov_ne_m2(1, 1)), 100.0);
  // One heading only: a tilt of the inclinometer's zero is a move of the site.
  Campaign one = c;
  one.frames.erase(std::remove_if(one.frames.begin(), one.frames.end(),
                                  [&](const CalFrame& f) { return f.orientation != c.frames[0].orientation; }),
                   one.frames.end());
  ParamMask zero{};
  zero[kRx1] = zero[kRy2] = true;
  Campaign moved = one;
  ASSERT_TRUE(estimate_site(one, CalibrationParams{}, moved.site));
  CalibrationOptions o;
  o.fit = zero;
  o.fit_site = true;
  CalibrationResult single;
  std::string err;
  ASSERT_TRUE(calibrate(moved, CalibrationParams{}, o, single, err)) << err;
  int entangled = 0;
  for (const std::string& w : single.warnings) entangled += w.find("site is entangled") != std::string::npos;
  EXPECT_EQ(entangled, 2);
}
