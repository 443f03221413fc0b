// The shipped fields against published figures (docs/gravity.md): Mars JGMRO_120F (global rms of
// the deflection 135", its degree-2 part 111"; Jezero 164", InSight 28", Gale 69"), the Moon's
// LP165P (rms 150"), the lunar tide, and the EGM96 grid's geoid heights against NGA's own
// sample output for that grid (its EGM96 README, OUTINTPT.DAT).
#include <gtest/gtest.h>

#include <cmath>

#include "gravity/deflection_grid.hpp"
#include "gravity/deflection_model.hpp"

namespace dss::gravity {
namespace {

std::unique_ptr<DeflectionModel> load(astro::BodyId body, int degree = 0) {
  std::string error;
  auto m = load_deflection_model(body, default_gravity_paths(), degree, error);
  EXPECT_NE(m, nullptr) << error;
  return m;
}

double total_arcsec(const DeflectionModel& m, double lat_deg, double lon_deg) {
  const DeflectionEstimate e = m.at(lat_deg * kRadPerDeg, lon_deg * kRadPerDeg, 0.0, std::nullopt);
  return std::hypot(e.xi_arcsec, e.eta_arcsec);
}

TEST(PublishedFigures, MarsGlobalRmsOfTheFullFieldAndOfItsDegreeTwoPart) {
  const auto full = load(astro::BodyId::kMars);
  const auto deg2 = load(astro::BodyId::kMars, 2);
  ASSERT_TRUE(full && deg2);
  EXPECT_NEAR(deflection_grid(*full, 2.0, {}).rms_deflection_arcsec, 135.0, 4.0);
  EXPECT_NEAR(deflection_grid(*deg2, 2.0, {}).rms_deflection_arcsec, 111.0, 3.0);
}

TEST(PublishedFigures, MarsLandingSites) {
  const auto m = load(astro::BodyId::kMars);
  ASSERT_TRUE(m);
  EXPECT_NEAR(total_arcsec(*m, 18.44, 77.45), 164.0, 6.0);   // Jezero
  EXPECT_NEAR(total_arcsec(*m, 4.50, 135.62), 28.0, 2.0);    // InSight
  EXPECT_NEAR(total_arcsec(*m, -4.59, 137.44), 69.0, 3.0);   // Gale, Bradbury landing
}

TEST(PublishedFigures, MoonGlobalRms) {
  const auto m = load(astro::BodyId::kMoon);
  ASSERT_TRUE(m);
  EXPECT_NEAR(deflection_grid(*m, 2.0, {}).rms_deflection_arcsec, 150.0, 5.0);
}

TEST(PublishedFigures, LunarTideFollowsTheEarthAndStaysNearItsAmplitude) {
  const auto m = load(astro::BodyId::kMoon);
  ASSERT_TRUE(m);
  double lo = 1e9, hi = 0.0;
  for (int day = 0; day < 28; day += 3) {
    const astro::UtcTime t{1767225600000000LL + day * 86400000000LL, false};  // from 2026-01-01
    const DeflectionEstimate e = m->at(0.0, 45.0 * kRadPerDeg, 0.0, t);
    ASSERT_TRUE(e.tide_modelled);
    EXPECT_GT(e.tide_eta_arcsec, 0.0);  // away from the sub-Earth point near longitude 0
    const double tide = std::hypot(e.tide_xi_arcsec, e.tide_eta_arcsec);
    lo = std::fmin(lo, tide);
    hi = std::fmax(hi, tide);
  }
  EXPECT_GT(lo, 1.5);
  EXPECT_LT(hi, 3.1);   // 2.3" at the mean distance, 2.9" at perigee
  EXPECT_GT(hi - lo, 0.1);  // it varies with the Earth's distance and libration
  const DeflectionEstimate still = m->at(0.0, 45.0 * kRadPerDeg, 0.0, std::nullopt);
  EXPECT_NEAR(still.tide_unmodelled_arcsec, 2.3, 0.1);
}

TEST(PublishedFigures, Egm96GridGeoidHeightsAgreeWithNgaSampleOutput) {
  const auto m = load(astro::BodyId::kEarth);
  ASSERT_TRUE(m);
  struct Sample { double lat, lon, n_m; };
  const Sample samples[] = {{38.6281550, 269.7791550, -31.628}, {-14.6212170, 305.0211140, -2.969},
                            {46.8743190, 102.4487290, -43.575}, {-23.6174460, 133.8747120, 15.871},
                            {38.6254730, 359.9995000, 50.066},  {-0.4667440, 0.0023000, 17.329}};
  for (const Sample& s : samples) {
    const DeflectionEstimate e = m->at(s.lat * kRadPerDeg, s.lon * kRadPerDeg, 0.0, std::nullopt);
    EXPECT_NEAR(e.undulation_m, s.n_m, 0.1) << s.lat << " " << s.lon;  // bilinear vs NGA's spline
  }
}

TEST(PublishedFigures, UncertaintyHasCommissionAndOmissionAndReachesTheGround) {
  const auto m = load(astro::BodyId::kMars);
  ASSERT_TRUE(m);
  const DeflectionEstimate e = m->at(18.44 * kRadPerDeg, 77.45 * kRadPerDeg, 0.0, std::nullopt);
  EXPECT_GT(e.commission_arcsec, 1.0);
  EXPECT_GT(e.omission_arcsec, e.commission_arcsec);
  EXPECT_NEAR(e.sigma_arcsec, std::hypot(e.commission_arcsec, e.omission_arcsec), 1e-9);
  EXPECT_NEAR(e.sigma_north_m, e.sigma_arcsec * 16.4, 0.03 * e.sigma_arcsec * 16.4);  // 1" = 16.4 m on Mars
  const auto trunc = load(astro::BodyId::kMars, 60);
  ASSERT_TRUE(trunc);
  EXPECT_GT(trunc->at(0.3, 1.0, 0.0, std::nullopt).omission_arcsec, e.omission_arcsec);
}

}  // namespace
}  // namespace dss::gravity
