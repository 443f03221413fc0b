#pragma once
// A spherical-harmonic gravity field in the PDS SHADR ASCII form (data/gravity/README.md): the
// header (reference radius, GM, degree, normalization) and one line per (n, m) with C_nm, S_nm
// and their sigmas, fully (4 pi) normalized. The coefficients are kept in GeographicLib's
// column-major layout (SphericalHarmonic), C_00 = 1 and the absent degree-1 terms zero.
#include <istream>
#include <string>
#include <vector>

namespace dss::gravity {

struct ShaModel {
  double radius_m = 0.0;   // reference radius of the expansion
  double gm_m3_s2 = 0.0;   // GM
  int degree = 0;          // the largest n (and m)
  std::vector<double> c, s;              // C_nm (n, m >= 0) and S_nm (m >= 1)
  std::vector<double> sigma_c, sigma_s;  // their formal sigmas, same layout

  std::size_t index_c(int n, int m) const;  // position of (n, m) in c / sigma_c
  std::size_t index_s(int n, int m) const;  // position of (n, m >= 1) in s / sigma_s
  // Degree variance of the coefficients sum_m (C^2 + S^2), and of their sigmas.
  double degree_variance(int n) const;
  double sigma_degree_variance(int n) const;
};

// Parses a SHADR file; false with `error` naming the line on anything malformed (a header that
// is not fully normalized, a degree beyond the header's, a duplicate or missing (n, m)).
bool parse_sha(std::istream& in, ShaModel& out, std::string& error);
bool load_sha_file(const std::string& path, ShaModel& out, std::string& error);

}  // namespace dss::gravity
