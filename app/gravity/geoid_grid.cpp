#include "gravity/geoid_grid.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>

namespace dss::gravity {

namespace {

template <class T>
T big_endian(const unsigned char* p) {
  std::uint64_t v = 0;
  for (std::size_t k = 0; k < sizeof(T); ++k) v = (v << 8) | p[k];
  if constexpr (sizeof(T) == 8) return std::bit_cast<T>(v);
  else return std::bit_cast<T>(static_cast<std::uint32_t>(v));
}

}  // namespace

bool GeoidGrid::load(const std::string& path, std::string& error) {
  std::ifstream in(path, std::ios::binary);
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.eof() && !in) {
    error = path + ": cannot be read";
    return false;
  }
  if (bytes.size() < 40) {
    error = path + ": not a .gtx grid (shorter than its header)";
    return false;
  }
  lat0_deg_ = big_endian<double>(&bytes[0]);
  lon0_deg_ = big_endian<double>(&bytes[8]);
  dlat_deg_ = big_endian<double>(&bytes[16]);
  dlon_deg_ = big_endian<double>(&bytes[24]);
  rows_ = big_endian<std::int32_t>(&bytes[32]);
  cols_ = big_endian<std::int32_t>(&bytes[36]);
  const bool global = std::fabs(lat0_deg_ + 90.0) < 1e-9 && std::fabs((rows_ - 1) * dlat_deg_ - 180.0) < 1e-6 &&
                      std::fabs(cols_ * dlon_deg_ - 360.0) < 1e-6;
  if (rows_ < 3 || cols_ < 3 || !global ||
      bytes.size() != 40 + 4 * static_cast<std::size_t>(rows_) * static_cast<std::size_t>(cols_)) {
    error = path + ": not a whole global .gtx grid (pole to pole, all longitudes)";
    return false;
  }
  heights_m_.resize(static_cast<std::size_t>(rows_) * static_cast<std::size_t>(cols_));
  for (std::size_t k = 0; k < heights_m_.size(); ++k) heights_m_[k] = big_endian<float>(&bytes[40 + 4 * k]);
  return true;
}

double GeoidGrid::node(int row, int col) const {
  row = std::clamp(row, 0, rows_ - 1);
  col = ((col % cols_) + cols_) % cols_;
  const std::size_t index = static_cast<std::size_t>(row) * static_cast<std::size_t>(cols_) + static_cast<std::size_t>(col);
  return static_cast<double>(heights_m_[index]);
}

GeoidSample GeoidGrid::node_sample(int row, int col, const Ellipsoid& surface) const {
  GeoidSample s;
  s.height_m = node(row, col);
  const double lat = (lat0_deg_ + row * dlat_deg_) * kRadPerDeg;
  const double dlat = dlat_deg_ * kRadPerDeg, dlon = dlon_deg_ * kRadPerDeg;
  // Fourth-order central differences (f'(0) = (8 (f1 - f-1) - (f2 - f-2)) / 12 h): the second
  // order ones flatten the slope of a 15' grid by several percent in the mountains. Two-point
  // differences within two rows of a pole, and no east slope at a pole itself.
  auto slope = [](double m2, double m1, double p1, double p2, double h) {
    return (8.0 * (p1 - m1) - (p2 - m2)) / (12.0 * h);
  };
  const double m_rad = meridian_radius_m(surface, lat);
  if (row >= 2 && row <= rows_ - 3)
    s.xi_rad = -slope(node(row - 2, col), node(row - 1, col), node(row + 1, col), node(row + 2, col), dlat) / m_rad;
  else {
    const int up = std::min(row + 1, rows_ - 1), down = std::max(row - 1, 0);
    s.xi_rad = -(node(up, col) - node(down, col)) / ((up - down) * dlat * m_rad);
  }
  const double cos_lat = std::cos(lat);
  if (cos_lat > 1e-9)
    s.eta_rad = -slope(node(row, col - 2), node(row, col - 1), node(row, col + 1), node(row, col + 2), dlon) /
                (prime_vertical_radius_m(surface, lat) * cos_lat);
  return s;
}

GeoidSample GeoidGrid::at(double lat_rad, double lon_rad, const Ellipsoid& surface) const {
  const double y = (lat_rad * kDegPerRad - lat0_deg_) / dlat_deg_;
  double x = (lon_rad * kDegPerRad - lon0_deg_) / dlon_deg_;
  x -= std::floor(x / cols_) * cols_;
  const int r0 = std::clamp(static_cast<int>(std::floor(y)), 0, rows_ - 2);
  const int c0 = static_cast<int>(std::floor(x));
  const double fy = std::clamp(y - r0, 0.0, 1.0), fx = x - c0;
  GeoidSample out;
  const double w[4] = {(1 - fy) * (1 - fx), (1 - fy) * fx, fy * (1 - fx), fy * fx};
  const int rr[4] = {r0, r0, r0 + 1, r0 + 1}, cc[4] = {c0, c0 + 1, c0, c0 + 1};
  for (int k = 0; k < 4; ++k) {
    const GeoidSample s = node_sample(rr[k], cc[k], surface);
    out.height_m += w[k] * s.height_m;
    out.xi_rad += w[k] * s.xi_rad;
    out.eta_rad += w[k] * s.eta_rad;
  }
  return out;
}

}  // namespace dss::gravity
