#pragma once
// Faults that happen to star trackers, applied to a tracker result (tests of the integrity
// test): a misidentified star (its measured vector belongs to a star delta away from the one its
// id names), two swapped ids, a stuck list (every vector the same).
#include <cmath>
#include <random>

#include "core/types.hpp"
#include "st16rt/st16rt_result.hpp"

namespace dss::test {

// Turns star i's measured vector by angle_rad about a random axis normal to it.
inline void misidentify(st16rt::TrackerResult& r, std::size_t i, double angle_rad, std::mt19937_64& rng) {
  const Vec3 v(r.stars[i].v_s[0], r.stars[i].v_s[1], r.stars[i].v_s[2]);
  std::uniform_real_distribution<double> u(0.0, kTwoPi);
  const Vec3 a = v.unitOrthogonal();
  const Vec3 b = v.cross(a);
  const double phi = u(rng);
  const Vec3 axis = std::cos(phi) * a + std::sin(phi) * b;
  const Vec3 w = Eigen::AngleAxisd(angle_rad, axis) * v;
  r.stars[i].v_s = {w.x(), w.y(), w.z()};
}

inline void swap_ids(st16rt::TrackerResult& r, std::size_t i, std::size_t j) {
  std::swap(r.stars[i].id, r.stars[j].id);
}

inline void stick(st16rt::TrackerResult& r) {
  for (std::size_t i = 1; i < r.n_stars; ++i) r.stars[i].v_s = r.stars[0].v_s;
}

}  // namespace dss::test
