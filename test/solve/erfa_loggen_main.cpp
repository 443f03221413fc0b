// dss-erfa-loggen: writes an observation log and configuration synthesized by ERFA (the test
// generator), for examples and for trying `dss solve` by hand. Test-only tool.
#include <CLI/CLI.hpp>
#include <fstream>
#include <iostream>
#include <random>

#include "core/types.hpp"
#include "erfa_log_generator.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Write an ERFA-synthesized observation log (JSON Lines) and its configuration."};
  double lat_deg = 43.6577, lon_deg = -79.3788, pressure_hpa = 0.0, tilt_deg = 2.0;
  int frames = 4, stars = 10;
  std::uint64_t seed = 1;
  std::string log_path = "log.jsonl", config_path = "config.json", t = "2021-06-01T04:12:00";
  app.add_option("--lat-deg", lat_deg, "site geodetic latitude");
  app.add_option("--lon-deg", lon_deg, "site east longitude");
  app.add_option("--pressure-hpa", pressure_hpa, "0 = no atmosphere");
  app.add_option("--tilt-deg", tilt_deg, "largest tilt of the unit");
  app.add_option("--frames", frames, "frames, 0.5 s apart")->check(CLI::Range(1, 10000));
  app.add_option("--stars", stars, "stars per frame")->check(CLI::Range(3, 64));
  app.add_option("--start", t, "first frame, YYYY-MM-DDThh:mm:ss (UTC)");
  app.add_option("--seed", seed, "random seed");
  app.add_option("--log", log_path, "output log");
  app.add_option("--config", config_path, "output configuration");
  CLI11_PARSE(app, argc, argv);

  dss::test::GeneratedSite site;
  site.lat_rad = lat_deg * dss::kRadPerDeg;
  site.lon_rad = lon_deg * dss::kRadPerDeg;
  site.dut1_s = -0.18;
  site.xp_arcsec = 0.12;
  site.yp_arcsec = 0.41;
  site.pressure_hpa = pressure_hpa;
  site.rh = 0.5;
  dss::test::GeneratedFrame fr{};
  if (std::sscanf(t.c_str(), "%d-%d-%dT%d:%d:%lf", &fr.year, &fr.month, &fr.day, &fr.hour,
                  &fr.minute, &fr.second) != 6) {
    std::cerr << "dss-erfa-loggen: bad --start\n";
    return 2;
  }
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::ofstream log(log_path);
  const double second0 = fr.second;
  for (int k = 0; k < frames; ++k) {
    fr.second = second0 + 0.5 * (k % 100);
    fr.minute += (k > 0 && k % 100 == 0) ? 1 : 0;
    fr.heading_rad = dss::kPi * u(rng);
    fr.beta_rad = tilt_deg * dss::kRadPerDeg * u(rng) / 1.5;
    fr.gamma_rad = tilt_deg * dss::kRadPerDeg * u(rng) / 1.5;
    fr.orientation = k / 2;
    log << dss::test::generate_log_line(site, fr, rng, stars) << "\n";
  }
  std::ofstream(config_path) << dss::test::generate_config(site) << "\n";
  std::cerr << "dss-erfa-loggen: " << frames << " frames at lat " << lat_deg << " lon " << lon_deg
            << " -> " << log_path << ", " << config_path << "\n";
  return 0;
}
