#include "calibration_cov_study.hpp"

#include <chrono>
#include <cmath>
#include <random>

#include "astro/apparent_place.hpp"
#include "core/frames.hpp"
#include "core/geodesy.hpp"
#include "fix/fix_pipeline.hpp"
#include "sim/catalog_sky.hpp"
#include "sim/scene_simulator.hpp"

namespace dss::calib::study {

namespace {

// 2024-03-01T02:00:00Z: a night at the campaign's site; the fixes spread over the next 6 h.
constexpr std::int64_t kFirstFixUs = 1709258400LL * 1000000;
constexpr double kFixTiltMaxRad = 10.0 * kRadPerDeg;

const sim::StarListSky& sky() {
  static const sim::StarListSky s = sim::make_catalog_sky(8.0);
  return s;
}

struct Fitted {
  CalibrationParams truth, fitted;
  Eigen::Matrix<double, kNumParams, kNumParams> cov;
  Campaign campaign;
};

bool fit_campaign(const StudyOptions& o, std::mt19937_64& rng, Fitted& f, std::string& error) {
  std::normal_distribution<double> n01(0.0, 1.0);
  synth::CampaignSpec spec;
  spec.frames_per_orientation = o.frames_per_orientation;
  spec.truth = synth::typical_errors();
  CalibrationOptions co;
  if (o.fit_site) {  // held at 0 (configured), true values drawn from their priors
    spec.truth.x[kDt] = o.dt_sigma_s * n01(rng);
    spec.truth.x[kDphi] = o.dphi_sigma_arcsec * kRadPerArcsec * n01(rng);
    co.fit_site = true;
    co.held_prior_sigma[kDt] = o.dt_sigma_s;
    co.held_prior_sigma[kDphi] = o.dphi_sigma_arcsec * kRadPerArcsec;
  }
  f.truth = spec.truth;
  f.campaign = synth::make_campaign(spec, rng);
  const CalibrationParams start;
  if (o.fit_site && !estimate_site(f.campaign, start, f.campaign.site)) {
    error = "no starting site";
    return false;
  }
  CalibrationResult r;
  if (!calibrate(f.campaign, start, co, r, error)) return false;
  if (!r.calibration_cov_error.empty()) {
    error = r.calibration_cov_error;
    return false;
  }
  f.fitted = r.fitted;
  f.cov = r.calibration_cov;
  f.campaign.site = {spec.lat_deg * kRadPerDeg, spec.lon_deg * kRadPerDeg, 0.0};  // the truth
  return true;
}

fix::PipelineConfig pipeline_for(const Fitted& f, bool with_term) {
  fix::PipelineConfig pc;
  pc.incl = f.fitted.inclinometer();
  pc.dt_s = f.fitted.x[kDt];
  pc.dphi_rad = f.fitted.x[kDphi];
  pc.noise = f.campaign.setup.noise;
  pc.h_m = 0.0;
  pc.calibration_cov.present = with_term;
  pc.calibration_cov.p = f.cov;
  return pc;
}

sim::PlannedOrientation random_orientation(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double tilt = kFixTiltMaxRad * std::sqrt(u01(rng)), az = kTwoPi * u01(rng);
  const Vec3 g_a(std::sin(tilt) * std::cos(az), -std::sin(tilt) * std::sin(az), -std::cos(tilt));
  sim::PlannedOrientation p;
  p.heading_rad = kTwoPi * u01(rng);
  p.tilt = tilt_from_gravity_a(g_a);
  return p;
}

// One pooled fix through both pipelines; the squared error and sigma_geo^2 of each (m^2).
struct FixSample {
  double err2_m2 = 0.0, var_with_m2 = 0.0, var_without_m2 = 0.0;
};

bool pooled_fix(const StudyOptions& o, const Fitted& f, std::mt19937_64& rng, sim::Xoshiro256pp& xo,
                fix::FixPipeline& with, fix::FixPipeline& without, FixSample& out) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  sim::SceneConfig sc;
  sc.lat_rad = f.campaign.site.lat_rad;
  sc.lon_rad = f.campaign.site.lon_rad;
  sc.h_m = 0.0;
  sc.calibration = {f.truth.inclinometer(), f.truth.x[kDt], f.truth.x[kDphi]};
  sc.sigma_star_rad = f.campaign.setup.noise.sigma_star_rad;
  sc.sigma_incl_rad = f.campaign.setup.noise.sigma_incl_rad;
  sc.mag_limit = 8.0;
  sc.temp_start_c = 17.0 + 6.0 * u01(rng);  // about the campaign's 19-21 degC
  const sim::SceneSimulator scene(sc, sky());
  const sim::PlannedOrientation orient = random_orientation(rng);
  const auto t0 = kFirstFixUs + static_cast<std::int64_t>(u01(rng) * 6.0 * 3600.0) * 1000000;
  with.reset_pool();
  without.reset_pool();
  for (int k = 0; k < o.frames_per_fix; ++k) {
    sim::SimulatedFrame fr;
    const astro::UtcTime t{t0 + 1000000LL * k, false};
    if (scene.frame(t, 1.0 * k, orient, 1, xo, fr) != Status::kOk) return false;
    for (fix::FixPipeline* p : {&with, &without}) {
      p->begin_frame(t, fr.incl);
      for (const sim::SimulatedStar& s : fr.stars)
        p->add_star(s.v_s, astro::star_place_from_catalog_units(s.ra_deg, s.dec_deg, s.pmra_mas_per_yr,
                                                                 s.pmdec_mas_per_yr, s.plx_mas), s.id);
      p->end_frame(o.frames_per_fix);
    }
  }
  const fix::Fix a = with.solve_pool(), b = without.solve_pool();
  if (!a.valid || !b.valid) return false;
  const CalSite& site = f.campaign.site;
  const double north = (a.lat_rad - site.lat_rad) * meridian_radius_m(kWgs84, site.lat_rad);
  const double east = wrap_pi(a.lon_rad - site.lon_rad) * prime_vertical_radius_m(kWgs84, site.lat_rad) *
                      std::cos(site.lat_rad);
  out.err2_m2 = north * north + east * east;
  out.var_with_m2 = a.cov.cov_north_east_m2.trace();
  out.var_without_m2 = b.cov.cov_north_east_m2.trace();
  return true;
}

}  // namespace

bool run_study(const StudyOptions& o, StudyResult& out, std::string& error) {
  const auto start = std::chrono::steady_clock::now();
  std::mt19937_64 rng(o.seed);
  sim::Xoshiro256pp xo(o.seed);
  StudyResult r;
  double err2 = 0.0, var_with = 0.0, var_without = 0.0;
  for (int c = 0; c < o.campaigns; ++c) {
    Fitted f;
    if (!fit_campaign(o, rng, f, error)) {
      error = "campaign " + std::to_string(c) + ": " + error;
      return false;
    }
    fix::FixPipeline with, without;
    if (with.configure(pipeline_for(f, true)) != Status::kOk ||
        without.configure(pipeline_for(f, false)) != Status::kOk) {
      error = "campaign " + std::to_string(c) + ": the pipeline refuses the fitted calibration";
      return false;
    }
    for (int k = 0; k < o.fixes_per_campaign; ++k) {
      FixSample s;
      if (!pooled_fix(o, f, rng, xo, with, without, s)) continue;  // a field without stars
      err2 += s.err2_m2;
      var_with += s.var_with_m2;
      var_without += s.var_without_m2;
      ++r.fixes;
    }
    ++r.campaigns;
  }
  if (r.fixes == 0) {
    error = "no fix";
    return false;
  }
  const double n = r.fixes;
  r.rms_error_m = std::sqrt(err2 / n);
  r.rms_sigma_with_m = std::sqrt(var_with / n);
  r.rms_sigma_without_m = std::sqrt(var_without / n);
  r.ratio_with = r.rms_error_m / r.rms_sigma_with_m;
  r.ratio_without = r.rms_error_m / r.rms_sigma_without_m;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out = r;
  return true;
}

}  // namespace dss::calib::study
