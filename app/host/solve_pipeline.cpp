#include "host/solve_pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "astro/refraction.hpp"
#include "core/checked_inverse.hpp"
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

namespace {

// The rows of one solve, host side and of any size.
struct StarRows {
  std::vector<Vec3> s_f, s_s;
  std::vector<int> frame;
  std::vector<Vec3> g_s;  // per frame
  double mean_t_offset_s = 0.0;
  std::optional<Mat3> c_fs_first;
  Vec3 g_a_first = Vec3::Zero();
  PipelineCounters counters;
};

bool build_rows(std::span<const ObservationFrame* const> frames, const Config& config,
                const PipelineOptions& options, double approx_lat_rad, double approx_lon_rad,
                bool diurnal, StarRows& out, std::string& error) {
  if (frames.empty()) {
    error = "no frames";
    return false;
  }
  const astro::Refraction refraction(config.atmosphere);
  const astro::UtcTime t0 = frames[0]->utc;
  astro::ApparentPlaceOptions ap_options;
  ap_options.nutation = options.nutation;
  ap_options.diurnal_aberration = diurnal;
  ap_options.leap_seconds = options.leap_seconds;
  const astro::LeapSecondTable& leaps =
      options.leap_seconds ? *options.leap_seconds : astro::LeapSecondTable::builtin();

  // Every time-dependent quantity is evaluated at t_stamped + dt (DESIGN.md §3).
  astro::UtcTime t0_eval;
  if (astro::utc_plus_seconds(t0, config.dt_s, t0_eval, leaps) != Status::kOk) {
    error = "time " + frames[0]->t + " is outside the leap-second table (before 1972)";
    return false;
  }
  astro::ApparentPlace base;
  const Status st =
      base.prepare(t0_eval, config.eop, approx_lat_rad, approx_lon_rad, options.h_m, ap_options);
  if (st != Status::kOk) {
    error = std::string("apparent place: ") + to_string(st);
    return false;
  }
  StarRows rows;
  double offset_sum_s = 0.0;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const ObservationFrame& f = *frames[k];
    const std::string where = "line " + std::to_string(f.line) + ": ";
    if (!f.incl) {
      error = where + "no inclinometer reading (incl)";
      return false;
    }
    double offset_s = 0.0;
    if (astro::utc_elapsed_s(t0, f.utc, offset_s, leaps) != Status::kOk) {
      error = where + "time outside the leap-second table";
      return false;
    }
    offset_sum_s += offset_s;
    astro::ApparentPlace ap = base;
    if (k > 0) {
      if (std::fabs(offset_s) <= options.fast_path_max_s) {
        ap.advance(offset_s);  // hold precession-nutation and polar motion, turn about the CIP
      } else {
        astro::UtcTime tk;
        if (astro::utc_plus_seconds(f.utc, config.dt_s, tk, leaps) != Status::kOk ||
            ap.prepare(tk, config.eop, approx_lat_rad, approx_lon_rad, options.h_m, ap_options) !=
                Status::kOk) {
          error = where + "apparent place failed";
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
      error = where + "inclinometer reading out of range";
      return false;
    }
    const Vec3 g_s = config.c_sa * g_a;
    rows.g_s.push_back(g_s);
    std::optional<Mat3> c_si;
    if (f.q_si) c_si = f.q_si->toRotationMatrix();
    if (k == 0) {
      rows.g_a_first = g_a;
      if (c_si) rows.c_fs_first = Mat3(ap.c_fi() * c_si->transpose());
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
        ++rows.counters.stars_unidentified;
        continue;
      }
      rows.s_f.push_back(ap.star_f(*place));
      rows.s_s.push_back(refraction.remove(s.v_s, -g_s));
      rows.frame.push_back(static_cast<int>(k));
    }
  }
  rows.counters.stars_used = static_cast<int>(rows.s_f.size());
  rows.mean_t_offset_s = offset_sum_s / static_cast<double>(frames.size());
  out = std::move(rows);
  return true;
}

bool fits_star_batch(const StarRows& rows, const PipelineOptions& options) {
  return static_cast<int>(rows.s_f.size()) <= std::min(kMaxStars, options.max_batch_stars) &&
         static_cast<int>(rows.g_s.size()) <= kMaxFrames;
}

bool batch_from_rows(const StarRows& rows, BatchBuild& out, std::string& error) {
  if (static_cast<int>(rows.g_s.size()) > kMaxFrames) {
    error = "more than " + std::to_string(kMaxFrames) + " frames in one batch";
    return false;
  }
  if (static_cast<int>(rows.s_f.size()) > kMaxStars) {
    error = "more than " + std::to_string(kMaxStars) + " stars in one batch";
    return false;
  }
  BatchBuild b;
  const Status st = b.batch.reset(static_cast<int>(rows.s_f.size()), static_cast<int>(rows.g_s.size()));
  if (st != Status::kOk) {
    error = to_string(st);
    return false;
  }
  for (std::size_t k = 0; k < rows.g_s.size(); ++k) b.batch.set_gravity(static_cast<int>(k), rows.g_s[k]);
  for (std::size_t i = 0; i < rows.s_f.size(); ++i) {
    b.batch.set_star(static_cast<int>(i), rows.s_f[i], rows.s_s[i], rows.frame[i]);
  }
  b.mean_t_offset_s = rows.mean_t_offset_s;
  b.c_fs_first = rows.c_fs_first;
  b.g_a_first = rows.g_a_first;
  b.counters = rows.counters;
  out = b;
  return true;
}

struct SolvedFix {
  Vec3 g_f = Vec3::Zero();
  FixCovariance cov;
  double rms_rad = 0.0;
  GeoAngles astro;  // astronomic latitude/longitude of the solution
};

bool solve_small(const StarBatch& batch, const Config& config, const PipelineOptions& options,
                 SolvedFix& out, std::string& error) {
  GravitySolution sol;
  const Status st = options.unit_norm ? solve_gravity_unit_norm(batch, SolveOptions{}, sol)
                                      : solve_gravity(batch, SolveOptions{}, sol);
  if (st != Status::kOk) {
    error = std::string("solve: ") + to_string(st);
    return false;
  }
  if (fix_covariance(batch, sol, config.noise, kWgs84, out.cov) != Status::kOk) {
    error = "covariance: invalid noise figures";
    return false;
  }
  out.g_f = sol.g_f;
  out.rms_rad = rms_residual_rad(batch, sol.g_f);
  out.astro = lat_lon_from_gravity_f(sol.g_f);
  return true;
}

// Pools beyond the firmware's fixed capacity (--per-orientation over many frames): the same
// sums as the core's eq. 25 and covariance, accumulated over any number of rows.
bool solve_large(const StarRows& rows, const Config& config, SolvedFix& out, std::string& error) {
  if (rows.s_f.size() < 3) {
    error = std::string("solve: ") + to_string(Status::kTooFewStars);
    return false;
  }
  Mat3 h = Mat3::Zero();
  Vec3 b = Vec3::Zero();
  for (std::size_t i = 0; i < rows.s_f.size(); ++i) {
    const double gamma = rows.s_s[i].dot(rows.g_s[static_cast<std::size_t>(rows.frame[i])]);
    h += rows.s_f[i] * rows.s_f[i].transpose();
    b += gamma * rows.s_f[i];
  }
  Mat3 h_inv;
  double condition = 0.0;
  const Status st = checked_inverse_3x3(h, SolveOptions{}.max_condition, h_inv, condition);
  if (st != Status::kOk) {
    error = std::string("solve: ") + to_string(st);
    return false;
  }
  const Vec3 g = (h_inv * b).normalized();
  const double var_s = config.noise.sigma_star_rad * config.noise.sigma_star_rad;
  const double var_g = config.noise.sigma_incl_rad * config.noise.sigma_incl_rad;
  Mat3 middle = Mat3::Zero();
  std::vector<Mat3> g_k(rows.g_s.size(), Mat3::Zero());
  double sum_sq = 0.0;
  for (std::size_t i = 0; i < rows.s_f.size(); ++i) {
    const Vec3& g_s = rows.g_s[static_cast<std::size_t>(rows.frame[i])];
    const double sg = rows.s_s[i].dot(g_s);
    middle += var_s * (1.0 - sg * sg) * (rows.s_f[i] * rows.s_f[i].transpose());
    g_k[static_cast<std::size_t>(rows.frame[i])] += rows.s_f[i] * rows.s_s[i].transpose();
    const double sfg = rows.s_f[i].dot(g);
    const double d = -(sg - sfg) / std::sqrt(std::fmax(1e-12, 1.0 - sfg * sfg));
    sum_sq += d * d;
  }
  for (std::size_t k = 0; k < rows.g_s.size(); ++k) {
    const Mat3 r_g = var_g * (Mat3::Identity() - rows.g_s[k] * rows.g_s[k].transpose());
    middle += g_k[k] * r_g * g_k[k].transpose();
  }
  out.cov = project_covariance(h_inv * middle * h_inv, g, kWgs84);
  out.g_f = g;
  out.rms_rad = std::sqrt(sum_sq / static_cast<double>(rows.s_f.size()));
  out.astro = lat_lon_from_gravity_f(g);
  return true;
}

bool solve_rows(const StarRows& rows, const Config& config, const PipelineOptions& options,
                SolvedFix& out, std::string& error) {
  if (!fits_star_batch(rows, options)) return solve_large(rows, config, out, error);
  BatchBuild b;
  return batch_from_rows(rows, b, error) && solve_small(b.batch, config, options, out, error);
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
  StarRows rows;
  return build_rows(frames, config, options, approx_lat_rad, approx_lon_rad, diurnal, rows, error) &&
         batch_from_rows(rows, out, error);
}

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
  StarRows rows;
  SolvedFix fix;
  // Pass 1: geocentric observer (no diurnal aberration: <= 0.32", ~10 m).
  const bool ok1 = build_rows(frames, config, options, 0.0, 0.0, false, rows, error) &&
                   solve_rows(rows, config, options, fix, error);
  // Pass 2: the diurnal aberration for the position just solved.
  const bool ok2 = ok1 && (!options.diurnal_iteration ||
                           (build_rows(frames, config, options, fix.astro.lat_rad, fix.astro.lon_rad,
                                       true, rows, error) &&
                            solve_rows(rows, config, options, fix, error)));
  if (counters) *counters = rows.counters;
  if (!ok2) {
    rec.error = error;
    return rec;
  }

  // Astronomic -> geodetic (phi = Phi - xi, lambda = Lambda - eta / cos phi), then the
  // calibration's latitude bias.
  double lat = fix.astro.lat_rad - config.xi_arcsec * kRadPerArcsec + config.dphi_rad;
  double lon = wrap_pi(fix.astro.lon_rad - config.eta_arcsec * kRadPerArcsec / std::cos(lat));
  fold_over_pole(lat, lon);  // within |xi| + |dphi| of a pole
  rec.valid = true;
  rec.lat_deg = lat * kDegPerRad;
  rec.lon_deg = lon * kDegPerRad;
  rec.sigma_geo_m = fix.cov.sigma_geo_m;
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 2; ++c) rec.cov_north_east_m2[r][c] = fix.cov.cov_north_east_m2(r, c);
  rec.n_stars = static_cast<int>(rows.s_f.size());
  rec.rms_residual_arcsec = fix.rms_rad * kArcsecPerRad;
  if (frames.size() > 1) {
    astro::UtcTime mean;
    const astro::LeapSecondTable& leaps =
        options.leap_seconds ? *options.leap_seconds : astro::LeapSecondTable::builtin();
    if (astro::utc_plus_seconds(frames[0]->utc, rows.mean_t_offset_s, mean, leaps) == Status::kOk) {
      rec.t = format_iso8601_utc(mean);
    }
  }
  if (rows.c_fs_first) {
    // C_FN = C_FS C_SA C_AL C_LN (eq. 1), with C_AL from the measured tilt (eq. 9-11).
    const Mat3 c_al = c_al_from_tilt(tilt_from_gravity_a(rows.g_a_first));
    const Mat3 c_fn = *rows.c_fs_first * config.c_sa * c_al * c_ln_nominal();
    double heading = angles_from_c_fn(c_fn).heading_rad * kDegPerRad;
    if (heading < 0.0) heading += 360.0;
    rec.heading_deg = heading;
  }
  return rec;
}

}  // namespace dss::host
