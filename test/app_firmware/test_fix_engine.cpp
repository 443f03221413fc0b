#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/geodesy.hpp"
#include "firmware/fix_engine.hpp"
#include "scene.hpp"

using namespace dss;
using dss::protocol::FixMessage;

namespace {

double error_m(const FixMessage& f, const test::TestScene& s) {
  return great_circle_rad(f.lat_rad, f.lon_rad, s.lat_rad, s.lon_rad) * mean_radius_m(kWgs84, s.lat_rad);
}

test::TestScene noise_free_scene() {
  test::TestScene s;
  s.sky.sigma_star_rad = 0.0;
  s.sigma_incl_rad = 0.0;
  return s;
}

}  // namespace

TEST(FixEngine, NoiseFreeFrameRecoversTheSiteOnTheRealSky) {
  const test::TestScene scene = noise_free_scene();
  std::mt19937_64 rng(1);
  firmware::FixEngine engine;
  engine.configure(protocol::Settings{});
  FixMessage fix;
  for (int k = 0; k < 5; ++k) {  // the first (full reduction) and fast-path frames
    const std::int64_t t = scene.t0_utc_us + 500000LL * k;
    ASSERT_TRUE(engine.add_frame(scene.tracker(t, rng), scene.inclinometer(rng), {}, fix));
    ASSERT_TRUE(fix.flags & protocol::kFixValid) << "frame " << k;
    EXPECT_EQ(fix.n_stars, 10);
    EXPECT_EQ(fix.n_frames, 1);
    EXPECT_EQ(fix.t_utc_us, t);
    EXPECT_TRUE(fix.flags & protocol::kFixDefaultCalibration);
    EXPECT_FALSE(fix.flags & protocol::kFixOutliersRejected);
    // Sky and firmware use the same astronomy: what is left is the fast path's error.
    EXPECT_LT(error_m(fix, scene), 0.5) << "frame " << k;
    EXPECT_LT(fix.rms_residual_arcsec, 0.01f);
  }
  EXPECT_EQ(engine.counters().astro_full, 1u);
  EXPECT_GE(engine.counters().astro_fast, 4u);
}

TEST(FixEngine, NoisyFixesLieWithinThreeSigmaOfTheTruth) {
  std::mt19937_64 rng(7);
  firmware::FixEngine engine;
  engine.configure(protocol::Settings{});
  double sum_sq = 0.0;
  const int n = 40;
  for (int k = 0; k < n; ++k) {
    test::TestScene scene;
    scene.heading_rad = 0.3 * k;
    scene.tilt = {0.05 * std::sin(k), 0.05 * std::cos(1.3 * k)};
    FixMessage fix;
    ASSERT_TRUE(engine.add_frame(scene.tracker(scene.t0_utc_us + 500000LL * k, rng),
                                 scene.inclinometer(rng), {}, fix));
    ASSERT_TRUE(fix.flags & protocol::kFixValid);
    const double e = error_m(fix, scene);
    EXPECT_LT(e, 3.0 * static_cast<double>(fix.sigma_geo_m)) << "frame " << k;
    EXPECT_GT(fix.sigma_geo_m, 50.0f);
    EXPECT_LT(fix.sigma_geo_m, 2000.0f);
    sum_sq += e * e;
  }
  EXPECT_LT(std::sqrt(sum_sq / n), 1000.0);
}

TEST(FixEngine, OutlierStarIsRejectedAndTheFixStaysGood) {
  const test::TestScene scene = noise_free_scene();
  std::mt19937_64 rng(3);
  firmware::FixEngine engine;
  engine.configure(protocol::Settings{});
  st16rt::TrackerResult r = scene.tracker(scene.t0_utc_us, rng);
  ASSERT_GE(r.n_stars, 8u);
  // A misidentified star: 300 arcsec higher than it is (only its elevation enters the solve),
  // well beyond 4 sigma of the 7.2" noise.
  const Vec3 v(r.stars[3].v_s[0], r.stars[3].v_s[1], r.stars[3].v_s[2]);
  const Vec3 up_s = -(scene.c_fs().transpose() * gravity_f_from_lat_lon(scene.lat_rad, scene.lon_rad));
  const Vec3 toward_zenith = (up_s - up_s.dot(v) * v).normalized();
  const Vec3 moved = (v + 300.0 * kRadPerArcsec * toward_zenith).normalized();
  r.stars[3].v_s = {moved.x(), moved.y(), moved.z()};
  FixMessage fix;
  ASSERT_TRUE(engine.add_frame(r, scene.inclinometer(rng), {}, fix));
  ASSERT_TRUE(fix.flags & protocol::kFixValid);
  EXPECT_TRUE(fix.flags & protocol::kFixOutliersRejected);
  EXPECT_EQ(fix.n_stars, r.n_stars - 1);
  EXPECT_LT(error_m(fix, scene), 1.0);
  EXPECT_GE(engine.counters().outliers_rejected, 1u);
}

TEST(FixEngine, PoolingBlocksOfFourFrames) {
  std::mt19937_64 rng(11);
  protocol::Settings s;
  s.batch.frames_per_fix = 4;
  firmware::FixEngine engine;
  engine.configure(s);
  test::TestScene scene;
  int fixes = 0;
  for (int k = 0; k < 12; ++k) {
    FixMessage fix;
    const std::int64_t t = scene.t0_utc_us + 500000LL * k;
    const bool got = engine.add_frame(scene.tracker(t, rng), scene.inclinometer(rng), {}, fix);
    EXPECT_EQ(got, k % 4 == 3) << "frame " << k;
    if (!got) continue;
    ++fixes;
    ASSERT_TRUE(fix.flags & protocol::kFixValid);
    EXPECT_EQ(fix.n_frames, 4);
    EXPECT_EQ(fix.n_stars, 40);
    EXPECT_EQ(fix.t_utc_us, t - 750000);  // the mean time of the four frames
    EXPECT_LT(error_m(fix, scene), 3.0 * static_cast<double>(fix.sigma_geo_m));
  }
  EXPECT_EQ(fixes, 3);
}

TEST(FixEngine, SlidingWindowGivesAFixPerFrameOnceFull) {
  std::mt19937_64 rng(12);
  protocol::Settings s;
  s.batch.frames_per_fix = 3;
  s.batch.pooling = static_cast<std::uint8_t>(protocol::Pooling::kSliding);
  firmware::FixEngine engine;
  engine.configure(s);
  test::TestScene scene;
  for (int k = 0; k < 6; ++k) {
    FixMessage fix;
    const bool got = engine.add_frame(scene.tracker(scene.t0_utc_us + 500000LL * k, rng),
                                      scene.inclinometer(rng), {}, fix);
    EXPECT_EQ(got, k >= 2) << "frame " << k;
    if (got) {
      EXPECT_EQ(fix.n_frames, 3);
    }
  }
}

TEST(FixEngine, ConditionsBecomeFlagsAndCalibrationIsApplied) {
  const test::TestScene scene = noise_free_scene();
  std::mt19937_64 rng(5);
  protocol::Settings s;
  s.calibration_set = 1;
  s.calibration.dphi_rad = 1e-5;  // a latitude bias shows up one to one (eq. 55)
  firmware::FixEngine engine;
  engine.configure(s);
  FixMessage fix;
  firmware::FrameConditions cond;
  cond.stale = true;
  cond.moving = true;
  ASSERT_TRUE(engine.add_frame(scene.tracker(scene.t0_utc_us, rng), scene.inclinometer(rng), cond, fix));
  EXPECT_TRUE(fix.flags & protocol::kFixValid);
  EXPECT_TRUE(fix.flags & protocol::kFixStale);
  EXPECT_TRUE(fix.flags & protocol::kFixMoving);
  EXPECT_FALSE(fix.flags & protocol::kFixDefaultCalibration);
  EXPECT_NEAR(fix.lat_rad - scene.lat_rad, 1e-5, 1e-7);
}

TEST(FixEngine, TooFewKnownStarsGiveAnInvalidFix) {
  const test::TestScene scene = noise_free_scene();
  std::mt19937_64 rng(5);
  firmware::FixEngine engine;
  engine.configure(protocol::Settings{});
  st16rt::TrackerResult r = scene.tracker(scene.t0_utc_us, rng);
  for (std::size_t i = 2; i < r.n_stars; ++i) r.stars[i].id = 0xFFFFFFF0u;  // not in the catalog
  FixMessage fix;
  ASSERT_TRUE(engine.add_frame(r, scene.inclinometer(rng), {}, fix));
  EXPECT_FALSE(fix.flags & protocol::kFixValid);
  EXPECT_EQ(fix.n_stars, 2);
  EXPECT_EQ(engine.counters().stars_unidentified, r.n_stars - 2);
}

// The covariance setting reaches the fix: a latitude offset of standard deviation s (dphi) adds
// (s M)^2 to the north variance and nothing east, whatever the orientation; a pooled fix keeps
// all of it (the calibration error is common to its frames).
TEST(FixEngine, CalibrationCovarianceSettingWidensTheFixByItsTerm) {
  const test::TestScene scene;
  const double sigma_dphi_rad = 1e-5;
  const double north_m2 = std::pow(sigma_dphi_rad * meridian_radius_m(kWgs84, scene.lat_rad), 2);
  for (const std::uint8_t frames : {std::uint8_t{1}, std::uint8_t{4}}) {
    protocol::Settings plain;
    plain.batch.frames_per_fix = frames;
    protocol::Settings with = plain;
    with.calibration_cov.present = 1;
    with.calibration_cov.factor[protocol::cov_factor_index(7, 7)] = static_cast<float>(sigma_dphi_rad);
    FixMessage fix[2];
    for (int k = 0; k < 2; ++k) {
      std::mt19937_64 rng(11);  // the same frames for both
      firmware::FixEngine engine;
      engine.configure(k == 0 ? plain : with);
      for (int f = 0; f < frames; ++f)
        engine.add_frame(scene.tracker(scene.t0_utc_us + 500000LL * f, rng), scene.inclinometer(rng), {}, fix[k]);
      ASSERT_TRUE(fix[k].flags & protocol::kFixValid);
      ASSERT_EQ(fix[k].n_frames, frames);
    }
    const double nn[2] = {fix[0].cov_nn_m2, fix[1].cov_nn_m2};
    const double ee[2] = {fix[0].cov_ee_m2, fix[1].cov_ee_m2};
    const double ne[2] = {fix[0].cov_ne_m2, fix[1].cov_ne_m2};
    EXPECT_NEAR(nn[1] - nn[0], north_m2, 0.01 * north_m2) << int{frames} << " frames";
    EXPECT_NEAR(ee[1], ee[0], 1e-4 * ee[0]);
    EXPECT_NEAR(ne[1], ne[0], 1e-3 * ee[0]);
    EXPECT_EQ(fix[1].lat_rad, fix[0].lat_rad);  // the fix itself is unchanged
    EXPECT_GT(fix[1].sigma_geo_m, fix[0].sigma_geo_m);
  }
}
