// Core timings: solve, solve + covariance and the exact unit-norm solve, for N = 10 and 64.
#include <benchmark/benchmark.h>

#include <random>

#include "core/covariance.hpp"
#include "core/elevation_solver.hpp"
#include "sim/synthetic_frame.hpp"

using namespace dss;

namespace {

StarBatch make_batch(int n) {
  std::mt19937_64 rng(static_cast<std::uint64_t>(n));
  sim::SyntheticScene s;
  s.lat_rad = 0.76;
  s.lon_rad = -1.38;
  s.heading_rad = 0.4;
  s.beta_rad = 0.02;
  s.sigma_star_rad = 3.5e-5;
  s.sigma_incl_rad = 1.7e-5;
  StarBatch b;
  sim::make_synthetic_batch(s, n, rng, b);
  return b;
}

void BM_Solve(benchmark::State& state) {
  const StarBatch batch = make_batch(static_cast<int>(state.range(0)));
  GravitySolution sol;
  for (auto _ : state) {
    benchmark::DoNotOptimize(solve_gravity(batch, SolveOptions{}, sol));
    benchmark::DoNotOptimize(sol);
  }
}

void BM_SolveCovariance(benchmark::State& state) {
  const StarBatch batch = make_batch(static_cast<int>(state.range(0)));
  GravitySolution sol;
  FixCovariance cov;
  const NoiseModel noise;
  for (auto _ : state) {
    benchmark::DoNotOptimize(solve_gravity(batch, SolveOptions{}, sol));
    benchmark::DoNotOptimize(fix_covariance(batch, sol, noise, kWgs84, cov));
    benchmark::DoNotOptimize(cov);
  }
}

void BM_SolveConstrained(benchmark::State& state) {
  const StarBatch batch = make_batch(static_cast<int>(state.range(0)));
  GravitySolution sol;
  for (auto _ : state) {
    benchmark::DoNotOptimize(solve_gravity_unit_norm(batch, SolveOptions{}, sol));
    benchmark::DoNotOptimize(sol);
  }
}

}  // namespace

BENCHMARK(BM_Solve)->Arg(10)->Arg(64);
BENCHMARK(BM_SolveCovariance)->Arg(10)->Arg(64);
BENCHMARK(BM_SolveConstrained)->Arg(10)->Arg(64);
