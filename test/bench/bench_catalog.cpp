// Catalog timings on the host table (V <= 9, 125 982 stars): lookup by id and identification
// by attitude of perturbed catalog stars (60" and 0.5° tolerances) and of empty sky.
#include <benchmark/benchmark.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "catalog/catalog.hpp"

using namespace dss;
using namespace dss::catalog;

namespace {

Vec3 unit(double ra, double dec) { return Vec3(std::cos(dec) * std::cos(ra), std::cos(dec) * std::sin(ra), std::sin(dec)); }

std::vector<CatalogEntry> sample(std::size_t n) {
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<std::size_t> pick(0, size() - 1);
  std::vector<CatalogEntry> out(n);
  for (auto& e : out) entry_at(pick(rng), e);
  return out;
}

std::vector<Vec3> queries(std::size_t n, double sigma_rad) {
  std::mt19937_64 rng(6);
  std::normal_distribution<double> g(0.0, sigma_rad);
  std::vector<Vec3> out;
  for (const CatalogEntry& e : sample(n)) {
    out.push_back(unit(e.ra_rad + g(rng) / std::cos(e.dec_rad), e.dec_rad + g(rng)));
  }
  return out;
}

void BM_CatalogFindById(benchmark::State& state) {
  const std::vector<CatalogEntry> s = sample(4096);
  std::size_t i = 0;
  CatalogEntry e{};
  for (auto _ : state) {
    benchmark::DoNotOptimize(find_by_id(s[i++ & 4095].id, e));
    benchmark::DoNotOptimize(e);
  }
}

void BM_CatalogIdentify(benchmark::State& state) {
  const double tol = static_cast<double>(state.range(0)) * kRadPerArcsec;
  const std::vector<Vec3> q = queries(4096, tol / 10.0);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(identify_by_attitude(q[i++ & 4095], std::numeric_limits<float>::quiet_NaN(), tol));
  }
}

void BM_CatalogIdentifyEmptySky(benchmark::State& state) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Vec3> q;
  for (int k = 0; k < 4096; ++k) q.emplace_back(g(rng), g(rng), g(rng));
  const double tol = 60.0 * kRadPerArcsec;
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(identify_by_attitude(q[i++ & 4095], 5.0f, tol));
  }
}

}  // namespace

BENCHMARK(BM_CatalogFindById);
BENCHMARK(BM_CatalogIdentify)->Arg(60)->Arg(1800);
BENCHMARK(BM_CatalogIdentifyEmptySky);
