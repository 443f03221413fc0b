#include "host/solve_pipeline.hpp"

#include <cmath>

#include "astro/mars_time.hpp"
#include "core/frames.hpp"
#include "core/geodesy.hpp"
#include "core/inclinometer_model.hpp"
#include "protocol/integrity_config.hpp"

namespace dss::host {

namespace {

std::optional<astro::StarPlace> place_from_record(const StarRecord& s) {
  if (!s.ra_deg || !s.dec_deg) return std::nullopt;
  return astro::star_place_from_catalog_units(*s.ra_deg, *s.dec_deg, s.pmra_mas_per_yr.value_or(0.0),
                                              s.pmdec_mas_per_yr.value_or(0.0), s.plx_mas.value_or(0.0));
}

// The measured star's ICRS direction: airless s~_S through C_SI^T, less the aberration and
// light deflection of the frame's context (to first order: 20" of aberration leave < 0.01").
Vec3 natural_direction_i(const fix::FixPipeline& p, const Mat3& c_si, const Vec3& v_s) {
  const Vec3 apparent_i = c_si.transpose() * p.airless_s(v_s);
  const Vec3 shift = p.apparent().direction_i(apparent_i) - apparent_i;
  return (apparent_i - shift).normalized();
}

// Mars fixes carry the planetographic latitude beside the planetocentric one, the Mars Sol Date
// and the local mean solar time at the fix's longitude (docs/bodies.md).
void add_mars_fields(const fix::Fix& f, const astro::LeapSecondTable* table, FixRecord& rec) {
  rec.lat_planetographic_deg = f.lat_planetographic_rad * kDegPerRad;
  astro::JulianDate tt;
  if (astro::utc_to_tt(f.t, tt, table ? *table : astro::LeapSecondTable::builtin()) != Status::kOk) return;
  const astro::MarsTime m = astro::mars_time(tt, f.lon_rad);
  rec.msd = m.msd;
  rec.lmst_h = m.lmst_h;
}

std::string refusal_error(const fix::Fix& f) {
  if (f.integrity != fix::Integrity::kNotSolved) return std::string("integrity: ") + fix::to_string(f.integrity);
  return std::string("solve: ") + to_string(f.solve_status);
}

}  // namespace

fix::PipelineConfig pipeline_config(const Config& c, const PipelineOptions& o) {
  fix::PipelineConfig p;
  p.incl = c.incl;
  p.c_sa = c.c_sa;
  p.noise = c.noise;
  p.eop = c.eop;
  p.atmosphere = c.atmosphere;
  p.dt_s = c.dt_s;
  p.dphi_rad = c.dphi_rad;
  p.calibration_cov = c.calibration_cov;
  p.xi_rad = c.xi_arcsec * kRadPerArcsec;
  p.eta_rad = c.eta_arcsec * kRadPerArcsec;
  p.unit_norm = o.unit_norm;
  protocol::apply_integrity_settings(c.integrity, p);
  p.fast_path_max_s = o.fast_path_max_s;
  p.h_m = o.h_m;
  p.diurnal_aberration = o.diurnal_iteration;
  p.nutation = o.nutation;
  p.leap_seconds = o.leap_seconds;
  p.body = c.body_id;
  return p;
}

SolveSession::SolveSession(const Config& config, const PipelineOptions& options)
    : config_(config), options_(options) {
  configured_ = pipeline_.configure(pipeline_config(config, options)) == Status::kOk;
}

void SolveSession::apply_deflection_model(fix::Fix& f) {
  // The deflection varies over kilometres, the fix moves by the deflection (at most a few km):
  // a few rounds settle it far below a millimetre.
  constexpr int kRounds = 4;
  constexpr double kSettledRad = 1e-11;
  DeflectionAtFix d;
  for (int k = 0; k < kRounds; ++k) {
    d = options_.deflection_model(f.lat_rad, f.lon_rad, options_.h_m, f.t);
    const double lat0 = f.lat_rad, lon0 = f.lon_rad;
    pipeline_.set_deflection(d.xi_rad, d.eta_rad);
    pipeline_.to_geodetic(f);
    if (std::fabs(f.lat_rad - lat0) < kSettledRad && std::fabs(wrap_pi(f.lon_rad - lon0)) < kSettledRad) break;
  }
  f.cov.cov_north_east_m2(0, 0) += d.sigma_north_m * d.sigma_north_m;
  f.cov.cov_north_east_m2(1, 1) += d.sigma_east_m * d.sigma_east_m;
  f.cov.sigma_geo_m = std::sqrt(f.cov.cov_north_east_m2.trace());
}

bool SolveSession::feed(const ObservationFrame& f, int pool_frames, PipelineCounters& counters,
                        std::optional<Mat3>& c_fs, std::string& error) {
  const std::string where = "line " + std::to_string(f.line) + ": ";
  if (!f.incl) {
    error = where + "no inclinometer reading (incl)";
    return false;
  }
  InclinometerReading reading;
  reading.x_rad = f.incl->x_deg * kRadPerDeg;
  reading.y_rad = f.incl->y_deg * kRadPerDeg;
  reading.temp_c = f.incl->temp_c.value_or(config_.incl.t_cal_c);
  const fix::FrameOutcome begun = pipeline_.begin_frame(f.utc, reading);
  std::optional<Mat3> c_si;
  if (f.q_si) c_si = f.q_si->toRotationMatrix();
  if (begun.integrity == fix::Integrity::kOk) {
    if (c_si && !c_fs) c_fs = Mat3(pipeline_.apparent().c_fi() * c_si->transpose());
    for (const StarRecord& s : f.stars) {
      std::optional<astro::StarPlace> place = place_from_record(s);
      if (!place && options_.lookup) {
        StarLookupQuery q;
        q.record = &s;
        if (c_si) q.s_inertial_approx = natural_direction_i(pipeline_, *c_si, s.v_s);
        place = options_.lookup(q);
      }
      if (!place) {
        ++counters.stars_unidentified;
        continue;
      }
      pipeline_.add_star(s.v_s, *place, s.id ? static_cast<std::uint32_t>(*s.id) : 0xFFFFFFFFu - counters.stars_used);
      ++counters.stars_used;
    }
  }
  pipeline_.end_frame(pool_frames);
  return true;
}

FixRecord SolveSession::solve(std::span<const ObservationFrame* const> frames, PipelineCounters* counters) {
  FixRecord rec;
  rec.n_frames = static_cast<int>(frames.size());
  if (frames.empty()) {
    rec.error = "no frames";
    return rec;
  }
  rec.t = frames[0]->t;
  if (!configured_) {
    rec.error = "config: invalid noise figures or body";
    return rec;
  }
  PipelineCounters pc;
  std::optional<Mat3> c_fs_first;
  std::string error;
  pipeline_.reset_pool();
  Vec3 g_a_first = Vec3::Zero();
  for (std::size_t k = 0; k < frames.size(); ++k) {
    if (!feed(*frames[k], static_cast<int>(frames.size()), pc, c_fs_first, error)) {
      if (counters) *counters = pc;
      rec.error = error;
      pipeline_.reset_pool();
      return rec;
    }
    if (k == 0) g_a_first = pipeline_.gravity_a();
  }
  if (counters) *counters = pc;
  fix::Fix f = pipeline_.solve_pool();
  pipeline_.reset_pool();
  if (f.valid && options_.deflection_model) apply_deflection_model(f);
  rec.n_excluded = f.n_excluded;
  rec.integrity = fix::to_string(f.integrity);
  if (!f.valid) {
    rec.error = refusal_error(f);
    return rec;
  }
  rec.valid = true;
  rec.lat_deg = f.lat_rad * kDegPerRad;
  rec.lon_deg = f.lon_rad * kDegPerRad;
  if (config_.body_id == astro::BodyId::kMars) add_mars_fields(f, options_.leap_seconds, rec);
  rec.sigma_geo_m = f.cov.sigma_geo_m;
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 2; ++c) rec.cov_north_east_m2[r][c] = f.cov.cov_north_east_m2(r, c);
  rec.n_stars = f.n_stars;
  rec.n_frames = f.n_frames;
  rec.rms_residual_arcsec = f.rms_residual_rad * kArcsecPerRad;
  if (f.pl_available) rec.protection_level_m = f.protection_level_m;
  if (frames.size() > 1) rec.t = format_iso8601_utc(f.t);
  if (c_fs_first) {
    // C_FN = C_FS C_SA C_AL C_LN (eq. 1), with C_AL from the measured tilt (eq. 9-11).
    const Mat3 c_al = c_al_from_tilt(tilt_from_gravity_a(g_a_first));
    const Mat3 c_fn = *c_fs_first * config_.c_sa * c_al * c_ln_nominal();
    double heading = angles_from_c_fn(c_fn).heading_rad * kDegPerRad;
    if (heading < 0.0) heading += 360.0;
    rec.heading_deg = heading;
  }
  return rec;
}

FixRecord solve_frames(std::span<const ObservationFrame* const> frames, const Config& config,
                       const PipelineOptions& options, PipelineCounters* counters) {
  SolveSession session(config, options);
  return session.solve(frames, counters);
}

}  // namespace dss::host
