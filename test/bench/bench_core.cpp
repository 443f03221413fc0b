// Core timings: solve, solve + covariance and the exact unit-norm solve, for N = 10 and 64; the
// calibration covariance's term of one pool (its Jacobian alone, and the whole J P J^T).
#include <benchmark/benchmark.h>

#include <random>

#include "core/calibration_covariance.hpp"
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

// A tilted reading away from T_cal with a typical misalignment, and a dense P_c.
struct CalibrationTermCase {
  InclinometerReading reading{0.05, -0.03, 27.0};
  InclinometerCalibration cal;
  CalibrationGeometry geo;
  CalibrationCovariance cov;
  GravitySolution sol;
  CalibrationTermCase() {
    cal.r_x_rad = Vec3(1e-4, -2e-4, 5e-5);
    cal.r_y_rad = Vec3(-1e-4, 1e-4, 2e-4);
    geo.mean_reading = reading;
    const StarBatch batch = make_batch(10);
    solve_gravity(batch, SolveOptions{}, sol);
    for (int k = 0; k < batch.n_stars; ++k) geo.g_sum += batch.star_f.row(k).transpose() * batch.star_s.row(k);
    geo.rotation_rate_rad_per_s = 7.292115e-5;
    CalibrationCovMatrix a = CalibrationCovMatrix::Identity();
    for (int i = 0; i < kCalibrationParams; ++i) a(i, (i + 3) % kCalibrationParams) = 0.3;
    cov.present = true;
    cov.p = 1e-10 * a * a.transpose();
  }
};

void BM_CalibrationJacobianInclinometer(benchmark::State& state) {
  const CalibrationTermCase c;
  CalibrationJacobian j;
  for (auto _ : state) {
    benchmark::DoNotOptimize(inclinometer_jacobian(c.reading, c.cal, j));
    benchmark::DoNotOptimize(j);
  }
}

void BM_CalibrationTerm(benchmark::State& state) {
  const CalibrationTermCase c;
  for (auto _ : state) benchmark::DoNotOptimize(calibration_gravity_covariance(c.geo, c.cal, c.sol, c.cov));
}

}  // namespace

BENCHMARK(BM_CalibrationJacobianInclinometer);
BENCHMARK(BM_CalibrationTerm);
BENCHMARK(BM_Solve)->Arg(10)->Arg(64);
BENCHMARK(BM_SolveCovariance)->Arg(10)->Arg(64);
BENCHMARK(BM_SolveConstrained)->Arg(10)->Arg(64);
