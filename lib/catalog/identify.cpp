// Identification by attitude: the nearest catalog star to an approximate inertial direction.
// The id-sorted table is its own spatial index (1° declination bands, sorted by 0.01° RA cells),
// so a search visits only the bands the search cap overlaps and, in each, a binary-searched RA
// window. No heap, no state: reentrant.
#include <cmath>

#include "catalog/catalog.hpp"
#include "catalog/catalog_table.hpp"
#include "catalog/star_decode.hpp"

namespace dss::catalog {
namespace {

constexpr double kMasPerRad = 1000.0 * kArcsecPerRad;

// First index in [lo, hi) whose RA cell is >= cell (the band is sorted by RA cell).
std::uint32_t lower_ra(std::uint32_t lo, std::uint32_t hi, std::uint32_t cell) {
  while (lo < hi) {
    const std::uint32_t mid = lo + (hi - lo) / 2U;
    if (packed::ra_cell(table::kStars[mid]) < cell) {
      lo = mid + 1U;
    } else {
      hi = mid;
    }
  }
  return lo;
}

struct Search {
  Vec3 u;                      // unit query direction
  double cos_radius;           // candidates need u . c >= cos_radius
  double cos_tolerance;
  float mag;                   // NaN: no magnitude check
  float mag_tolerance;
  double years;
  std::int64_t dec_lo_mas;     // Dec + 90° window (integer pre-filter, widened for proper motion)
  std::int64_t dec_hi_mas;
  bool positional_hit = false;  // any star within the tolerance, magnitude aside
  double best_dot = -2.0;
  double second_dot = -2.0;
  std::uint32_t best_index = 0;
  Vec3 best_dir = Vec3::Zero();
  Vec3 second_dir = Vec3::Zero();
};

Vec3 direction_of(std::uint32_t index, double years) {
  const packed::Star& s = table::kStars[index];
  double ra = detail::ra_rad(s);
  double dec = detail::dec_rad(s);
  if (years != 0.0) {
    // Linear proper motion: enough for the search (the astronomy pipeline does it rigorously).
    const double cd = std::cos(dec);
    const detail::Motion01 m = detail::motion_of(index);
    const double pmra = static_cast<double>(m.pmra) * (0.1 * detail::kRadPerMas);
    const double pmdec = static_cast<double>(m.pmdec) * (0.1 * detail::kRadPerMas);
    dec += pmdec * years;
    if (cd > 1e-9) ra += pmra * years / cd;
  }
  const double cd = std::cos(dec);
  return Vec3(cd * std::cos(ra), cd * std::sin(ra), std::sin(dec));
}

void visit(Search& q, std::uint32_t index) {
  const packed::Star& s = table::kStars[index];
  const std::int64_t d = packed::dec_plus90_mas(s);
  if (d < q.dec_lo_mas || d > q.dec_hi_mas) return;
  const Vec3 c = direction_of(index, q.years);
  const double dot = q.u.dot(c);
  if (dot < q.cos_radius) return;
  if (dot >= q.cos_tolerance) q.positional_hit = true;
  if (!std::isnan(q.mag)) {
    const float v = static_cast<float>(packed::vmag_001(s)) / 100.0f;
    if (!(std::fabs(v - q.mag) <= q.mag_tolerance)) return;
  }
  if (dot > q.best_dot) {
    q.second_dot = q.best_dot;
    q.second_dir = q.best_dir;
    q.best_dot = dot;
    q.best_dir = c;
    q.best_index = index;
  } else if (dot > q.second_dot) {
    q.second_dot = dot;
    q.second_dir = c;
  }
}

void visit_range(Search& q, std::uint32_t lo, std::uint32_t hi) {
  for (std::uint32_t i = lo; i < hi; ++i) visit(q, i);
}

// Stars of one band whose RA cell lies in [cell_lo, cell_hi] (inclusive, no wrap).
void visit_cells(Search& q, std::uint32_t band_lo, std::uint32_t band_hi, std::uint32_t cell_lo,
                 std::uint32_t cell_hi) {
  const std::uint32_t first = lower_ra(band_lo, band_hi, cell_lo);
  const std::uint32_t last = lower_ra(first, band_hi, cell_hi + 1U);
  visit_range(q, first, last);
}

// Angle between unit vectors in the atan2 form (acos cannot resolve small angles).
double angle_between(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

}  // namespace

IdentifyResult identify_by_attitude(const Vec3& s_inertial_approx, float mag_or_nan,
                                    double tolerance_rad) {
  return identify_by_attitude(s_inertial_approx, mag_or_nan, tolerance_rad, IdentifyOptions{});
}

IdentifyResult identify_by_attitude(const Vec3& s_inertial_approx, float mag_or_nan,
                                    double tolerance_rad, const IdentifyOptions& options) {
  IdentifyResult result;
  const double norm = s_inertial_approx.norm();
  if (!std::isfinite(norm) || norm <= 0.0 || !std::isfinite(tolerance_rad) || tolerance_rad <= 0.0 ||
      !std::isfinite(options.years_since_j2000) || !std::isfinite(options.min_distance_ratio) ||
      std::isinf(mag_or_nan) || !(options.mag_tolerance >= 0.0f)) {
    result.status = IdentifyStatus::kInvalidInput;
    return result;
  }

  Search q;
  q.u = s_inertial_approx / norm;
  q.mag = mag_or_nan;
  q.mag_tolerance = options.mag_tolerance;
  q.years = options.years_since_j2000;
  const double ratio = options.min_distance_ratio > 1.0 ? options.min_distance_ratio : 1.0;
  double radius = tolerance_rad * ratio;
  if (radius > kPi) radius = kPi;
  q.cos_radius = std::cos(radius);
  q.cos_tolerance = std::cos(tolerance_rad < kPi ? tolerance_rad : kPi);

  // Stored positions are J2000: widen the index window by the largest motion to the epoch.
  const double drift_rad = static_cast<double>(table::kMaxProperMotionMasPerYr) *
                           std::fabs(q.years) / kMasPerRad;
  const double window = radius + drift_rad;

  const double dec0 = std::atan2(q.u.z(), std::hypot(q.u.x(), q.u.y()));
  double ra0 = std::atan2(q.u.y(), q.u.x());
  if (ra0 < 0.0) ra0 += kTwoPi;

  const double dec_lo = dec0 - window;
  const double dec_hi = dec0 + window;
  q.dec_lo_mas = static_cast<std::int64_t>(std::floor((dec_lo + kPi / 2.0) * kMasPerRad)) - 1;
  q.dec_hi_mas = static_cast<std::int64_t>(std::ceil((dec_hi + kPi / 2.0) * kMasPerRad)) + 1;

  const double band_lo_f = std::floor((dec_lo + kPi / 2.0) * kDegPerRad);
  const double band_hi_f = std::floor((dec_hi + kPi / 2.0) * kDegPerRad);
  const int band_lo = band_lo_f < 0.0 ? 0 : static_cast<int>(band_lo_f);
  const int band_hi = band_hi_f > packed::kBands - 1 ? packed::kBands - 1 : static_cast<int>(band_hi_f);

  // RA half-width of the cap (exact for a spherical cap not containing a pole).
  const double cap_edge = std::fabs(dec0) + window;
  bool all_ra = cap_edge >= kPi / 2.0;
  double half_width = kPi;
  if (!all_ra) {
    const double sin_ratio = std::sin(window) / std::cos(dec0);
    if (sin_ratio >= 1.0) {
      all_ra = true;
    } else {
      half_width = std::asin(sin_ratio);
      if (half_width >= kPi / 2.0) all_ra = true;
    }
  }

  for (int b = band_lo; b <= band_hi; ++b) {
    const std::uint32_t lo = table::kBandStart[b];
    const std::uint32_t hi = table::kBandStart[b + 1];
    if (lo == hi) continue;
    if (all_ra) {
      visit_range(q, lo, hi);
      continue;
    }
    // RA window in cells; one cell of margin each side covers rounding.
    const double ra_lo_mas = (ra0 - half_width) * kMasPerRad;
    const double ra_hi_mas = (ra0 + half_width) * kMasPerRad;
    const auto cell_of = [](double mas) { return static_cast<std::int64_t>(std::floor(mas / 36000.0)); };
    std::int64_t c_lo = cell_of(ra_lo_mas) - 1;
    std::int64_t c_hi = cell_of(ra_hi_mas) + 1;
    constexpr std::int64_t kCells = kIdRaCells;
    if (c_lo < 0) {
      visit_cells(q, lo, hi, static_cast<std::uint32_t>(c_lo + kCells), kIdRaCells - 1U);
      c_lo = 0;
    }
    if (c_hi >= kCells) {
      visit_cells(q, lo, hi, 0U, static_cast<std::uint32_t>(c_hi - kCells));
      c_hi = kCells - 1;
    }
    visit_cells(q, lo, hi, static_cast<std::uint32_t>(c_lo), static_cast<std::uint32_t>(c_hi));
  }

  if (q.best_dot < q.cos_tolerance) {
    result.status = q.positional_hit ? IdentifyStatus::kMagnitudeMismatch : IdentifyStatus::kNoMatch;
    return result;
  }
  detail::decode(q.best_index, result.entry);
  result.separation_rad = angle_between(q.u, q.best_dir);
  const bool have_second = q.second_dot >= q.cos_radius;
  if (have_second) result.next_separation_rad = angle_between(q.u, q.second_dir);
  if (have_second && (q.second_dot >= q.cos_tolerance ||
                      result.next_separation_rad < ratio * result.separation_rad)) {
    result.status = IdentifyStatus::kAmbiguous;
  } else {
    result.status = IdentifyStatus::kMatched;
  }
  return result;
}

}  // namespace dss::catalog
