#include "sim/sky_source.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

namespace dss::sim {

StarListSky::StarListSky(std::vector<SkyStar> stars) : stars_(std::move(stars)) {
  std::stable_sort(stars_.begin(), stars_.end(),
                   [](const SkyStar& a, const SkyStar& b) { return a.v_mag < b.v_mag; });
}

int StarListSky::brightest_in_field(const Mat3& c_si, const PinholeCamera& camera,
                                    double mag_limit, std::span<FieldStar> out) const {
  const int want = static_cast<int>(out.size());
  int n = 0;
  // Cheap rejection first: the boresight cone that holds the detector's corners.
  const Vec3 boresight_i = c_si.row(2).transpose();
  const double tx = camera.tan_half_x(), ty = camera.tan_half_y();
  const double cos_corner = 1.0 / std::sqrt(1.0 + tx * tx + ty * ty);
  for (const SkyStar& star : stars_) {
    if (n >= want || star.v_mag > mag_limit) break;
    if (boresight_i.dot(star.dir_i) < cos_corner) continue;
    const Vec3 s_s = c_si * star.dir_i;
    if (!camera.in_field(s_s)) continue;
    out[static_cast<std::size_t>(n++)] = FieldStar{star.id, star.dir_i, s_s, star.v_mag};
  }
  return n;
}

namespace {
// (V, N(<= V)) over the whole sky, from Allen's Astrophysical Quantities (4th ed., Table 15.3
// integrated counts), extended to the brightest star.
constexpr std::array<std::pair<double, double>, 13> kCounts{{
    {-1.5, 1.0}, {0.0, 4.0}, {1.0, 13.0}, {2.0, 41.0}, {3.0, 138.0}, {4.0, 530.0},
    {5.0, 1620.0}, {6.0, 4850.0}, {7.0, 14300.0}, {8.0, 41000.0}, {9.0, 117000.0},
    {9.5, 190000.0}, {10.0, 324000.0},
}};
}  // namespace

double cumulative_star_count(double v_mag) {
  const double m = std::clamp(v_mag, kCounts.front().first, kCounts.back().first);
  std::size_t k = 1;
  while (k + 1 < kCounts.size() && kCounts[k].first < m) ++k;
  const auto [m0, n0] = kCounts[k - 1];
  const auto [m1, n1] = kCounts[k];
  const double t = (m - m0) / (m1 - m0);
  return std::exp((1.0 - t) * std::log(n0) + t * std::log(n1));
}

double magnitude_at_count(double count) {
  const double c = std::clamp(count, kCounts.front().second, kCounts.back().second);
  std::size_t k = 1;
  while (k + 1 < kCounts.size() && kCounts[k].second < c) ++k;
  const auto [m0, n0] = kCounts[k - 1];
  const auto [m1, n1] = kCounts[k];
  return m0 + (m1 - m0) * (std::log(c) - std::log(n0)) / (std::log(n1) - std::log(n0));
}

StarListSky make_synthetic_sky(double mag_limit, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const auto n = static_cast<std::size_t>(std::lround(cumulative_star_count(mag_limit)));
  std::vector<SkyStar> stars(n);
  for (std::size_t i = 0; i < n; ++i) {
    // The i-th brightest star sits where the cumulative count reaches i + u: magnitudes come out
    // sorted and spaced as on the real sky.
    const double v_mag = magnitude_at_count(std::fmax(1.0, static_cast<double>(i) + u01(rng)));
    const double z = 2.0 * u01(rng) - 1.0;
    const double az = kTwoPi * u01(rng);
    const double r = std::sqrt(std::fmax(0.0, 1.0 - z * z));
    stars[i] = SkyStar{static_cast<std::uint32_t>(i + 1),
                       Vec3(r * std::cos(az), r * std::sin(az), z), std::fmin(v_mag, mag_limit)};
  }
  return StarListSky(std::move(stars));
}

}  // namespace dss::sim
