#include "gravity/sha_model.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

namespace dss::gravity {

namespace {

// The fields of one comma-separated line as numbers.
bool split_numbers(const std::string& line, std::vector<double>& out) {
  out.clear();
  std::stringstream ss(line);
  std::string field;
  while (std::getline(ss, field, ',')) {
    char* end = nullptr;
    const double v = std::strtod(field.c_str(), &end);
    if (end == field.c_str()) return false;
    for (; *end; ++end)
      if (*end != ' ' && *end != '\t' && *end != '\r') return false;
    if (!std::isfinite(v)) return false;
    out.push_back(v);
  }
  return true;
}

bool parse_header(const std::vector<double>& h, ShaModel& out, std::string& error) {
  if (h.size() < 6) {
    error = "line 1: the header needs radius, GM, sigma GM, degree, order, normalization";
    return false;
  }
  out.radius_m = h[0] * 1e3;
  out.gm_m3_s2 = h[1] * 1e9;
  out.degree = static_cast<int>(h[3]);
  if (!(out.radius_m > 0.0) || !(out.gm_m3_s2 > 0.0) || out.degree < 2 || out.degree > 2000 ||
      h[3] != out.degree || h[4] != h[3]) {
    error = "line 1: radius and GM must be positive and degree = order in [2, 2000]";
    return false;
  }
  if (h[5] != 1.0) {
    error = "line 1: only fully normalized coefficients (flag 1) are supported";
    return false;
  }
  const auto n = static_cast<std::size_t>(out.degree);
  out.c.assign((n + 1) * (n + 2) / 2, 0.0);
  out.sigma_c.assign(out.c.size(), 0.0);
  out.s.assign(n * (n + 1) / 2, 0.0);
  out.sigma_s.assign(out.s.size(), 0.0);
  out.c[0] = 1.0;
  return true;
}

}  // namespace

std::size_t ShaModel::index_c(int n, int m) const {
  return static_cast<std::size_t>(m * degree - m * (m - 1) / 2 + n);
}

std::size_t ShaModel::index_s(int n, int m) const {
  return index_c(n, m) - static_cast<std::size_t>(degree + 1);
}

double ShaModel::degree_variance(int n) const {
  double v = c[index_c(n, 0)] * c[index_c(n, 0)];
  for (int m = 1; m <= n; ++m) v += c[index_c(n, m)] * c[index_c(n, m)] + s[index_s(n, m)] * s[index_s(n, m)];
  return v;
}

double ShaModel::sigma_degree_variance(int n) const {
  double v = sigma_c[index_c(n, 0)] * sigma_c[index_c(n, 0)];
  for (int m = 1; m <= n; ++m)
    v += sigma_c[index_c(n, m)] * sigma_c[index_c(n, m)] + sigma_s[index_s(n, m)] * sigma_s[index_s(n, m)];
  return v;
}

bool parse_sha(std::istream& in, ShaModel& out, std::string& error) {
  std::string line;
  std::vector<double> f;
  ShaModel m;
  if (!std::getline(in, line) || !split_numbers(line, f)) {
    error = "line 1: no header";
    return false;
  }
  if (!parse_header(f, m, error)) return false;
  std::vector<char> seen(m.c.size(), 0);
  for (int k = 2; std::getline(in, line); ++k) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = "line " + std::to_string(k) + ": ";
    if (!split_numbers(line, f) || f.size() != 6) {
      error = where + "expected n, m, C, S, sigma C, sigma S";
      return false;
    }
    const int n = static_cast<int>(f[0]), mm = static_cast<int>(f[1]);
    if (f[0] != n || f[1] != mm || n < 1 || n > m.degree || mm < 0 || mm > n) {
      error = where + "degree and order outside the header's 0 <= m <= n <= " + std::to_string(m.degree);
      return false;
    }
    const std::size_t ic = m.index_c(n, mm);
    if (seen[ic]) {
      error = where + "(n, m) given twice";
      return false;
    }
    seen[ic] = 1;
    m.c[ic] = f[2];
    m.sigma_c[ic] = f[4];
    if (mm > 0) {
      m.s[m.index_s(n, mm)] = f[3];
      m.sigma_s[m.index_s(n, mm)] = f[5];
    }
  }
  for (int n = 2; n <= m.degree; ++n)
    for (int mm = 0; mm <= n; ++mm)
      if (!seen[m.index_c(n, mm)]) {
        error = "coefficient (" + std::to_string(n) + ", " + std::to_string(mm) + ") missing";
        return false;
      }
  out = std::move(m);
  return true;
}

bool load_sha_file(const std::string& path, ShaModel& out, std::string& error) {
  std::ifstream in(path);
  if (!in) {
    error = path + ": cannot be read";
    return false;
  }
  if (!parse_sha(in, out, error)) {
    error = path + ": " + error;
    return false;
  }
  return true;
}

}  // namespace dss::gravity
