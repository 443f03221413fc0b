#include "host/solve_pipeline.hpp"

#include <cmath>

#include "astro/refraction.hpp"
#include "core/frames.hpp"
#include "core/geodesy.hpp"
#include "core/inclinometer_model.hpp"

namespace dss::host {

namespace {

std::optional<astro::StarPlace> place_from_record(const StarRecord& s) {
  if (!s.ra_deg || !s.dec_deg) return std::nullopt;
  return astro::star_place_from_catalog_units(*s.ra_deg, *s.dec_deg, s.pmra_mas_per_yr.value_or(0.0),
                                              s.pmdec_mas_per_yr.value_or(0.0), s.plx_mas.value_or(0.0));
}

}  // namespace

bool build_star_batch(std::span<const ObservationFrame* const> frames, const Config& config,
                      const PipelineOptions& options, double approx_lat_rad,
                      double approx_lon_rad, BatchBuild& out, std::string& error) {
  return build_star_batch_with(frames, config, options, approx_lat_rad, approx_lon_rad, true, out,
                               error);
}

bool build_star_batch_with(std::span<const ObservationFrame* const> frames, const Config& config,
                           const PipelineOptions& options, double approx_lat_rad,
                           double approx_lon_rad, bool diurnal, BatchBuild& out,
                           std::string& error) {
  const int n_frames = static_cast<int>(frames.size());
  if (n_frames < 1) {
    error = "no frames";
    return false;
  }
  if (n_frames > kMaxFrames) {
    error = "more than " + std::to_string(kMaxFrames) + " frames in one solve";
    return false;
  }
  const astro::Refraction refraction(config.atmosphere);
  const astro::UtcTime t0 = frames[0]->utc;
  astro::ApparentPlaceOptions ap_options;
  ap_options.nutation = options.nutation;
  ap_options.diurnal_aberration = diurnal;

  // Every time-dependent quantity is evaluated at t_stamped + dt (DESIGN.md §3).
  astro::UtcTime t0_eval;
  if (astro::utc_plus_seconds(t0, config.dt_s, t0_eval) != Status::kOk) {
    error = "time " + frames[0]->t + " is outside the leap-second table (before 1972)";
    return false;
  }
  astro::ApparentPlace base;
  Status st = base.prepare(t0_eval, config.eop, approx_lat_rad, approx_lon_rad, options.h_m, ap_options);
  if (st != Status::kOk) {
    error = std::string("apparent place: ") + to_string(st);
    return false;
  }

  BatchBuild b;
  int total = 0;
  for (const ObservationFrame* f : frames) total += static_cast<int>(f->stars.size());
  // Rows are filled first, then the batch is sized to the stars actually used.
  StarMatrix s_f_rows(std::min(total, kMaxStars), 3), s_s_rows(std::min(total, kMaxStars), 3);
  std::array<std::uint8_t, kMaxStars> frame_of{};
  int row = 0;
  double offset_sum_s = 0.0;
  for (int k = 0; k < n_frames; ++k) {
    const ObservationFrame& f = *frames[static_cast<std::size_t>(k)];
    if (!f.incl) {
      error = "line " + std::to_string(f.line) + ": no inclinometer reading (incl)";
      return false;
    }
    double offset_s = 0.0;
    if (astro::utc_elapsed_s(t0, f.utc, offset_s) != Status::kOk) {
      error = "line " + std::to_string(f.line) + ": time outside the leap-second table";
      return false;
    }
    offset_sum_s += offset_s;
    astro::ApparentPlace ap = base;
    if (k > 0) {
      if (std::fabs(offset_s) <= options.fast_path_max_s) {
        ap.advance(offset_s);  // hold precession-nutation and polar motion, turn about the CIP
      } else {
        astro::UtcTime tk;
        if (astro::utc_plus_seconds(f.utc, config.dt_s, tk) != Status::kOk ||
            ap.prepare(tk, config.eop, approx_lat_rad, approx_lon_rad, options.h_m, ap_options) !=
                Status::kOk) {
          error = "line " + std::to_string(f.line) + ": apparent place failed";
          return false;
        }
      }
    }
    InclinometerReading reading;
    reading.x_rad = f.incl->x_deg * kRadPerDeg;
    reading.y_rad = f.incl->y_deg * kRadPerDeg;
    reading.temp_c = f.incl->temp_c.value_or(config.incl.t_cal_c);
    Vec3 g_a;
    if (gravity_a_from_reading(reading, config.incl, g_a) != Status::kOk) {
      error = "line " + std::to_string(f.line) + ": inclinometer reading out of range";
      return false;
    }
    const Vec3 g_s = config.c_sa * g_a;
    b.batch.set_gravity(k, g_s);
    std::optional<Mat3> c_si;
    if (f.q_si) c_si = f.q_si->toRotationMatrix();
    if (k == 0) {
      b.g_a_first = g_a;
      if (c_si) b.c_fs_first = Mat3(ap.c_fi() * c_si->transpose());
    }
    for (const StarRecord& s : f.stars) {
      std::optional<astro::StarPlace> place = place_from_record(s);
      if (!place && options.lookup) {
        StarLookupQuery q;
        q.record = &s;
        if (c_si) q.s_inertial_approx = Vec3(c_si->transpose() * s.v_s);
        place = options.lookup(q);
      }
      if (!place) {
        ++b.counters.stars_unidentified;
        continue;
      }
      if (row >= kMaxStars) {
        error = "more than " + std::to_string(kMaxStars) + " stars in one solve";
        return false;
      }
      s_f_rows.row(row) = ap.star_f(*place).transpose();
      s_s_rows.row(row) = refraction.remove(s.v_s, -g_s).transpose();
      frame_of[static_cast<std::size_t>(row)] = static_cast<std::uint8_t>(k);
      ++row;
    }
  }
  st = b.batch.reset(row, n_frames);
  if (st != Status::kOk) {
    error = to_string(st);
    return false;
  }
  for (int i = 0; i < row; ++i) {
    b.batch.set_star(i, s_f_rows.row(i).transpose(), s_s_rows.row(i).transpose(),
                     frame_of[static_cast<std::size_t>(i)]);
  }
  b.counters.stars_used = row;
  b.mean_t_offset_s = offset_sum_s / n_frames;
  out = b;
  return true;
}

namespace {

struct SolvedFix {
  GravitySolution sol;
  FixCovariance cov;
  GeoAngles astro;  // astronomic latitude/longitude of the solution
};

bool solve_batch(const StarBatch& batch, const Config& config, const PipelineOptions& options,
                 SolvedFix& out, std::string& error) {
  const Status st = options.unit_norm ? solve_gravity_unit_norm(batch, SolveOptions{}, out.sol)
                                      : solve_gravity(batch, SolveOptions{}, out.sol);
  if (st != Status::kOk) {
    error = std::string("solve: ") + to_string(st);
    return false;
  }
  if (fix_covariance(batch, out.sol, config.noise, kWgs84, out.cov) != Status::kOk) {
    error = "covariance: invalid noise figures";
    return false;
  }
  out.astro = lat_lon_from_gravity_f(out.sol.g_f);
  return true;
}

}  // namespace

FixRecord solve_frames(std::span<const ObservationFrame* const> frames, const Config& config,
                       const PipelineOptions& options, PipelineCounters* counters) {
  FixRecord rec;
  rec.n_frames = static_cast<int>(frames.size());
  if (frames.empty()) {
    rec.error = "no frames";
    return rec;
  }
  rec.t = frames[0]->t;
  std::string error;
  BatchBuild build;
  SolvedFix fix;
  // Pass 1: geocentric observer (no diurnal aberration: <= 0.32", ~10 m).
  if (!build_star_batch_with(frames, config, options, 0.0, 0.0, false, build, error) ||
      !solve_batch(build.batch, config, options, fix, error)) {
    if (counters) *counters = build.counters;
    rec.error = error;
    return rec;
  }
  // Pass 2: the diurnal aberration for the position just solved.
  if (options.diurnal_iteration) {
    BatchBuild build2;
    SolvedFix fix2;
    if (!build_star_batch_with(frames, config, options, fix.astro.lat_rad, fix.astro.lon_rad, true,
                               build2, error) ||
        !solve_batch(build2.batch, config, options, fix2, error)) {
      if (counters) *counters = build2.counters;
      rec.error = error;
      return rec;
    }
    build = build2;
    fix = fix2;
  }
  if (counters) *counters = build.counters;

  // Astronomic -> geodetic (phi = Phi - xi, lambda = Lambda - eta / cos phi), then the
  // calibration's latitude bias.
  const double lat = fix.astro.lat_rad - config.xi_arcsec * kRadPerArcsec + config.dphi_rad;
  const double lon = wrap_pi(fix.astro.lon_rad - config.eta_arcsec * kRadPerArcsec / std::cos(lat));
  rec.valid = true;
  rec.lat_deg = lat * kDegPerRad;
  rec.lon_deg = lon * kDegPerRad;
  rec.sigma_geo_m = fix.cov.sigma_geo_m;
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 2; ++c) rec.cov_north_east_m2[r][c] = fix.cov.cov_north_east_m2(r, c);
  rec.n_stars = build.batch.n_stars;
  rec.rms_residual_arcsec = rms_residual_rad(build.batch, fix.sol.g_f) * kArcsecPerRad;
  if (frames.size() > 1) {
    astro::UtcTime mean;
    if (astro::utc_plus_seconds(frames[0]->utc, build.mean_t_offset_s, mean) == Status::kOk) {
      rec.t = format_iso8601_utc(mean);
    }
  }
  if (build.c_fs_first) {
    // C_FN = C_FS C_SA C_AL C_LN (eq. 1), with C_AL from the measured tilt (eq. 9-11).
    const Mat3 c_al = c_al_from_tilt(tilt_from_gravity_a(build.g_a_first));
    const Mat3 c_fn = *build.c_fs_first * config.c_sa * c_al * c_ln_nominal();
    double heading = angles_from_c_fn(c_fn).heading_rad * kDegPerRad;
    if (heading < 0.0) heading += 360.0;
    rec.heading_deg = heading;
  }
  return rec;
}

}  // namespace dss::host
