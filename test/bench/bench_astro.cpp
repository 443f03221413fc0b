// Astronomy timings: one 10-star frame through the whole firmware-path pipeline with the fast
// Earth-orientation path (catalog lookup, proper motion, parallax, deflection, aberration,
// rotation to F_F, refraction, inclinometer model, solve, covariance), and the full
// reduction (ApparentPlace::prepare) on its own, with IAU 2000B and 2000A.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <random>

#include "astro/apparent_place.hpp"
#include "astro/refraction.hpp"
#include "core/covariance.hpp"
#include "core/elevation_solver.hpp"
#include "core/frames.hpp"
#include "core/inclinometer_model.hpp"
#include "core/rotations.hpp"

using namespace dss;
using namespace dss::astro;

namespace {

constexpr std::int64_t kT0Us = 1622520720250000LL;  // 2021-06-01T04:12:00.250Z
const EarthOrientationParams kEop{-0.18, 0.1 * kRadPerArcsec, 0.35 * kRadPerArcsec, 0, 0};
constexpr double kLat = 43.6577 * kRadPerDeg, kLon = -79.3788 * kRadPerDeg;

// Stand-in for the catalog's lookup by id: a sorted table and a binary search, the same work
// as a packed-table lookup.
struct Entry {
  std::uint32_t id;
  StarPlace place;
};

struct Frame {
  std::array<Entry, 64> table{};
  std::array<std::uint32_t, 10> ids{};
  std::array<Vec3, 10> v_s{};
  InclinometerReading incl;
  Mat3 c_sa = Mat3::Identity();
};

// Ten catalogue stars in the field of a level tracker at the site, their apparent vectors
// from the same chain (the timing does not depend on the values).
Frame make_frame(const ApparentPlace& ap) {
  Frame f;
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Mat3 c_fs = c_fn_from_angles(kLon, kLat, 0.4) * c_ln_nominal().transpose();
  const Vec3 bore_i = ap.c_fi().transpose() * (c_fs * Vec3::UnitZ());
  const double ra0 = std::atan2(bore_i.y(), bore_i.x()), dec0 = std::asin(bore_i.z());
  for (int i = 0; i < 64; ++i) {
    f.table[i].id = static_cast<std::uint32_t>(1000 + 37 * i);
    f.table[i].place = StarPlace{ra0 + 0.12 * u(rng), dec0 + 0.1 * u(rng), 1e-7 * u(rng),
                                 1e-7 * u(rng), 1e-8};
  }
  const Refraction refraction(Atmosphere{1000.0, 10.0, 0.5, 0.6, RefractionModel::kRefco});
  for (int k = 0; k < 10; ++k) {
    const Entry& e = f.table[static_cast<std::size_t>(5 * k + 3)];
    f.ids[static_cast<std::size_t>(k)] = e.id;
    const Vec3 s_f = ap.star_f(e.place);
    f.v_s[static_cast<std::size_t>(k)] = refraction.add(c_fs.transpose() * s_f, Vec3::UnitZ());
  }
  f.incl = InclinometerReading{0.0, 0.0, 21.0};
  return f;
}

const StarPlace* find(const Frame& f, std::uint32_t id) {
  const auto it = std::lower_bound(f.table.begin(), f.table.end(), id,
                                   [](const Entry& e, std::uint32_t v) { return e.id < v; });
  return (it != f.table.end() && it->id == id) ? &it->place : nullptr;
}

void BM_FramePipelineFastPath(benchmark::State& state) {
  ApparentPlace base;
  base.prepare(kT0Us, kEop, kLat, kLon, 100.0);
  const Frame frame = make_frame(base);
  const Refraction refraction(Atmosphere{1000.0, 10.0, 0.5, 0.6, RefractionModel::kRefco});
  const InclinometerCalibration cal;
  const NoiseModel noise;
  StarBatch batch;
  double dt_s = 0.5;
  for (auto _ : state) {
    ApparentPlace ap = base;
    ap.advance(dt_s);  // the next frame, 0.5 s later: ERA about the CIP
    Vec3 g_a;
    benchmark::DoNotOptimize(gravity_a_from_reading(frame.incl, cal, g_a));
    const Vec3 g_s = frame.c_sa * g_a;
    batch.reset(10, 1);
    batch.set_gravity(0, g_s);
    for (int i = 0; i < 10; ++i) {
      const StarPlace* p = find(frame, frame.ids[static_cast<std::size_t>(i)]);
      batch.set_star(i, ap.star_f(*p), refraction.remove(frame.v_s[static_cast<std::size_t>(i)], -g_s), 0);
    }
    GravitySolution sol;
    FixCovariance cov;
    benchmark::DoNotOptimize(solve_gravity(batch, SolveOptions{}, sol));
    benchmark::DoNotOptimize(fix_covariance(batch, sol, noise, kWgs84, cov));
    benchmark::DoNotOptimize(cov);
    dt_s = dt_s < 30.0 ? dt_s + 0.5 : 0.5;
  }
}

void BM_ApparentPlacePrepare2000B(benchmark::State& state) {
  ApparentPlace ap;
  std::int64_t t = kT0Us;
  for (auto _ : state) {
    benchmark::DoNotOptimize(ap.prepare(t, kEop, kLat, kLon, 100.0));
    t += 500000;
  }
}

void BM_ApparentPlacePrepare2000A(benchmark::State& state) {
  ApparentPlace ap;
  ApparentPlaceOptions opt;
  opt.nutation = &nutation_iau2000a;
  std::int64_t t = kT0Us;
  for (auto _ : state) {
    benchmark::DoNotOptimize(ap.prepare(UtcTime{t, false}, kEop, kLat, kLon, 100.0, opt));
    t += 500000;
  }
}

void BM_StarF(benchmark::State& state) {
  ApparentPlace ap;
  ap.prepare(kT0Us, kEop, kLat, kLon, 100.0);
  const StarPlace s{1.2, 0.7, 1e-7, -2e-7, 1e-8};
  for (auto _ : state) benchmark::DoNotOptimize(ap.star_f(s));
}

}  // namespace

BENCHMARK(BM_FramePipelineFastPath);
BENCHMARK(BM_ApparentPlacePrepare2000B);
BENCHMARK(BM_ApparentPlacePrepare2000A);
BENCHMARK(BM_StarF);
