#include "firmware/fix_engine.hpp"

#include <cmath>

#include "catalog/catalog.hpp"
#include "core/frames.hpp"
#include "core/geodesy.hpp"

namespace dss::firmware {

namespace {

constexpr double kRadPerMas = kRadPerArcsec * 1e-3;

Vec3 to_vec(const std::array<double, 3>& a) { return Vec3(a[0], a[1], a[2]); }

}  // namespace

void FixEngine::configure(const protocol::Settings& s) {
  settings_ = s;
  const auto& c = s.calibration;
  incl_cal_.r_x_rad = Vec3(c.r_x_rad[0], c.r_x_rad[1], c.r_x_rad[2]);
  incl_cal_.r_y_rad = Vec3(c.r_y_rad[0], c.r_y_rad[1], c.r_y_rad[2]);
  for (int i = 0; i < 2; ++i) {
    incl_cal_.scale[i] = c.scale[i];
    incl_cal_.k_scale_per_c[i] = c.k_scale_per_c[i];
    incl_cal_.k_zero_rad_per_c[i] = c.k_zero_rad_per_c[i];
  }
  incl_cal_.t_cal_c = c.t_cal_c;
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) c_sa_(r, k) = s.mount.c_sa[3 * r + k];
  noise_.sigma_star_rad = s.noise.sigma_star_arcsec * kRadPerArcsec;
  noise_.sigma_incl_rad = s.noise.sigma_incl_arcsec * kRadPerArcsec;
  eop_.dut1_s = s.eop.dut1_s;
  eop_.xp_rad = s.eop.xp_arcsec * kRadPerArcsec;
  eop_.yp_rad = s.eop.yp_arcsec * kRadPerArcsec;
  eop_.dx_rad = s.eop.dx_mas * kRadPerMas;
  eop_.dy_rad = s.eop.dy_mas * kRadPerMas;
  atmosphere_.pressure_hpa = s.atmosphere.pressure_hpa;
  atmosphere_.temp_c = s.atmosphere.temp_c;
  atmosphere_.rh = s.atmosphere.rh;
  atmosphere_.wavelength_um = s.atmosphere.wavelength_um;
  atmosphere_.model = s.atmosphere.refraction_model ? astro::RefractionModel::kBennett
                                                    : astro::RefractionModel::kRefco;
  pool_size_ = s.batch.frames_per_fix < 1 ? 1 : s.batch.frames_per_fix;
  if (pool_size_ > kMaxFrames) pool_size_ = kMaxFrames;
  per_frame_ = kMaxStars / pool_size_;
  sliding_ = s.batch.pooling == static_cast<std::uint8_t>(protocol::Pooling::kSliding);
  astro_valid_ = false;  // EOP may have changed
  reset_pool();
}

bool FixEngine::prepare_astronomy(std::int64_t t_eval_us) {
  if (astro_valid_) {
    const double since_full_s = static_cast<double>(t_eval_us - astro_full_t_us_) * 1e-6;
    if (std::fabs(since_full_s) <= kFastPathMaxS) {
      apparent_.advance(static_cast<double>(t_eval_us - astro_now_t_us_) * 1e-6);
      astro_now_t_us_ = t_eval_us;
      ++counters_.astro_fast;
      return true;
    }
  }
  if (apparent_.prepare(t_eval_us, eop_, approx_lat_rad_, approx_lon_rad_, 0.0) != Status::kOk) {
    astro_valid_ = false;
    return false;
  }
  ++counters_.astro_full;
  astro_valid_ = true;
  astro_full_t_us_ = astro_now_t_us_ = t_eval_us;
  return true;
}

// Catalog place -> s_F, apparent measured vector -> airless s~_S, into the rows of `slot`.
int FixEngine::fill_frame(const st16rt::TrackerResult& tracker, int slot, const Vec3& g_s) {
  const astro::Refraction refraction(atmosphere_);
  const Vec3 up_s = -g_s;
  int n = 0;
  const int base = slot * per_frame_;
  for (std::size_t i = 0; i < tracker.n_stars && n < per_frame_; ++i) {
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
    const Vec3 v_s = to_vec(tracker.stars[i].v_s).normalized();
    star_f_[static_cast<std::size_t>(base + n)] = apparent_.star_f(place);
    star_s_[static_cast<std::size_t>(base + n)] =
        refraction.active() ? refraction.remove(v_s, up_s) : v_s;
    ++n;
  }
  return n;
}

int FixEngine::build_batch(const std::array<bool, kMaxStars>& use) {
  int n = 0;
  for (int k = 0; k < pool_count_; ++k) {
    const int slot = (pool_head_ + k) % pool_size_;
    for (int i = 0; i < frames_[static_cast<std::size_t>(slot)].n_stars; ++i)
      if (use[static_cast<std::size_t>(slot * per_frame_ + i)]) ++n;
  }
  if (batch_.reset(n, pool_count_) != Status::kOk) return -1;
  int row = 0;
  for (int k = 0; k < pool_count_; ++k) {
    const int slot = (pool_head_ + k) % pool_size_;
    const PooledFrame& f = frames_[static_cast<std::size_t>(slot)];
    batch_.set_gravity(k, f.g_s);
    for (int i = 0; i < f.n_stars; ++i) {
      const auto r = static_cast<std::size_t>(slot * per_frame_ + i);
      if (use[r]) batch_.set_star(row++, star_f_[r], star_s_[r], k);
    }
  }
  return n;
}

bool FixEngine::solve_pool(protocol::FixMessage& out, std::uint16_t flags) {
  using namespace protocol;
  std::array<bool, kMaxStars> use{};
  use.fill(true);
  GravitySolution sol;
  const bool unit_norm = settings_.batch.solver == static_cast<std::uint8_t>(SolverKind::kUnitNorm);
  const SolveOptions options{};
  const double var_s = noise_.sigma_star_rad * noise_.sigma_star_rad;
  const double var_g = noise_.sigma_incl_rad * noise_.sigma_incl_rad;
  const double k2 = settings_.limits.outlier_k_sigma * settings_.limits.outlier_k_sigma;
  Status st = Status::kOk;
  int rejected = 0;
  for (;;) {
    const int n = build_batch(use);
    if (n < 0) {
      st = Status::kTooManyStars;
      break;
    }
    st = unit_norm ? solve_gravity_unit_norm(batch_, options, sol)
                   : solve_gravity(batch_, options, sol);
    if (st != Status::kOk || rejected >= kMaxRejections || n <= kMinStarsAfterRejection - 1) break;
    // The worst residual against its predicted noise, e_i^2 / ((s_s^2 + s_g^2)(1 - gamma_i^2)).
    int worst_row = -1;
    double worst = k2;
    for (int i = 0; i < n; ++i) {
      const double gamma = batch_.gamma(i);
      const double e = elevation_residual(batch_, i, sol.g_f);
      const double var = (var_s + var_g) * std::fmax(1.0 - gamma * gamma, 1e-6);
      const double ratio = e * e / var;
      if (ratio > worst) {
        worst = ratio;
        worst_row = i;
      }
    }
    if (worst_row < 0) break;
    // Map the batch row back to its pool row.
    int row = 0;
    for (int k = 0; k < pool_count_ && worst_row >= 0; ++k) {
      const int slot = (pool_head_ + k) % pool_size_;
      for (int i = 0; i < frames_[static_cast<std::size_t>(slot)].n_stars; ++i) {
        const auto r = static_cast<std::size_t>(slot * per_frame_ + i);
        if (!use[r]) continue;
        if (row++ == worst_row) {
          use[r] = false;
          worst_row = -1;
          break;
        }
      }
    }
    ++rejected;
    ++counters_.outliers_rejected;
  }

  FixMessage m;
  std::int64_t t_sum = 0;
  for (int k = 0; k < pool_count_; ++k)
    t_sum += frames_[static_cast<std::size_t>((pool_head_ + k) % pool_size_)].t_utc_us -
             frames_[static_cast<std::size_t>(pool_head_)].t_utc_us;
  m.t_utc_us = frames_[static_cast<std::size_t>(pool_head_)].t_utc_us + t_sum / pool_count_;
  m.n_frames = static_cast<std::uint8_t>(pool_count_);
  m.n_stars = static_cast<std::uint8_t>(batch_.n_stars);
  m.flags = flags;
  if (rejected > 0) m.flags |= kFixOutliersRejected;
  counters_.last_solve_status = st;
  FixCovariance cov;
  if (st == Status::kOk) st = fix_covariance(batch_, sol, noise_, kWgs84, cov);
  if (st != Status::kOk) {
    ++counters_.solve_failures;
    counters_.last_solve_status = st;
    if (st == Status::kIllConditioned) m.flags |= kFixIllConditioned;
    out = m;
    return true;
  }
  if (sol.condition > kIllConditionedWarning) m.flags |= kFixIllConditioned;
  // Astronomic -> geodetic (deflection of the vertical), then the latitude bias (eq. 55).
  const GeoAngles astronomic = lat_lon_from_gravity_f(sol.g_f);
  const double lat = astronomic.lat_rad - settings_.deflection.xi_arcsec * kRadPerArcsec;
  const double lon = wrap_pi(astronomic.lon_rad -
                             settings_.deflection.eta_arcsec * kRadPerArcsec / std::cos(lat));
  double lat_out = lat + settings_.calibration.dphi_rad, lon_out = lon;
  fold_over_pole(lat_out, lon_out);  // within |xi| + |dphi| of a pole
  m.lat_rad = lat_out;
  m.lon_rad = lon_out;
  m.cov_nn_m2 = static_cast<float>(cov.cov_north_east_m2(0, 0));
  m.cov_ne_m2 = static_cast<float>(cov.cov_north_east_m2(0, 1));
  m.cov_ee_m2 = static_cast<float>(cov.cov_north_east_m2(1, 1));
  m.sigma_geo_m = static_cast<float>(cov.sigma_geo_m);
  m.rms_residual_arcsec = static_cast<float>(rms_residual_rad(batch_, sol.g_f) * kArcsecPerRad);
  m.flags |= kFixValid;
  out = m;
  return true;
}

bool FixEngine::add_frame(const st16rt::TrackerResult& tracker, const InclinometerSample& incl,
                          const FrameConditions& cond, protocol::FixMessage& out) {
  using namespace protocol;
  ++counters_.frames;
  std::uint16_t flags = 0;
  if (!settings_.calibration_set) flags |= kFixDefaultCalibration;
  if (cond.stale) flags |= kFixStale;
  if (cond.moving) flags |= kFixMoving;
  auto invalid = [&](std::uint8_t n_stars) {
    reset_pool();
    FixMessage m;
    m.t_utc_us = tracker.t_exposure_us;
    m.n_stars = n_stars;
    m.n_frames = 1;
    m.flags = flags;
    out = m;
    return true;
  };

  InclinometerReading reading;
  reading.x_rad = incl.x_rad;
  reading.y_rad = incl.y_rad;
  reading.temp_c = incl.temp_c;
  Vec3 g_a;
  if (gravity_a_from_reading(reading, incl_cal_, g_a) != Status::kOk) return invalid(0);
  const Vec3 g_s = c_sa_ * g_a;

  // Everything time dependent at stamped + dt (DESIGN.md §3).
  const std::int64_t t_eval =
      tracker.t_exposure_us + static_cast<std::int64_t>(std::llround(settings_.calibration.dt_s * 1e6));
  if (!prepare_astronomy(t_eval)) return invalid(0);

  // Motion breaks a pool: a window must be one stationary orientation.
  if (cond.moving) reset_pool();
  if (sliding_ && pool_count_ == pool_size_) {  // drop the oldest
    pool_head_ = (pool_head_ + 1) % pool_size_;
    --pool_count_;
  }
  const int slot = (pool_head_ + pool_count_) % pool_size_;
  const int n = fill_frame(tracker, slot, g_s);
  if (n < 3) return invalid(static_cast<std::uint8_t>(n));
  PooledFrame& f = frames_[static_cast<std::size_t>(slot)];
  f.t_utc_us = tracker.t_exposure_us;
  f.n_stars = n;
  f.g_s = g_s;
  f.stale = cond.stale;
  ++pool_count_;

  // First fix (or a big move): the diurnal aberration needs the observer; solve once, move the
  // observer there, recompute this frame's star places.
  if (!has_position_ && pool_count_ == 1) {
    FixMessage first;
    if (solve_pool(first, flags) && (first.flags & kFixValid)) {
      approx_lat_rad_ = first.lat_rad;
      approx_lon_rad_ = first.lon_rad;
      has_position_ = true;
      if (apparent_.set_observer(approx_lat_rad_, approx_lon_rad_, 0.0) == Status::kOk) {
        f.n_stars = fill_frame(tracker, slot, g_s);
      }
    }
  }

  const bool moving_single = cond.moving;  // while moving: every frame on its own
  if (!moving_single && pool_count_ < pool_size_) return false;
  for (int k = 0; k < pool_count_; ++k)
    if (frames_[static_cast<std::size_t>((pool_head_ + k) % pool_size_)].stale) flags |= kFixStale;
  const bool done = solve_pool(out, flags);
  if (done && (out.flags & kFixValid)) {
    const double moved = great_circle_rad(out.lat_rad, out.lon_rad, approx_lat_rad_, approx_lon_rad_);
    if (moved > kRecentreRad) {
      approx_lat_rad_ = out.lat_rad;
      approx_lon_rad_ = out.lon_rad;
      apparent_.set_observer(approx_lat_rad_, approx_lon_rad_, 0.0);
    }
  }
  if (!sliding_ || moving_single) reset_pool();
  return done;
}

}  // namespace dss::firmware
