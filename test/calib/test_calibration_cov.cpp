// The calibration term of the fix covariance (core/calibration_covariance.hpp) against the flight
// pipeline re-solved with each calibration parameter moved (an exact reference it does not
// share), the validity checks of a calibration covariance, and dss calibrate's calibration_cov.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "astro/apparent_place.hpp"
#include "calib/calibrate.hpp"
#include "calib/result_json.hpp"
#include "core/calibration_covariance.hpp"
#include "host/calibration_settings.hpp"
#include "protocol/calibration_cov_config.hpp"
#include "core/geodesy.hpp"
#include "fix/fix_pipeline.hpp"
#include "sim/catalog_sky.hpp"
#include "sim/scene_simulator.hpp"
#include "synthetic_campaign.hpp"

using namespace dss;

namespace {

const sim::StarListSky& sky() {
  static const sim::StarListSky s = sim::make_catalog_sky(8.0);
  return s;
}

struct PoolFrames {
  std::vector<sim::SimulatedFrame> frames;
};

// Four frames at one tilted orientation, 14 degC off the reference temperature.
PoolFrames pool_frames(const sim::SceneConfig& sc) {
  const sim::SceneSimulator scene(sc, sky());
  sim::PlannedOrientation o;
  o.heading_rad = 0.7;
  o.tilt = tilt_from_gravity_a(Vec3(0.12, -0.09, -1.0).normalized());
  sim::Xoshiro256pp rng(3);
  PoolFrames p;
  for (int k = 0; k < 4; ++k) {
    sim::SimulatedFrame f;
    EXPECT_EQ(scene.frame(astro::UtcTime{1709258400LL * 1000000 + 1000000LL * k, false}, k, o, 1, rng, f),
              Status::kOk);
    p.frames.push_back(f);
  }
  return p;
}

fix::Fix solve(const fix::PipelineConfig& pc, const PoolFrames& p) {
  fix::FixPipeline pipe;
  EXPECT_EQ(pipe.configure(pc), Status::kOk);
  for (const sim::SimulatedFrame& f : p.frames) {
    pipe.begin_frame(f.t_stamp, f.incl);
    for (const sim::SimulatedStar& s : f.stars)
      pipe.add_star(s.v_s, astro::star_place_from_catalog_units(s.ra_deg, s.dec_deg, s.pmra_mas_per_yr,
                                                               s.pmdec_mas_per_yr, s.plx_mas), s.id);
    pipe.end_frame(static_cast<int>(p.frames.size()));
  }
  return pipe.solve_pool();
}

// North, east (m) of a fix.
Vec2 north_east_m(const fix::Fix& f, const fix::Fix& ref) {
  return Vec2((f.lat_rad - ref.lat_rad) * meridian_radius_m(kWgs84, ref.lat_rad),
              wrap_pi(f.lon_rad - ref.lon_rad) * prime_vertical_radius_m(kWgs84, ref.lat_rad) *
                  std::cos(ref.lat_rad));
}

void move(fix::PipelineConfig& pc, int j, double d) {
  InclinometerCalibration& c = pc.incl;
  switch (j) {
    case kCalRx1: case kCalRx2: case kCalRx3: c.r_x_rad(j - kCalRx1) += d; break;
    case kCalRy1: case kCalRy2: case kCalRy3: c.r_y_rad(j - kCalRy1) += d; break;
    case kCalDt: pc.dt_s += d; break;
    case kCalDphi: pc.dphi_rad += d; break;
    case kCalSx: case kCalSy: c.scale[j - kCalSx] += d; break;
    case kCalKSx: case kCalKSy: c.k_scale_per_c[j - kCalKSx] += d; break;
    default: c.k_zero_rad_per_c[j - kCalKZx] += d; break;
  }
}

}  // namespace

// The pipeline's J_c P_c J_c^T on the ground equals J P J^T with J from re-solving the same pool
// with each parameter moved by a step (central differences of the whole pipeline: astronomy,
// inclinometer chain, solve), for a dense P_c with cross-terms of both signs.
TEST(CalibrationCovariance, FixTermMatchesThePipelineResolvedWithMovedParameters) {
  sim::SceneConfig sc;
  sc.h_m = 0.0;
  sc.sigma_star_rad = 5.0 * kRadPerArcsec;
  sc.sigma_incl_rad = 2.0 * kRadPerArcsec;
  sc.temp_start_c = 34.0;
  const PoolFrames p = pool_frames(sc);
  fix::PipelineConfig pc;
  pc.h_m = 0.0;
  pc.noise.sigma_star_rad = sc.sigma_star_rad;
  pc.noise.sigma_incl_rad = sc.sigma_incl_rad;
  const fix::Fix base = solve(pc, p);
  ASSERT_TRUE(base.valid);
  const std::array<double, kCalibrationParams> step = {1e-5, 1e-5, 1e-5, 1e-5, 1e-5, 1e-5, 1e-2,
                                                       1e-5, 1e-5, 1e-5, 1e-5, 1e-5, 1e-6, 1e-6};
  Eigen::Matrix<double, 2, kCalibrationParams> j;
  for (int k = 0; k < kCalibrationParams; ++k) {
    fix::PipelineConfig plus = pc, minus = pc;
    move(plus, k, step[static_cast<std::size_t>(k)]);
    move(minus, k, -step[static_cast<std::size_t>(k)]);
    j.col(k) = (north_east_m(solve(plus, p), base) - north_east_m(solve(minus, p), base)) /
               (2.0 * step[static_cast<std::size_t>(k)]);
  }
  // A dense covariance: sigmas of a short campaign, random correlations (A A^T scaled).
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n01(0.0, 1.0);
  CalibrationCovMatrix a;
  for (int r = 0; r < kCalibrationParams; ++r)
    for (int c = 0; c < kCalibrationParams; ++c) a(r, c) = n01(rng);
  const CalibrationCovMatrix corr_raw = a * a.transpose();
  const Eigen::Matrix<double, kCalibrationParams, 1> d = corr_raw.diagonal().cwiseSqrt().cwiseInverse();
  const std::array<double, kCalibrationParams> sd = {5e-6, 5e-6, 8e-6, 5e-6, 5e-6, 8e-6, 0.05,
                                                     2e-6, 1e-4, 1e-4, 2e-5, 2e-5, 2e-7, 2e-7};
  const Eigen::Map<const Eigen::Matrix<double, kCalibrationParams, 1>> sdv(sd.data());
  const CalibrationCovMatrix cov = sdv.asDiagonal() * (d.asDiagonal() * corr_raw * d.asDiagonal()) * sdv.asDiagonal();
  fix::PipelineConfig with = pc;
  with.calibration_cov.present = true;
  with.calibration_cov.p = cov;
  Eigen::internal::set_is_malloc_allowed(false);  // the flight path allocates nothing (Eigen)
  const fix::Fix f = solve(with, p);
  Eigen::internal::set_is_malloc_allowed(true);
  ASSERT_TRUE(f.valid);
  const Mat2 added = f.cov.cov_north_east_m2 - base.cov.cov_north_east_m2;
  const Mat2 expected = j * cov * j.transpose();
  EXPECT_GT(expected.trace(), 4.0 * base.cov.cov_north_east_m2.trace());  // the term matters here
  EXPECT_LE((added - expected).norm(), 0.01 * expected.norm()) << added << "\nvs\n" << expected;
  EXPECT_EQ(f.lat_rad, base.lat_rad);  // the position itself is untouched
  EXPECT_NEAR(f.cov.sigma_geo_m, std::sqrt(f.cov.cov_north_east_m2.trace()), 1e-9);
  EXPECT_GT(f.protection_level_m, base.protection_level_m);
}

TEST(CalibrationCovariance, ValidityRefusesWhatIsNoCovariance) {
  CalibrationCovMatrix p = CalibrationCovMatrix::Zero();
  p.diagonal().setConstant(1e-10);
  p(kCalDt, kCalDt) = 0.01;
  EXPECT_EQ(calibration_cov_valid(p), Status::kOk);
  p(0, 1) = p(1, 0) = 0.5e-10;  // correlation 0.5
  EXPECT_EQ(calibration_cov_valid(p), Status::kOk);
  CalibrationCovMatrix asym = p;
  asym(0, 1) = 0.6e-10;
  EXPECT_EQ(calibration_cov_valid(asym), Status::kInvalidInput);
  CalibrationCovMatrix beyond = p;
  beyond(0, 1) = beyond(1, 0) = 1.01e-10;
  EXPECT_EQ(calibration_cov_valid(beyond), Status::kInvalidInput);
  // Pairwise correlations of -0.6 among three parameters: each within 1, together indefinite.
  CalibrationCovMatrix indef = p;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      if (a != b) indef(a, b) = -0.6e-10;
  EXPECT_EQ(calibration_cov_valid(indef), Status::kInvalidInput);
  CalibrationCovMatrix nan = p;
  nan(3, 3) = std::nan("");
  EXPECT_EQ(calibration_cov_valid(nan), Status::kInvalidInput);
  fix::PipelineConfig pc;
  pc.calibration_cov.present = true;
  pc.calibration_cov.p = indef;
  fix::FixPipeline pipe;
  EXPECT_EQ(pipe.configure(pc), Status::kInvalidInput);
}

namespace {

// The strapdown campaign of the calibration tests (2 frames per orientation) fitted with dt and
// dphi held at the given prior sigmas (0: no prior).
bool calibrate_held(std::uint64_t seed, double dt_sigma_s, double dphi_sigma_rad, calib::CalibrationResult& r) {
  std::mt19937_64 rng(seed);
  calib::synth::CampaignSpec spec;
  spec.frames_per_orientation = 2;
  spec.truth = calib::synth::typical_errors();
  const calib::Campaign c = calib::synth::make_campaign(spec, rng);
  calib::CalibrationOptions o;
  o.fit = calib::all_params();
  o.fit[calib::kDt] = o.fit[calib::kDphi] = false;
  o.held_prior_sigma[calib::kDt] = dt_sigma_s;
  o.held_prior_sigma[calib::kDphi] = dphi_sigma_rad;
  std::string error;
  const bool ok = calib::calibrate(c, calib::CalibrationParams{}, o, r, error);
  EXPECT_TRUE(ok) << error;
  return ok;
}

}  // namespace

// dss calibrate's 14 x 14: the fitted block is the fit's covariance, held dt and dphi carry their
// prior variance and the fit's response to them, and the JSON writes it in kParamNames order.
TEST(CalibrationCovariance, CalibrateWritesTheFullCovarianceWithHeldPriors) {
  calib::CalibrationResult r;
  ASSERT_TRUE(calibrate_held(11, 0.05, 1e-6, r));
  EXPECT_TRUE(r.calibration_cov_error.empty()) << r.calibration_cov_error;
  EXPECT_EQ(calibration_cov_valid(r.calibration_cov), Status::kOk);
  EXPECT_DOUBLE_EQ(r.calibration_cov(calib::kDt, calib::kDt), 0.05 * 0.05);
  EXPECT_DOUBLE_EQ(r.calibration_cov(calib::kDphi, calib::kDphi), 1e-12);
  EXPECT_EQ(r.calibration_cov(calib::kDt, calib::kDphi), 0.0);  // independent priors
  // The fitted block is `covariance` (svd.params order = the fitted parameters in index order).
  ASSERT_EQ(r.svd.params.size(), 12u);
  for (std::size_t a = 0; a < 12; ++a)
    for (std::size_t b = 0; b < 12; ++b)
      EXPECT_NEAR(r.calibration_cov(r.svd.params[a], r.svd.params[b]),
                  r.covariance(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)),
                  1e-12 * std::sqrt(r.covariance(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(a)) *
                                    r.covariance(static_cast<Eigen::Index>(b), static_cast<Eigen::Index>(b))));
  // dt moves the fitted r_x3, r_y3 (a turn about the vertical looks like a clock error to
  // tilted frames): its cross-terms are not zero.
  EXPECT_NE(r.calibration_cov(calib::kRx3, calib::kDt), 0.0);
  EXPECT_EQ(r.calibration_cov(calib::kRx3, calib::kDt), r.calibration_cov(calib::kDt, calib::kRx3));
  const nlohmann::ordered_json j = calib::result_to_json(r);
  ASSERT_TRUE(j.contains("calibration_cov"));
  EXPECT_EQ(j["calibration_cov"]["names"][6], "dt_s");
  EXPECT_EQ(j["calibration_cov"]["matrix"].size(), 14u);
  EXPECT_DOUBLE_EQ(j["calibration_cov"]["matrix"][6][6].get<double>(), 0.05 * 0.05);
}

// What dss upload-calibration sends for a dss calibrate result: the float factor L of
// SET_CALIBRATION_COV, whose L L^T (as the firmware computes it) is the 14 x 14 to 1e-6 of the
// standard deviations, a held parameter without a prior a zero row; an indefinite matrix is
// refused rather than rounded into something else.
TEST(CalibrationCovariance, FirmwareFactorReproducesACalibrateResult) {
  calib::CalibrationResult r;
  ASSERT_TRUE(calibrate_held(12, 0.05, 0.0, r));  // dphi held with no prior: variance 0
  protocol::CalibrationCovSettings f;
  double max_error = 1.0;
  ASSERT_EQ(host::calibration_cov_factor(r.calibration_cov, f, max_error), "");
  EXPECT_LT(max_error, 1e-6);
  EXPECT_EQ(f.present, 1);
  for (int j = 0; j <= calib::kDphi; ++j) EXPECT_EQ(f.factor[protocol::cov_factor_index(calib::kDphi, j)], 0.0f);
  const CalibrationCovMatrix back = protocol::calibration_cov_of(f).p;
  for (int i = 0; i < kCalibrationParams; ++i)
    EXPECT_NEAR(std::sqrt(back(i, i)), std::sqrt(r.calibration_cov(i, i)), 1e-6 * std::sqrt(r.calibration_cov(i, i)) + 1e-30);
  // Every entry is within the firmware's range: the payloads are accepted as they are.
  std::uint8_t bytes[512];
  protocol::CalibrationCovSettings parsed;
  EXPECT_TRUE(protocol::read_calibration_cov(bytes, protocol::write_calibration_cov(f, bytes, sizeof bytes), parsed));

  CalibrationCovMatrix indef = CalibrationCovMatrix::Zero();
  indef.diagonal().setConstant(1e-10);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      if (a != b) indef(a, b) = -0.6e-10;
  protocol::CalibrationCovSettings untouched;
  EXPECT_NE(host::calibration_cov_factor(indef, untouched, max_error), "");
  EXPECT_EQ(untouched.present, 0);
}

// The inclinometer columns are analytic (rotation vector, eq. 56's linear parameters, eq. 6's
// normalisation); central differences of the whole measurement model must agree, for zero,
// typical and large misalignments, tilts and temperatures away from T_cal.
TEST(CalibrationCovariance, InclinometerJacobianIsTheModelsOwnDerivative) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 30; ++trial) {
    InclinometerCalibration cal;
    const double r_size = trial < 5 ? 0.0 : trial < 20 ? 1e-4 : 0.1;
    cal.r_x_rad = r_size * Vec3(u(rng), u(rng), u(rng));
    cal.r_y_rad = r_size * Vec3(u(rng), u(rng), u(rng));
    for (int a = 0; a < 2; ++a) {
      cal.scale[a] = 1.0 + 0.01 * u(rng);
      cal.k_scale_per_c[a] = 1e-4 * u(rng);
      cal.k_zero_rad_per_c[a] = 1e-5 * u(rng);
    }
    InclinometerReading reading{0.3 * u(rng), 0.3 * u(rng), 20.0 + 15.0 * u(rng)};
    CalibrationJacobian analytic;
    ASSERT_EQ(inclinometer_jacobian(reading, cal, analytic), Status::kOk);
    const double step[kCalibrationParams] = {1e-6, 1e-6, 1e-6, 1e-6, 1e-6, 1e-6, 0, 0,
                                             1e-6, 1e-6, 1e-6, 1e-6, 1e-7, 1e-7};
    for (int k = 0; k < kCalibrationParams; ++k) {
      if (step[k] == 0.0) {
        EXPECT_EQ(analytic.col(k).norm(), 0.0);
        continue;
      }
      auto moved = [&](double by) {
        InclinometerCalibration c = cal;
        double* p = k < 3 ? &c.r_x_rad(k) : k < 6 ? &c.r_y_rad(k - 3)
                  : k < 10 ? &c.scale[k - 8] : k < 12 ? &c.k_scale_per_c[k - 10] : &c.k_zero_rad_per_c[k - 12];
        *p += by;
        Vec3 g;
        EXPECT_EQ(gravity_a_from_reading(reading, c, g), Status::kOk);
        return g;
      };
      const Vec3 numeric = (moved(step[k]) - moved(-step[k])) / (2.0 * step[k]);
      EXPECT_LE((analytic.col(k) - numeric).norm(), 1e-6 * (1.0 + numeric.norm()))
          << "trial " << trial << " column " << k << ": " << analytic.col(k).transpose() << " vs " << numeric.transpose();
    }
  }
}
