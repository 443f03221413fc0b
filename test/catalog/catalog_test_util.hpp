#pragma once
// Shared by the catalog tests: literature stars, and a reference identifier written the plain
// way (every star in a declination window, sorted once) to check the indexed search against.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "catalog/catalog.hpp"

namespace dss::catalog::testing {

inline constexpr double kMasPerRad = 1000.0 * kArcsecPerRad;

struct KnownStar {
  const char* name;
  int ra_h, ra_m;
  double ra_s;
  int dec_sign, dec_d, dec_m;
  double dec_s;
  double pmra_mas, pmdec_mas, plx_mas;
  float v_mag;

  double ra_rad() const { return (ra_h + ra_m / 60.0 + ra_s / 3600.0) * 15.0 * kRadPerDeg; }
  double dec_rad() const { return dec_sign * (dec_d + dec_m / 60.0 + dec_s / 3600.0) * kRadPerDeg; }
};

// The id the documented scheme gives a star alone in its cell at this position.
inline std::uint32_t expected_id(const KnownStar& k) {
  const auto zone = static_cast<std::uint32_t>(std::floor((k.dec_rad() * kDegPerRad + 90.0) * 100.0));
  const auto ra_cell = static_cast<std::uint32_t>(std::floor(k.ra_rad() * kDegPerRad * 100.0));
  return make_id(zone, ra_cell, 0);
}

inline Vec3 unit_from_ra_dec(double ra_rad, double dec_rad) {
  return Vec3(std::cos(dec_rad) * std::cos(ra_rad), std::cos(dec_rad) * std::sin(ra_rad), std::sin(dec_rad));
}

inline double angle_between(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

// A direction about `u` displaced by an isotropic Gaussian of sigma_rad per tangent axis.
inline Vec3 perturb(const Vec3& u, double sigma_rad, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, sigma_rad);
  const Vec3 a = std::fabs(u.z()) < 0.9 ? Vec3::UnitZ() : Vec3::UnitX();
  const Vec3 e1 = u.cross(a).normalized();
  const Vec3 e2 = u.cross(e1);
  return (u + n(rng) * e1 + n(rng) * e2).normalized();
}

// The documented identification rule evaluated over every star within the search radius in Dec.
class ReferenceIdentifier {
 public:
  ReferenceIdentifier() {
    stars_.reserve(size());
    for (std::size_t i = 0; i < size(); ++i) {
      CatalogEntry e{};
      entry_at(i, e);
      stars_.push_back(Star{e.dec_rad, unit_from_ra_dec(e.ra_rad, e.dec_rad), e});
    }
    std::sort(stars_.begin(), stars_.end(), [](const Star& a, const Star& b) { return a.dec < b.dec; });
  }

  IdentifyResult identify(const Vec3& s, float mag, double tol, const IdentifyOptions& opt = {}) const {
    IdentifyResult r;
    const Vec3 u = s.normalized();
    const double ratio = std::max(1.0, opt.min_distance_ratio);
    const double radius = tol * ratio;
    const double dec0 = std::asin(std::clamp(u.z(), -1.0, 1.0));
    auto it = std::lower_bound(stars_.begin(), stars_.end(), dec0 - radius - 1e-9,
                               [](const Star& a, double d) { return a.dec < d; });
    double best = 1e9, second = 1e9;
    bool positional = false;
    const CatalogEntry* best_e = nullptr;
    for (; it != stars_.end() && it->dec <= dec0 + radius + 1e-9; ++it) {
      const double d = angle_between(u, it->v);
      if (d > radius) continue;
      if (d <= tol) positional = true;
      if (!std::isnan(mag) && !(std::fabs(it->e.v_mag - mag) <= opt.mag_tolerance)) continue;
      if (d < best) {
        second = best;
        best = d;
        best_e = &it->e;
      } else if (d < second) {
        second = d;
      }
    }
    if (best_e == nullptr || best > tol) {
      r.status = positional ? IdentifyStatus::kMagnitudeMismatch : IdentifyStatus::kNoMatch;
      return r;
    }
    r.entry = *best_e;
    r.separation_rad = best;
    if (second <= radius) r.next_separation_rad = second;
    r.status = (second <= tol || second < ratio * best) ? IdentifyStatus::kAmbiguous : IdentifyStatus::kMatched;
    return r;
  }

  // The nearest other star to star i's own position (for choosing test pairs).
  std::size_t count() const { return stars_.size(); }
  const CatalogEntry& entry(std::size_t i) const { return stars_[i].e; }
  const Vec3& dir(std::size_t i) const { return stars_[i].v; }
  double nearest_other_rad(std::size_t i, std::size_t* j_out = nullptr, double max_rad = 0.01) const {
    double best = 1e9;
    for (std::size_t j = i; j-- > 0 && stars_[i].dec - stars_[j].dec <= max_rad;) {
      const double d = angle_between(stars_[i].v, stars_[j].v);
      if (d < best) {
        best = d;
        if (j_out) *j_out = j;
      }
    }
    for (std::size_t j = i + 1; j < stars_.size() && stars_[j].dec - stars_[i].dec <= max_rad; ++j) {
      const double d = angle_between(stars_[i].v, stars_[j].v);
      if (d < best) {
        best = d;
        if (j_out) *j_out = j;
      }
    }
    return best;
  }

 private:
  struct Star {
    double dec;
    Vec3 v;
    CatalogEntry e;
  };
  std::vector<Star> stars_;
};

}  // namespace dss::catalog::testing
