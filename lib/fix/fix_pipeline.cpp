#include "fix/fix_pipeline.hpp"

#include <cmath>

#include "core/checked_inverse.hpp"
#include "core/frames.hpp"
#include "core/geodesy.hpp"

namespace dss::fix {

namespace {

// The observer position is moved (and the frame's places recomputed) beyond this: 6 km, where
// the diurnal aberration changes by < 0.001".
constexpr double kRecentreRad = 1e-3;
// Measured vectors (or catalog places) closer than this are the same vector: 0.2 mas, far below
// any two real stars' separation on a detector.
constexpr double kSameVector = 1e-9;
constexpr double kStopMarginRad = 0.01 * kRadPerDeg;

const astro::LeapSecondTable& leaps(const PipelineConfig& c) {
  return c.leap_seconds ? *c.leap_seconds : astro::LeapSecondTable::builtin();
}



}  // namespace

void FixPipeline::Slot::merge(const Slot& o) {
  t_offset_sum_s += o.t_offset_sum_s;
  n_frames += o.n_frames;
  ne += o.ne;
  cov_middle += o.cov_middle;
  g_sum += o.g_sum;
  reading_sum += o.reading_sum;
  weighted += o.weighted;
  reduced += o.reduced;
  q_scaled += o.q_scaled;  // a sum bounds the larger of the two (both positive semi-definite)
  pl_available = pl_available && o.pl_available;
  n_excluded += o.n_excluded;
}

Status FixPipeline::configure(const PipelineConfig& config) {
  if (!noise_valid(config.noise)) return Status::kInvalidInput;
  if (config.calibration_cov.present && calibration_cov_valid(config.calibration_cov.p) != Status::kOk)
    return Status::kInvalidInput;
  if (!astro::body_id_valid(static_cast<std::uint8_t>(config.body))) return Status::kInvalidInput;
  astro::Atmosphere atmosphere = config.atmosphere;
  if (!astro::atmosphere_on_body(astro::body(config.body), atmosphere)) return Status::kInvalidInput;
  config_ = config;
  config_.atmosphere = atmosphere;
  var_star_ = config.noise.sigma_star_rad * config.noise.sigma_star_rad;
  var_weight_ = var_star_ > 0.0 ? var_star_ : 1.0;  // the sums' weights need a scale
  refraction_ = astro::Refraction(config_.atmosphere);
  thresholds_.configure(config.integrity.p_false_alarm);
  missed_ = MissedDetection{};
  astro_valid_ = false;
  have_first_ = false;
  same_readings_ = 0;
  reset_pool();
  return Status::kOk;
}

void FixPipeline::reset_pool() {
  head_ = n_slots_ = attempted_ = accumulated_ = pool_excluded_ = refused_stars_ = 0;
  worst_refusal_ = Integrity::kOk;
}

void FixPipeline::drop_oldest() {
  if (n_slots_ == 0) return;
  const Slot& s = slots_[static_cast<std::size_t>(head_)];
  accumulated_ -= s.n_frames;
  attempted_ -= s.n_frames;
  pool_excluded_ -= s.n_excluded;
  head_ = (head_ + 1) % kMaxFrames;
  --n_slots_;
  refused_stars_ = 0;
  if (n_slots_ == 0) attempted_ = 0;
}

bool FixPipeline::prepare_astronomy(const astro::UtcTime& t_eval) {
  const astro::LeapSecondTable& table = leaps(config_);
  std::int32_t tai_utc = 0;
  if (table.tai_minus_utc_s(t_eval.t_utc_us / 1000000 - (t_eval.t_utc_us % 1000000 < 0), tai_utc) != Status::kOk)
    return false;
  if (!have_first_) {
    have_first_ = true;
    first_tai_minus_utc_s_ = tai_utc;
  }
  if (tai_utc != first_tai_minus_utc_s_) ++counters_.leap_crossings;
  if (astro_valid_) {
    double since_full_s = 0.0, step_s = 0.0;
    if (astro::utc_elapsed_s(astro_full_t_, t_eval, since_full_s, table) == Status::kOk &&
        std::fabs(since_full_s) <= config_.fast_path_max_s &&
        astro::utc_elapsed_s(astro_now_t_, t_eval, step_s, table) == Status::kOk) {
      apparent_.advance(step_s);
      astro_now_t_ = t_eval;
      ++counters_.astro_fast;
      return true;
    }
  }
  // dut1 is UT1 - UTC at the first frame: UT1 stays continuous across a leap second.
  astro::EarthOrientationParams eop = config_.eop;
  eop.dut1_s += static_cast<double>(tai_utc - first_tai_minus_utc_s_);
  astro::ApparentPlaceOptions options;
  options.nutation = config_.nutation;
  options.diurnal_aberration = config_.diurnal_aberration;
  options.leap_seconds = config_.leap_seconds;
  options.body = config_.body;
  if (apparent_.prepare(t_eval, eop, observer_lat_rad_, observer_lon_rad_, config_.h_m, options) !=
      Status::kOk) {
    astro_valid_ = false;
    return false;
  }
  ++counters_.astro_full;
  astro_valid_ = true;
  astro_full_t_ = astro_now_t_ = t_eval;
  return true;
}

FrameOutcome FixPipeline::begin_frame(const astro::UtcTime& stamped, const InclinometerReading& r) {
  FrameOutcome out = start_frame(stamped, r);
  pending_ = out;
  return out;
}

FrameOutcome FixPipeline::start_frame(const astro::UtcTime& stamped, const InclinometerReading& r) {
  FrameOutcome out;
  rows_.n = 0;
  frame_t_ = stamped;
  const bool same = r.x_rad == last_reading_.x_rad && r.y_rad == last_reading_.y_rad &&
                    r.temp_c == last_reading_.temp_c;
  same_readings_ = same ? same_readings_ + 1 : 0;
  last_reading_ = r;
  const InclinometerChecks& ic = config_.incl_checks;
  if (std::fabs(r.x_rad) >= ic.stop_rad - kStopMarginRad || std::fabs(r.y_rad) >= ic.stop_rad - kStopMarginRad)
    out.integrity = Integrity::kInclinometerStop;
  else if (!(r.temp_c >= ic.temp_min_c && r.temp_c <= ic.temp_max_c))
    out.integrity = Integrity::kInclinometerTemperature;
  else if (ic.frozen_frames > 0 && same_readings_ >= ic.frozen_frames)
    out.integrity = Integrity::kInclinometerFrozen;
  if (out.integrity != Integrity::kOk) {
    out.status = Status::kInvalidInput;
    return out;
  }
  if (gravity_a_from_reading(r, config_.incl, g_a_) != Status::kOk) {
    out.integrity = Integrity::kNotSolved;
    out.status = Status::kInvalidInput;
    return out;
  }
  rows_.g_s = config_.c_sa * g_a_;
  reading_ = r;
  astro::UtcTime t_eval;
  // Everything time dependent at stamped + dt (docs/conventions.md).
  if (astro::utc_plus_seconds(stamped, config_.dt_s, t_eval, leaps(config_)) != Status::kOk ||
      !prepare_astronomy(t_eval)) {
    out.integrity = Integrity::kNotSolved;
    out.status = Status::kInvalidInput;
  }
  return out;
}

Vec3 FixPipeline::airless_s(const Vec3& v_s) const {
  const Vec3 v = v_s.normalized();
  return refraction_.active() ? refraction_.remove(v, -rows_.g_s) : v;
}

bool FixPipeline::add_star(const Vec3& v_s, const astro::StarPlace& place, std::uint32_t id) {
  if (pending_.integrity != Integrity::kOk) return false;
  if (rows_.n >= kMaxRowsPerFrame) {
    ++counters_.stars_dropped;
    return false;
  }
  const auto i = static_cast<std::size_t>(rows_.n++);
  places_[i] = place;
  ids_[i] = id;
  v_s_[i] = v_s;
  rows_.s_f[i] = apparent_.star_f(place);
  rows_.s_s[i] = airless_s(v_s);
  return true;
}

bool FixPipeline::refuse_duplicates(FrameOutcome& out) const {
  for (int i = 0; i < rows_.n; ++i) {
    for (int j = i + 1; j < rows_.n; ++j) {
      const auto ii = static_cast<std::size_t>(i), jj = static_cast<std::size_t>(j);
      if ((rows_.s_s[ii] - rows_.s_s[jj]).squaredNorm() < kSameVector * kSameVector) {
        out.integrity = Integrity::kStuckVectors;
        return true;
      }
      if ((rows_.s_f[ii] - rows_.s_f[jj]).squaredNorm() < kSameVector * kSameVector) {
        out.integrity = Integrity::kDuplicateStar;
        return true;
      }
    }
  }
  return false;
}

// The diurnal aberration needs the observer: solve the frame alone, and when that lands more
// than kRecentreRad from the observer in use, move it there and recompute the frame's places.
void FixPipeline::recentre_observer() {
  NormalEquations ne;
  for (int i = 0; i < rows_.n; ++i) ne.add(rows_.s_f[static_cast<std::size_t>(i)], rows_.gamma(i));
  GravitySolution sol;
  SolveOptions options;
  options.max_condition = config_.max_condition;
  if (solve_gravity(ne, options, sol) != Status::kOk) return;
  // The chord between the two verticals is their angle to 1e-7 relative here.
  if (has_observer_ && (sol.g_f - observer_g_f_).squaredNorm() <= kRecentreRad * kRecentreRad) return;
  const GeoAngles ll = lat_lon_from_gravity_f(sol.g_f);
  if (apparent_.set_observer(ll.lat_rad, ll.lon_rad, config_.h_m) != Status::kOk) return;
  observer_lat_rad_ = ll.lat_rad;
  observer_lon_rad_ = ll.lon_rad;
  observer_g_f_ = sol.g_f;
  has_observer_ = true;
  for (int i = 0; i < rows_.n; ++i)
    rows_.s_f[static_cast<std::size_t>(i)] = apparent_.star_f(places_[static_cast<std::size_t>(i)]);
}

FrameOutcome FixPipeline::end_frame(int pool_frames) {
  FrameOutcome out;
  if (attempted_ == 0) pool_t0_ = frame_t_;
  ++attempted_;
  auto refuse = [&](Integrity why, Status st) {
    out.integrity = why;
    out.status = st;
    ++counters_.frames_refused;
    ++counters_.by_integrity[static_cast<std::size_t>(why)];
    if (worst_refusal_ == Integrity::kOk || worst_refusal_ == Integrity::kNotSolved) worst_refusal_ = why;
    refused_stars_ += rows_.n;
    return out;
  };
  if (pending_.integrity != Integrity::kOk) return refuse(pending_.integrity, pending_.status);
  if (rows_.n < 3) return refuse(Integrity::kNotSolved, Status::kTooFewStars);
  if (refuse_duplicates(out)) return refuse(out.integrity, Status::kInvalidInput);
  recentre_observer();
  ExclusionResult ex;
  ex.use = all_rows(rows_.n);
  ex.state = Integrity::kUnavailable;
  if (var_star_ > 0.0)
    ex = test_and_exclude(rows_, var_star_, config_.unit_norm, config_.integrity,
                          config_.max_condition, thresholds_);
  if (!integrity_allows_fix(ex.state)) return refuse(ex.state, Status::kOk);
  out.integrity = ex.state;
  out.n_excluded = ex.n_excluded;
  out.n_used = popcount(ex.use);
  out.used = ex.use;
  counters_.stars_excluded += static_cast<std::uint32_t>(ex.n_excluded);
  ++counters_.by_integrity[static_cast<std::size_t>(ex.state)];

  Slot slot;
  fill_slot(slot, ex.use, out, pool_frames);
  double offset_s = 0.0;
  astro::utc_elapsed_s(pool_t0_, frame_t_, offset_s, leaps(config_));
  slot.t = frame_t_;
  slot.t_offset_sum_s = offset_s;
  if (n_slots_ < kMaxFrames) {
    slots_[static_cast<std::size_t>((head_ + n_slots_) % kMaxFrames)] = slot;
    ++n_slots_;
  } else {  // host pools beyond kMaxFrames frames: merge into the slots in turn
    slots_[static_cast<std::size_t>((head_ + accumulated_) % kMaxFrames)].merge(slot);
  }
  ++accumulated_;
  pool_excluded_ += ex.n_excluded;
  out.accepted = true;
  return out;
}

void FixPipeline::fill_slot(Slot& slot, RowMask use, const FrameOutcome& outcome, int pool_frames) {
  FrameCovarianceSums cov;
  cov.g_s = rows_.g_s;
  for (int i = 0; i < rows_.n; ++i)
    if (use >> i & 1u) slot.ne.add(rows_.s_f[static_cast<std::size_t>(i)], rows_.gamma(i));
  Mat3 h_inv;
  double condition = 0.0;
  const bool solvable = checked_inverse_3x3(slot.ne.h, 1e14, h_inv, condition) == Status::kOk;
  slot.weighted.ref = solvable ? Vec3(h_inv * slot.ne.b) : Vec3::Zero();
  // Woodbury pieces in F_S, with the residuals about the reference: C = sum w s_S s_S^T,
  // u = sum w r s_S, and sum w s_S s_F^T.
  Mat3 c_ss = Mat3::Zero(), cross = Mat3::Zero();
  Vec3 u = Vec3::Zero();
  for (int i = 0; i < rows_.n; ++i) {
    if (!(use >> i & 1u)) continue;
    const auto ii = static_cast<std::size_t>(i);
    const double gamma = rows_.gamma(i);
    const Vec3& s_f = rows_.s_f[ii];
    const Vec3& s_s = rows_.s_s[ii];
    cov.add(s_f, s_s, gamma);
    const double w = star_weight(gamma, var_weight_);
    slot.weighted.add(s_f, gamma, w);
    const double r = gamma - s_f.dot(slot.weighted.ref);
    c_ss.noalias() += w * (s_s * s_s.transpose());
    u += (w * r) * s_s;
    cross.noalias() += w * (s_s * s_f.transpose());
  }
  slot.n_frames = 1;
  slot.n_excluded = outcome.n_excluded;
  slot.cov_middle = cov.middle(config_.noise);
  slot.g_sum = cov.g_k;
  slot.reading_sum = Vec3(reading_.x_rad, reading_.y_rad, reading_.temp_c);
  // Less the frame's inclinometer block R = D + S_S Q S_S^T (Woodbury, Q singular allowed):
  // R^-1 = D^-1 - D^-1 S_S M S_S^T D^-1 with M = Q (I + C Q)^-1, C = S_S^T D^-1 S_S.
  const double var_g = config_.noise.sigma_incl_rad * config_.noise.sigma_incl_rad;
  const Mat3 q = var_g * (Mat3::Identity() - rows_.g_s * rows_.g_s.transpose());
  const Mat3 m = q * (Mat3::Identity() + c_ss * q).inverse();
  slot.reduced = slot.weighted;
  slot.reduced.h -= cross.transpose() * m * cross;
  slot.reduced.b -= cross.transpose() * (m * u);
  slot.reduced.c -= u.dot(m * u);
  // The fault part of the protection level, in the frame's own geometry.
  slot.pl_available = outcome.integrity != Integrity::kUnavailable;
  if (!slot.pl_available || !solvable || condition > config_.max_condition) {
    slot.pl_available = false;
    return;
  }
  const Vec3 g = (h_inv * slot.ne.b).normalized();
  const GeoAngles ll = lat_lon_from_gravity_f(g);
  const Mat3 c_ft = c_ft_from_lat_lon(ll.lat_rad, ll.lon_rad);
  const Vec3 north_m = meridian_radius_m(surface(), ll.lat_rad) * c_ft.col(0);
  const Vec3 east_m = prime_vertical_radius_m(surface(), ll.lat_rad) * c_ft.col(1);
  const int dof = popcount(use) - solve_parameters(config_.unit_norm);
  const FaultBound fb = fault_bound(rows_, use, var_star_, h_inv, north_m, east_m,
                                    config_.integrity, pool_frames, thresholds_.threshold(dof),
                                    missed_);
  slot.pl_fault_m = fb.pl_fault_m;
  slot.q_scaled = fb.q_scaled;
}

FixPipeline::Slot FixPipeline::pool_total(int skip) const {
  Slot total;
  total.n_frames = 0;
  for (int k = 0; k < n_slots_; ++k) {
    if (k == skip) continue;
    total.merge(slots_[static_cast<std::size_t>((head_ + k) % kMaxFrames)]);
  }
  return total;
}

// The test across the pool's frames (each frame's inclinometer error no longer absorbed). On a
// failure, the one frame (slot) whose removal passes with the smallest statistic is dropped.
bool FixPipeline::test_pool(Fix& fix, int& skip) {
  skip = -1;
  if (n_slots_ < 2 || var_star_ <= 0.0) return true;
  auto statistic = [&](int without, double& t, bool& passes) {
    const Slot s = pool_total(without);
    const int dof = s.reduced.n - solve_parameters(config_.unit_norm);
    if (dof < 1 || !minimise(s.reduced, config_.unit_norm, t)) return false;
    passes = t <= thresholds_.threshold(dof);
    return true;
  };
  double t = 0.0;
  bool passes = false;
  if (!statistic(-1, t, passes) || passes) return true;
  double best = 0.0;
  for (int k = 0; k < n_slots_; ++k) {
    double tk = 0.0;
    bool pk = false;
    if (statistic(k, tk, pk) && pk && (skip < 0 || tk < best)) {
      skip = k;
      best = tk;
    }
  }
  if (skip < 0) {
    fix.integrity = Integrity::kTestFailed;
    return false;
  }
  return true;
}

// The calibration's error is common to the pool's frames: one J_c P_c J_c^T at the pool's mean
// reading (the frames of a pool share an orientation).
Mat3 FixPipeline::calibration_term(const Slot& total, const GravitySolution& solution) const {
  if (!config_.calibration_cov.present || total.n_frames < 1) return Mat3::Zero();
  CalibrationGeometry geo;
  const Vec3 mean = total.reading_sum / total.n_frames;
  geo.mean_reading = InclinometerReading{mean.x(), mean.y(), mean.z()};
  geo.g_sum = total.g_sum;
  geo.c_sa = config_.c_sa;
  geo.rotation_rate_rad_per_s = astro::body(config_.body).rotation_rate_rad_per_s;
  return calibration_gravity_covariance(geo, config_.incl, solution, config_.calibration_cov);
}

void FixPipeline::to_geodetic(Fix& fix) const {
  const GeoAngles astronomic = lat_lon_from_gravity_f(fix.g_f);
  const double lat = astronomic.lat_rad - config_.xi_rad;
  double lon = wrap_pi(astronomic.lon_rad - config_.eta_rad / std::cos(lat));
  double lat_out = lat + config_.dphi_rad;  // eq. 55, after the deflection
  fold_over_pole(lat_out, lon);             // within |xi| + |dphi| of a pole
  fix.lat_planetographic_rad = lat_out;
  const astro::Body& b = astro::body(config_.body);
  fix.lat_rad = b.planetocentric_latitude
                    ? astro::planetocentric_from_planetographic_rad(b.surface, lat_out, config_.h_m)
                    : lat_out;
  fix.lon_rad = lon;
}

Fix FixPipeline::solve_pool() {
  Fix fix;
  fix.t = pool_t0_;
  fix.n_frames = accumulated_;
  fix.n_excluded = pool_excluded_ + refused_stars_;
  if (n_slots_ == 0) {
    fix.n_frames = attempted_;
    fix.n_excluded = 0;  // nothing solved: the integrity state says why
    fix.integrity = worst_refusal_ == Integrity::kOk ? Integrity::kNotSolved : worst_refusal_;
    fix.solve_status = Status::kTooFewStars;
    return fix;
  }
  int skip = -1;
  if (!test_pool(fix, skip)) {
    fix.solve_status = Status::kOk;
    return fix;
  }
  const Slot total = pool_total(skip);
  if (skip >= 0) {
    const Slot& dropped = slots_[static_cast<std::size_t>((head_ + skip) % kMaxFrames)];
    fix.n_excluded = total.n_excluded + refused_stars_ + dropped.ne.n_stars + dropped.n_excluded;
    fix.n_frames = total.n_frames;
  }
  fix.n_stars = total.ne.n_stars;
  SolveOptions options;
  options.max_condition = config_.max_condition;
  GravitySolution sol;
  fix.solve_status = config_.unit_norm ? solve_gravity_unit_norm(total.ne, options, sol)
                                       : solve_gravity(total.ne, options, sol);
  if (fix.solve_status != Status::kOk) {
    fix.integrity = Integrity::kNotSolved;
    return fix;
  }
  fix.g_f = sol.g_f;
  fix.condition = sol.condition;
  const Mat3 p_g = gravity_covariance(total.cov_middle, sol, config_.noise) + calibration_term(total, sol);
  fix.cov = project_covariance(p_g, sol.g_f, surface());
  fix.rms_residual_rad =
      std::sqrt(std::fmax(0.0, var_weight_ * total.weighted.cost(sol.g_f)) / fix.n_stars);
  // The weights of the sums are 1 / (sigma_s^2 (1 - gamma^2)): sigma_s^2 w e^2 is the squared
  // residual as an angle, e / cos(elevation) (docs/conventions.md).
  const bool excluded = fix.n_excluded > 0 || attempted_ > accumulated_;
  fix.integrity = excluded ? Integrity::kExcluded : Integrity::kOk;
  fix.pl_available = total.pl_available;
  if (fix.pl_available) {
    const GeoAngles ll = lat_lon_from_gravity_f(sol.g_f);
    double pl_fault = 0.0;
    if (total.n_frames == 1) {
      pl_fault = total.pl_fault_m;
    } else {
      const Mat3 c_ft = c_ft_from_lat_lon(ll.lat_rad, ll.lon_rad);
      Eigen::Matrix<double, 3, 2> e;
      e.col(0) = meridian_radius_m(surface(), ll.lat_rad) * c_ft.col(0);
      e.col(1) = prime_vertical_radius_m(surface(), ll.lat_rad) * c_ft.col(1);
      const Eigen::Matrix<double, 3, 2> x = sol.normal_inverse * e;
      for (int k = 0; k < n_slots_; ++k) {
        if (k == skip) continue;
        const Slot& s = slots_[static_cast<std::size_t>((head_ + k) % kMaxFrames)];
        pl_fault = std::fmax(pl_fault, std::sqrt(std::fmax(0.0, (x.transpose() * s.q_scaled * x).trace())));
      }
    }
    fix.protection_level_m =
        std::fmax(fault_free_bound_m(fix.cov.cov_north_east_m2, config_.integrity.integrity_risk), pl_fault);
  } else {
    fix.integrity = Integrity::kUnavailable;
  }
  // Mean time of the frames.
  astro::UtcTime mean;
  if (astro::utc_plus_seconds(pool_t0_, total.t_offset_sum_s / total.n_frames, mean, leaps(config_)) ==
      Status::kOk)
    fix.t = mean;
  to_geodetic(fix);
  fix.valid = true;
  return fix;
}

}  // namespace dss::fix
