// dss_integrity_rates: the integrity test's measured rates over Monte Carlo frames of the real
// sky (firmware catalog) through the fix pipeline the firmware and `dss solve` run.
//   dss_integrity_rates [--frames N] [--seed S] [--fault-rate P] [--integrity-risk R]
//                       [--p-false-alarm P] [--max-excluded K] [--csv FILE]
// Each frame: a random site, time, heading and tilt (within 5 deg); with probability P one fault
// (a misidentified star 0.1-3 deg, a catalog place 30"-5' off, two swapped ids, a stuck list or a
// hot pixel), chosen in turn. Prints the false-alarm rate (clean frames the test flags), the
// missed detections (single faults with >= 60" of elevation component left in a valid fix),
// the fraction of valid fixes whose error exceeds their protection level, and the median
// protection level over sigma_geo. --csv writes one line per frame for the figure.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "catalog/catalog.hpp"
#include "core/frames.hpp"
#include "core/geodesy.hpp"
#include "core/inclinometer_model.hpp"
#include "fix/fix_pipeline.hpp"
#include "hil/real_sky.hpp"

using namespace dss;

namespace {

enum Fault { kClean = 0, kMisidentified, kCatalogOff, kSwapped, kStuck, kHotPixel, kFaultCount };
const char* kFaultNames[] = {"clean", "misidentified", "catalog_off", "swapped", "stuck", "hot_pixel"};

struct Options {
  long frames = 100000;
  std::uint64_t seed = 1;
  double fault_rate = 0.5;
  double integrity_risk = 1e-3;
  double p_false_alarm = 1e-3;
  int max_excluded = 2;
  std::string csv;
};

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    const char* v = argv[i + 1];
    if (a == "--frames") o.frames = std::atol(v);
    else if (a == "--seed") o.seed = std::strtoull(v, nullptr, 10);
    else if (a == "--fault-rate") o.fault_rate = std::atof(v);
    else if (a == "--integrity-risk") o.integrity_risk = std::atof(v);
    else if (a == "--p-false-alarm") o.p_false_alarm = std::atof(v);
    else if (a == "--max-excluded") o.max_excluded = std::atoi(v);
    else if (a == "--csv") o.csv = v;
    else {
      std::fprintf(stderr, "dss_integrity_rates: unknown option %s\n", a.c_str());
      std::exit(2);
    }
  }
  return o;
}

// Turns v by angle about a random axis normal to it; returns the turn's elevation component
// (the part along the local vertical through the star), in radians.
double turn(Vec3& v, double angle, const Vec3& up, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, kTwoPi);
  const Vec3 a = v.unitOrthogonal(), b = v.cross(a);
  const double phi = u(rng);
  const Vec3 dir = std::cos(phi) * b - std::sin(phi) * a;  // the direction v moves in
  const Vec3 axis = v.cross(dir);
  v = (Eigen::AngleAxisd(angle, axis) * v).normalized();
  Vec3 elev = up - up.dot(v) * v;
  return elev.norm() > 0 ? angle * dir.dot(elev.normalized()) : 0.0;
}

double ratio(long a, long b) { return b ? static_cast<double>(a) / static_cast<double>(b) : 0.0; }

struct Tally {
  long frames = 0, alarms = 0, valid = 0, over_pl = 0;
  long detectable = 0, detectable_missed = 0, detectable_excluded = 0;
};

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> n01(0.0, 1.0);
  hil::RealSkyConfig sky;
  fix::PipelineConfig pc;
  pc.integrity.integrity_risk = o.integrity_risk;
  pc.integrity.p_false_alarm = o.p_false_alarm;
  pc.integrity.max_excluded = o.max_excluded;
  fix::FixPipeline pipeline;
  pipeline.configure(pc);
  std::FILE* csv = o.csv.empty() ? nullptr : std::fopen(o.csv.c_str(), "w");
  if (csv) std::fprintf(csv, "fault,elev_arcsec,n_stars,valid,integrity,n_excluded,fault_excluded,err_m,sigma_geo_m,pl_m\n");
  std::array<Tally, kFaultCount> t{};
  std::vector<double> pl_over_sigma;
  long next_fault = 0;
  const std::int64_t t0 = 1622520720000000LL;
  for (long k = 0; k < o.frames; ++k) {
    const double lat = std::asin(2.0 * u01(rng) - 1.0) * 0.9, lon = kPi * (2.0 * u01(rng) - 1.0);
    const TiltAngles tilt{0.087 * (2.0 * u01(rng) - 1.0), 0.087 * (2.0 * u01(rng) - 1.0)};
    const double heading = kTwoPi * u01(rng);
    const std::int64_t t_us = t0 + static_cast<std::int64_t>(u01(rng) * 3.15e13);
    const Mat3 c_an = c_al_from_tilt(tilt) * c_ln_nominal();
    const Mat3 c_fa = c_fn_from_angles(lon, lat, heading) * c_an.transpose();
    auto stars = hil::observe_real_sky(sky, t_us, lat, lon, 0.0, c_fa, rng);
    if (stars.size() < 6) continue;
    const Vec3 g_a = c_fa.transpose() * gravity_f_from_lat_lon(lat, lon);
    InclinometerReading r;
    angles_from_gravity_a(g_a, r.x_rad, r.y_rad);
    r.x_rad += pc.noise.sigma_incl_rad * n01(rng);
    r.y_rad += pc.noise.sigma_incl_rad * n01(rng);
    const Vec3 up_s = -g_a;
    Fault fault = kClean;
    if (u01(rng) < o.fault_rate) fault = static_cast<Fault>(1 + (next_fault++ % (kFaultCount - 1)));
    double elev = 0.0;
    const std::size_t bad = stars.size() / 2;
    std::uniform_real_distribution<double> misid(0.1 * kRadPerDeg, 3.0 * kRadPerDeg),
        catoff(30.0 * kRadPerArcsec, 300.0 * kRadPerArcsec);
    switch (fault) {
      case kMisidentified: elev = turn(stars[bad].v_s, misid(rng), up_s, rng); break;
      case kCatalogOff: elev = turn(stars[bad].v_s, catoff(rng), up_s, rng); break;
      case kSwapped: std::swap(stars[0].id, stars[bad].id); break;
      case kStuck: for (auto& s : stars) s.v_s = stars[0].v_s; break;
      case kHotPixel: {
        const Vec3 p(std::tan(sky.half_fov_x_rad) * (2 * u01(rng) - 1), std::tan(sky.half_fov_y_rad) * (2 * u01(rng) - 1), 1.0);
        const Vec3 moved = p.normalized();
        const Vec3 before = stars[bad].v_s;
        stars[bad].v_s = moved;
        const Vec3 e = up_s - up_s.dot(before) * before;
        elev = std::asin(std::clamp(moved.dot(up_s), -1.0, 1.0)) - std::asin(std::clamp(before.dot(up_s), -1.0, 1.0));
        (void)e;
        break;
      }
      default: break;
    }
    pipeline.reset_pool();
    fix::FrameOutcome out = pipeline.begin_frame(astro::UtcTime{t_us, false}, r);
    for (const auto& s : stars) {
      catalog::CatalogEntry e;
      if (!catalog::find_by_id(s.id, e)) continue;
      pipeline.add_star(s.v_s, astro::StarPlace{e.ra_rad, e.dec_rad, e.pmra_rad_per_yr, e.pmdec_rad_per_yr, e.parallax_rad}, s.id);
    }
    out = pipeline.end_frame(1);
    const fix::Fix f = pipeline.solve_pool();
    Tally& ty = t[fault];
    ++ty.frames;
    const bool alarm = !out.accepted || out.n_excluded > 0;
    if (alarm) ++ty.alarms;
    const bool fault_excluded = out.accepted && !(out.used >> bad & 1u);
    double err = 0.0;
    if (f.valid) {
      ++ty.valid;
      err = great_circle_rad(f.lat_rad, f.lon_rad, lat, lon) * mean_radius_m(kWgs84, lat);
      if (f.pl_available && err > f.protection_level_m) ++ty.over_pl;
      if (f.pl_available && fault == kClean) pl_over_sigma.push_back(f.protection_level_m / f.cov.sigma_geo_m);
    }
    if ((fault == kMisidentified || fault == kCatalogOff || fault == kHotPixel) &&
        std::fabs(elev) >= 60.0 * kRadPerArcsec) {
      ++ty.detectable;
      if (f.valid && !fault_excluded) ++ty.detectable_missed;
      if (f.valid && fault_excluded) ++ty.detectable_excluded;
    }
    if (csv)
      std::fprintf(csv, "%s,%.3f,%d,%d,%s,%d,%d,%.3f,%.3f,%.3f\n", kFaultNames[fault],
                   elev * kArcsecPerRad, static_cast<int>(stars.size()), f.valid ? 1 : 0,
                   fix::to_string(f.integrity), f.n_excluded, fault_excluded ? 1 : 0, err,
                   f.cov.sigma_geo_m, f.pl_available ? f.protection_level_m : -1.0);
  }
  if (csv) std::fclose(csv);
  std::printf("dss_integrity_rates: p_false_alarm %g, integrity_risk %g, max_excluded %d, seed %llu\n",
              o.p_false_alarm, o.integrity_risk, o.max_excluded, static_cast<unsigned long long>(o.seed));
  for (int i = 0; i < kFaultCount; ++i) {
    const Tally& ty = t[static_cast<std::size_t>(i)];
    if (ty.frames == 0) continue;
    std::printf("%-14s frames %7ld  alarm %.5f  valid %.5f  error>PL %ld (%.2e of valid)", kFaultNames[i],
                ty.frames, ratio(ty.alarms, ty.frames), ratio(ty.valid, ty.frames), ty.over_pl,
                ratio(ty.over_pl, ty.valid));
    if (ty.detectable)
      std::printf("  >=60\" elev: %ld, excluded %.4f, missed %.2e", ty.detectable,
                  ratio(ty.detectable_excluded, ty.detectable), ratio(ty.detectable_missed, ty.detectable));
    std::printf("\n");
  }
  if (!pl_over_sigma.empty()) {
    std::nth_element(pl_over_sigma.begin(), pl_over_sigma.begin() + pl_over_sigma.size() / 2, pl_over_sigma.end());
    std::printf("median protection level / sigma_geo (clean frames): %.2f\n", pl_over_sigma[pl_over_sigma.size() / 2]);
  }
  return 0;
}
