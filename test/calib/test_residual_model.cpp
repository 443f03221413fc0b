// The templated residual model against the core's double-only model and the conventions of
// docs/conventions.md (timing about the CIP, latitude bias sign), and the campaign generator's inverse.
#include <gtest/gtest.h>

#include <random>

#include "calib/calibrate.hpp"
#include "calib/residual_model.hpp"
#include "astro/earth_orientation.hpp"
#include "core/frames.hpp"
#include "core/inclinometer_model.hpp"
#include "core/rotations.hpp"
#include "synthetic_campaign.hpp"

using namespace dss;
using namespace dss::calib;

namespace {

CalibrationParams random_params(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  CalibrationParams p;
  for (int j = 0; j < kNumParams; ++j) p.x[static_cast<std::size_t>(j)] += 3.0 * kPriorScale[static_cast<std::size_t>(j)] * n(rng);
  p.t_cal_c = 18.5;
  return p;
}

}  // namespace

TEST(ResidualModel, InclinometerChainEqualsTheCore) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ang(-0.6, 0.6), temp(-10.0, 40.0);
  for (int trial = 0; trial < 200; ++trial) {
    const CalibrationParams p = random_params(rng);
    InclinometerReading r{ang(rng), ang(rng), temp(rng)};
    Vec3 core;
    ASSERT_EQ(gravity_a_from_reading(r, p.inclinometer(), core), Status::kOk);
    const Vec3T<double> mine = gravity_a_t(r, p.t_cal_c, p.x.data());
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(mine.v[i], core(i), 1e-15);
  }
}

TEST(ResidualModel, TimingTurnsStarsWestAboutTheCip) {
  // Axis z: the first-order form of eq. 54, s(t + dt) = R3(omega dt) s(t).
  const Vec3 s = Vec3(0.3, -0.5, 0.8).normalized();
  const double dt = 123.4;
  const Vec3T<double> a = advance_about_cip_t(s, Vec3::UnitZ(), kEarthRateRadPerS, dt);
  const Vec3 want = rot3(kEarthRateRadPerS * dt) * s;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(a.v[i], want(i), 1e-15);
  // A star on the meridian of longitude 0 moves west (toward -y) as time goes on.
  const Vec3T<double> b = advance_about_cip_t(Vec3::UnitX(), Vec3::UnitZ(), kEarthRateRadPerS, 60.0);
  EXPECT_LT(b.v[1], 0.0);
  EXPECT_NEAR(std::atan2(b.v[1], b.v[0]), -kEarthRateRadPerS * 60.0, 1e-15);
  // A tilted axis: the component along the axis is kept, the angle about it is omega dt.
  const Vec3 p = Vec3(0.01, -0.02, 1.0).normalized();
  const Vec3T<double> c = advance_about_cip_t(s, p, kEarthRateRadPerS, 3600.0);
  const Vec3 cv(c.v[0], c.v[1], c.v[2]);
  EXPECT_NEAR(cv.dot(p), s.dot(p), 1e-15);
  const Vec3 u0 = (s - s.dot(p) * p).normalized(), u1 = (cv - cv.dot(p) * p).normalized();
  EXPECT_NEAR(std::atan2(u0.cross(u1).dot(p), u0.dot(u1)), -kEarthRateRadPerS * 3600.0, 1e-12);
}

TEST(ResidualModel, LatitudeBiasIsReportedMinusSolved) {
  // The sextant solves phi - dphi; its report adds dphi back (eq. 55).
  const double lat = 0.7, lon = -1.2, dphi = 2e-5;
  const Vec3T<double> g = gravity_f_t(lat, lon, dphi);
  const GeoAngles solved = lat_lon_from_gravity_f(Vec3(g.v[0], g.v[1], g.v[2]));
  EXPECT_NEAR(solved.lat_rad + dphi, lat, 1e-15);
  EXPECT_NEAR(solved.lon_rad, lon, 1e-15);
}

TEST(ResidualModel, NoiseFreeCampaignHasZeroResidualAtTheTruth) {
  std::mt19937_64 rng(3);
  synth::CampaignSpec spec;
  spec.truth = synth::typical_errors();
  spec.sigma_star_arcsec = 0.0;
  spec.sigma_incl_arcsec = 0.0;
  const Campaign c = synth::make_campaign(spec, rng);
  ASSERT_EQ(c.frames.size(), 20u * 5u);
  double worst = 0.0;
  for (double e : campaign_residuals(c, spec.truth)) worst = std::fmax(worst, std::fabs(e));
  EXPECT_LT(worst, 1e-13);
  // ... and not at the nominal calibration (the injected errors are seen).
  double worst_nominal = 0.0;
  for (double e : campaign_residuals(c, CalibrationParams{})) worst_nominal = std::fmax(worst_nominal, std::fabs(e));
  EXPECT_GT(worst_nominal, 1e-5);
}

TEST(ResidualModel, RawAnglesInvertTheCoreChain) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n(0.0, 0.2);
  for (int trial = 0; trial < 100; ++trial) {
    CalibrationParams p = random_params(rng);
    const Vec3 g = Vec3(n(rng), n(rng), -1.0).normalized();
    const double temp = 25.0;
    double tx = 0, ty = 0;
    synth::raw_angles_for(g, p, temp, tx, ty);
    Vec3 back;
    ASSERT_EQ(gravity_a_from_reading({tx, ty, temp}, p.inclinometer(), back), Status::kOk);
    EXPECT_LT((back - g).norm(), 1e-14);
  }
}

TEST(ResidualModel, TimingTurnMatchesTheAstronomyFastPath) {
  // The same turn as astro::EarthOrientation::rotate_about_cip, with polar motion making the
  // CIP differ from ITRS z by ~1.5 urad.
  astro::EarthOrientation eo;
  astro::JulianDate tt{2459367.0, 0.175}, ut1{2459367.0, 0.1746};
  ASSERT_EQ(eo.compute(tt, ut1, astro::EarthOrientationParams{0.1, 0.2 * kRadPerArcsec,
                                                             0.35 * kRadPerArcsec, 0, 0}),
            Status::kOk);
  const Vec3 p = eo.cip_axis_f();
  EXPECT_GT((p - Vec3::UnitZ()).norm(), 1e-6);
  const Vec3 s = Vec3(-0.2, 0.6, 0.77).normalized();
  for (double angle : {1e-6, 3e-4, 0.02}) {
    const Vec3 want = eo.rotate_about_cip(s, angle);
    const Vec3T<double> got = advance_about_cip_t(s, p, kEarthRateRadPerS, angle / kEarthRateRadPerS);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(got.v[i], want(i), 1e-15) << angle;
  }
}

TEST(ResidualModel, FrameResidualsTurnEachStarAboutTheCip) {
  // The per-frame form (turn applied to g_F) equals turning every star (advance_about_cip_t).
  std::mt19937_64 rng(5);
  synth::CampaignSpec spec;
  spec.truth = synth::typical_errors();
  spec.truth.x[kDt] = 4000.0;  // a large turn, so that the two forms are told apart
  const Campaign c = synth::make_campaign(spec, rng);
  const CalibrationParams& p = spec.truth;
  const CalFrame& f = c.frames[7];
  std::vector<double> e(f.stars.size());
  frame_residuals_t(f, c.site, c.setup, p.t_cal_c, p.x.data(), e.data());
  const Vec3T<double> ga = gravity_a_t(f.incl, p.t_cal_c, p.x.data());
  const Vec3 g_s = c.setup.c_sa * Vec3(ga.v[0], ga.v[1], ga.v[2]);
  const Vec3T<double> gf = gravity_f_t(c.site.lat_rad, c.site.lon_rad, p.x[kDphi]);
  for (std::size_t i = 0; i < f.stars.size(); ++i) {
    const Vec3T<double> sf = advance_about_cip_t(f.stars[i].s_f, f.cip_f, c.setup.rotation_rate_rad_per_s, p.x[kDt]);
    const double want = f.stars[i].s_s.dot(g_s) - (sf.v[0] * gf.v[0] + sf.v[1] * gf.v[1] + sf.v[2] * gf.v[2]);
    EXPECT_NEAR(e[i], want, 1e-15);
  }
}
