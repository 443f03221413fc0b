#include "firmware/fix_engine.hpp"

#include "core/dss_assert.hpp"

#include <cmath>

#include "catalog/catalog.hpp"
#include "core/dss_assert.hpp"
#include "protocol/calibration_cov_config.hpp"
#include "protocol/integrity_config.hpp"

namespace dss::firmware {

namespace {

constexpr double kRadPerMas = kRadPerArcsec * 1e-3;

// The settings' body codes are the bodies' ids (docs/bodies.md).
static_assert(static_cast<int>(protocol::BodyCode::kEarth) == static_cast<int>(astro::BodyId::kEarth) &&
              static_cast<int>(protocol::BodyCode::kMars) == static_cast<int>(astro::BodyId::kMars) &&
              static_cast<int>(protocol::BodyCode::kMoon) == static_cast<int>(astro::BodyId::kMoon) &&
              protocol::kBodyCodeMax + 1 == astro::kBodyCount);

std::uint16_t clamp_u16(int n) { return static_cast<std::uint16_t>(n < 0 ? 0 : (n > 65535 ? 65535 : n)); }
std::uint8_t clamp_u8(int n) { return static_cast<std::uint8_t>(n < 0 ? 0 : (n > 255 ? 255 : n)); }

bool integrity_refusal(fix::Integrity s) {
  return s != fix::Integrity::kOk && s != fix::Integrity::kExcluded &&
         s != fix::Integrity::kUnavailable && s != fix::Integrity::kNotSolved;
}

}  // namespace

fix::PipelineConfig pipeline_config(const protocol::Settings& s) {
  fix::PipelineConfig p;
  const auto& c = s.calibration;
  p.incl.r_x_rad = Vec3(c.r_x_rad[0], c.r_x_rad[1], c.r_x_rad[2]);
  p.incl.r_y_rad = Vec3(c.r_y_rad[0], c.r_y_rad[1], c.r_y_rad[2]);
  for (int i = 0; i < 2; ++i) {
    p.incl.scale[i] = c.scale[i];
    p.incl.k_scale_per_c[i] = c.k_scale_per_c[i];
    p.incl.k_zero_rad_per_c[i] = c.k_zero_rad_per_c[i];
  }
  p.incl.t_cal_c = c.t_cal_c;
  p.dt_s = c.dt_s;
  p.dphi_rad = c.dphi_rad;
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) p.c_sa(r, k) = s.mount.c_sa[3 * r + k];
  p.noise.sigma_star_rad = s.noise.sigma_star_arcsec * kRadPerArcsec;
  p.noise.sigma_incl_rad = s.noise.sigma_incl_arcsec * kRadPerArcsec;
  p.eop.dut1_s = s.eop.dut1_s;
  p.eop.xp_rad = s.eop.xp_arcsec * kRadPerArcsec;
  p.eop.yp_rad = s.eop.yp_arcsec * kRadPerArcsec;
  p.eop.dx_rad = s.eop.dx_mas * kRadPerMas;
  p.eop.dy_rad = s.eop.dy_mas * kRadPerMas;
  p.atmosphere.pressure_hpa = s.atmosphere.pressure_hpa;
  p.atmosphere.temp_c = s.atmosphere.temp_c;
  p.atmosphere.rh = s.atmosphere.rh;
  p.atmosphere.wavelength_um = s.atmosphere.wavelength_um;
  p.atmosphere.model = s.atmosphere.refraction_model ? astro::RefractionModel::kBennett
                                                     : astro::RefractionModel::kRefco;
  p.xi_rad = s.deflection.xi_arcsec * kRadPerArcsec;
  p.eta_rad = s.deflection.eta_arcsec * kRadPerArcsec;
  p.unit_norm = s.batch.solver == static_cast<std::uint8_t>(protocol::SolverKind::kUnitNorm);
  protocol::apply_integrity_settings(s.integrity, p);
  p.calibration_cov = protocol::calibration_cov_of(s.calibration_cov);
  p.fast_path_max_s = kFastPathMaxS;
  p.body = static_cast<astro::BodyId>(s.body.body);
  p.h_m = s.body.height_m;
  return p;
}

void fix_messages(const fix::Fix& f, std::uint16_t condition_flags, protocol::FixMessage& m,
                  protocol::IntegrityMessage& im) {
  using namespace protocol;
  m = FixMessage{};
  m.t_utc_us = f.t.t_utc_us;
  m.n_stars = clamp_u8(f.n_stars);
  m.n_frames = clamp_u8(f.n_frames);
  m.flags = condition_flags;
  if (f.n_excluded > 0 || f.integrity == fix::Integrity::kExcluded) m.flags |= kFixOutliersRejected;
  if (f.solve_status == Status::kIllConditioned || (f.valid && f.condition > kIllConditionedWarning))
    m.flags |= kFixIllConditioned;
  if (!f.valid && integrity_refusal(f.integrity)) m.flags |= kFixIntegrityFailed;
  if (f.valid) {
    m.flags |= kFixValid;
    m.lat_rad = f.lat_rad;
    m.lon_rad = f.lon_rad;
    m.cov_nn_m2 = static_cast<float>(f.cov.cov_north_east_m2(0, 0));
    m.cov_ne_m2 = static_cast<float>(f.cov.cov_north_east_m2(0, 1));
    m.cov_ee_m2 = static_cast<float>(f.cov.cov_north_east_m2(1, 1));
    m.sigma_geo_m = static_cast<float>(f.cov.sigma_geo_m);
    m.rms_residual_arcsec = static_cast<float>(f.rms_residual_rad * kArcsecPerRad);
  }
  im = IntegrityMessage{};
  im.state = static_cast<std::uint8_t>(f.integrity);
  im.n_stars = clamp_u16(f.n_stars);
  im.n_excluded = clamp_u16(f.n_excluded);
  im.n_frames = clamp_u16(f.n_frames);
  if (f.valid && f.pl_available) {
    im.flags |= kIntegrityPlAvailable;
    im.protection_level_m = static_cast<float>(f.protection_level_m);
  }
}

void FixEngine::configure(const protocol::Settings& s) {
  settings_ = s;
  pipeline_.configure(pipeline_config(s));
  pool_size_ = s.batch.frames_per_fix < 1 ? 1 : s.batch.frames_per_fix;
  if (pool_size_ > kMaxFrames) pool_size_ = kMaxFrames;
  sliding_ = s.batch.pooling == static_cast<std::uint8_t>(protocol::Pooling::kSliding);
  reset_pool();
}

void FixEngine::feed(const st16rt::TrackerResult& tracker, const InclinometerSample& incl,
                     int pool_frames, fix::FrameOutcome& outcome) {
  InclinometerReading reading;
  reading.x_rad = incl.x_rad;
  reading.y_rad = incl.y_rad;
  reading.temp_c = incl.temp_c;
  if (pipeline_.begin_frame(astro::UtcTime{tracker.t_exposure_us, false}, reading).integrity ==
      fix::Integrity::kOk) {
    DSS_ASSERT(tracker.n_stars <= tracker.stars.size(), tracker.n_stars);  // the decoder's bound
    for (std::size_t i = 0; i < tracker.n_stars; ++i) {
      catalog::CatalogEntry e;
      if (!catalog::find_by_id(tracker.stars[i].id, e)) {
        ++counters_.stars_unidentified;
        continue;
      }
      astro::StarPlace place;
      place.ra_rad = e.ra_rad;
      place.dec_rad = e.dec_rad;
      place.pmra_rad_per_yr = e.pmra_rad_per_yr;
      place.pmdec_rad_per_yr = e.pmdec_rad_per_yr;
      place.parallax_rad = e.parallax_rad;
      const auto& v = tracker.stars[i].v_s;
      pipeline_.add_star(Vec3(v[0], v[1], v[2]), place, tracker.stars[i].id);
    }
  }
  outcome = pipeline_.end_frame(pool_frames);
}

bool FixEngine::emit(const fix::Fix& f, std::uint16_t flags, protocol::FixMessage& out) {
  fix_messages(f, flags, out, integrity_);
  counters_.last_solve_status = f.solve_status;
  if (!f.valid && f.solve_status != Status::kOk) ++counters_.solve_failures;
  if (out.flags & protocol::kFixIntegrityFailed) ++counters_.integrity_failures;
  const fix::PipelineCounters& pc = pipeline_.counters();
  counters_.outliers_rejected = pc.stars_excluded;
  counters_.astro_full = pc.astro_full;
  counters_.astro_fast = pc.astro_fast;
  return true;
}

bool FixEngine::add_frame(const st16rt::TrackerResult& tracker, const InclinometerSample& incl,
                          const FrameConditions& cond, protocol::FixMessage& out) {
  using namespace protocol;
  ++counters_.frames;
  std::uint16_t flags = 0;
  if (!settings_.calibration_set) flags |= kFixDefaultCalibration;
  if (cond.moving) flags |= kFixMoving;
  // Motion breaks a pool: a window must be one stationary orientation; while moving every
  // frame is its own fix.
  if (cond.moving) reset_pool();
  const int pool = cond.moving ? 1 : pool_size_;
  if (sliding_ && pipeline_.pool_frames_accumulated() == pool) pipeline_.drop_oldest();
  fix::FrameOutcome outcome;
  feed(tracker, incl, pool, outcome);
  // Stale when any frame of the pool (or of the last N, sliding) was.
  frames_since_stale_ = cond.stale ? 0 : frames_since_stale_ + 1;
  if (sliding_ ? frames_since_stale_ < pool : pool_stale_ || cond.stale) flags |= kFixStale;
  pool_stale_ = pool_stale_ || cond.stale;
  if (!outcome.accepted && (sliding_ || pool == 1)) {
    // Refused: this frame's own invalid FIX, the window kept.
    fix::Fix refused;
    refused.t = astro::UtcTime{tracker.t_exposure_us, false};
    refused.n_frames = 1;
    refused.n_stars = pipeline_.frame_stars();
    refused.integrity = outcome.integrity;
    refused.solve_status = outcome.status;
    emit(refused, flags, out);
    if (pool == 1) reset_pool();
    return true;
  }
  const bool due = sliding_ ? pipeline_.pool_frames_accumulated() >= pool
                            : pipeline_.pool_frames_attempted() >= pool;
  if (!due) return false;
  emit(pipeline_.solve_pool(), flags, out);
  if (!sliding_ || cond.moving) reset_pool();
  return true;
}

}  // namespace dss::firmware
