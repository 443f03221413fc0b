// `dss deflection`: the deflection of the vertical (xi north, eta east, arcsec), the geoid /
// areoid / selenoid height and their uncertainty at a site on the Earth, Mars or the Moon
// (docs/gravity.md), or on a global grid (--grid STEP_DEG: CSV rows, or --summary: the
// area-weighted statistics as one JSON object).
#include <CLI/CLI.hpp>
#include <cmath>
#include <functional>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "astro/body.hpp"
#include "gravity/deflection_grid.hpp"
#include "gravity/deflection_model.hpp"
#include "host/observation_log.hpp"
#include "tools/deflection_upload.hpp"
#include "tools/output_file.hpp"
#include "tools/shared_options.hpp"
#include "tools/subcommands.hpp"

namespace dss::tools {

namespace {

using nlohmann::ordered_json;

constexpr std::string_view kDeflectionBodies[] = {"earth", "mars", "moon"};

// v rounded to a multiple of step (a power of ten: the nearest double, so JSON prints it short).
double round_to(double v, double step) {
  const double per = std::round(1.0 / step);
  return std::round(v * per) / per;
}

ordered_json estimate_json(const std::string& body, const gravity::DeflectionModel& model, const Site& site,
                           const std::optional<astro::UtcTime>& utc, const gravity::DeflectionEstimate& e) {
  ordered_json j;
  j["body"] = body;
  j["model"] = model.description();
  j["lat_deg"] = site.lat_deg;
  j["lon_deg"] = site.lon_deg;
  j["h_m"] = site.h_m;
  if (utc) j["utc"] = host::format_iso8601_utc(*utc);
  j["xi_arcsec"] = round_to(e.xi_arcsec, 1e-3);
  j["eta_arcsec"] = round_to(e.eta_arcsec, 1e-3);
  j["deflection_arcsec"] = round_to(std::hypot(e.xi_arcsec, e.eta_arcsec), 1e-3);
  j["undulation_m"] = round_to(e.undulation_m, 1e-3);
  j["sigma_arcsec"] = round_to(e.sigma_arcsec, 1e-3);
  j["commission_arcsec"] = round_to(e.commission_arcsec, 1e-3);
  j["omission_arcsec"] = round_to(e.omission_arcsec, 1e-3);
  j["tide_unmodelled_arcsec"] = round_to(e.tide_unmodelled_arcsec, 1e-3);
  j["sigma_north_m"] = round_to(e.sigma_north_m, 1e-2);
  j["sigma_east_m"] = round_to(e.sigma_east_m, 1e-2);
  j["sigma_ground_m"] = round_to(std::hypot(e.sigma_north_m, e.sigma_east_m), 1e-2);
  j["tide_modelled"] = e.tide_modelled;
  if (e.tide_modelled) {
    j["tide_xi_arcsec"] = round_to(e.tide_xi_arcsec, 1e-4);
    j["tide_eta_arcsec"] = round_to(e.tide_eta_arcsec, 1e-4);
  }
  return j;
}

void print_text(const ordered_json& j, const gravity::DeflectionEstimate& e, const std::string& height_name) {
  std::printf("dss deflection: %s, %s\n", j["body"].get<std::string>().c_str(), j["model"].get<std::string>().c_str());
  std::printf("  site           lat %.6f deg, lon %.6f deg, h %.1f m%s%s\n", j["lat_deg"].get<double>(),
              j["lon_deg"].get<double>(), j["h_m"].get<double>(), j.contains("utc") ? ", at " : "",
              j.contains("utc") ? j["utc"].get<std::string>().c_str() : "");
  std::printf("  xi (north)     %10.3f arcsec\n", e.xi_arcsec);
  std::printf("  eta (east)     %10.3f arcsec\n", e.eta_arcsec);
  std::printf("  total          %10.3f arcsec\n", std::hypot(e.xi_arcsec, e.eta_arcsec));
  if (e.tide_modelled)
    std::printf("  of it the tide xi %.4f, eta %.4f arcsec\n", e.tide_xi_arcsec, e.tide_eta_arcsec);
  std::printf("  %-14s %10.3f m\n", height_name.c_str(), e.undulation_m);
  std::printf("  sigma          %10.3f arcsec per component (commission %.3f, omission %.3f%s)\n", e.sigma_arcsec,
              e.commission_arcsec, e.omission_arcsec,
              e.tide_unmodelled_arcsec > 0 ? ", unmodelled tide: give --utc" : "");
  std::printf("  on the ground  north %.1f m, east %.1f m (%.1f m into sigma_geo)\n", e.sigma_north_m, e.sigma_east_m,
              std::hypot(e.sigma_north_m, e.sigma_east_m));
}

// Cell centres of a STEP grid: CSV rows on stdout (statistics on stderr), or the statistics only.
int run_grid(const std::string& body, const gravity::DeflectionModel& model, double step_deg, bool summary_only) {
  if (!summary_only) std::printf("lat_deg,lon_deg,xi_arcsec,eta_arcsec,undulation_m\n");
  const gravity::GridStatistics s = gravity::deflection_grid(
      model, step_deg, summary_only ? std::function<void(const gravity::GridPoint&)>() : [](const gravity::GridPoint& p) {
        std::printf("%.4f,%.4f,%.3f,%.3f,%.3f\n", p.lat_deg, p.lon_deg, p.xi_arcsec, p.eta_arcsec, p.undulation_m);
      });
  ordered_json j;
  j["body"] = body;
  j["model"] = model.description();
  j["step_deg"] = step_deg;
  j["points"] = s.points;
  j["rms_deflection_arcsec"] = round_to(s.rms_deflection_arcsec, 1e-3);
  j["rms_xi_arcsec"] = round_to(s.rms_xi_arcsec, 1e-3);
  j["rms_eta_arcsec"] = round_to(s.rms_eta_arcsec, 1e-3);
  j["max_deflection_arcsec"] = round_to(s.max_deflection_arcsec, 1e-3);
  j["rms_undulation_m"] = round_to(s.rms_undulation_m, 1e-2);
  if (summary_only) std::printf("%s\n", j.dump().c_str());
  else std::fprintf(stderr, "dss deflection: %s\n", j.dump().c_str());
  return finish_stdout("dss deflection", kExitOk);
}

}  // namespace

int run_deflection(int argc, char** argv) {
  CLI::App app{"The deflection of the vertical (xi north, eta east, arcsec: phi = Phi - xi, lambda = Lambda - eta / "
               "cos phi), the geoid/areoid/selenoid height and their uncertainty at a site, from the body's gravity "
               "model (docs/gravity.md)."};
  app.name("dss deflection");
  std::string body, utc_text, port;
  SiteOptions site(app, SiteHeight::kOptional, SiteNeed::kDefaulted);
  add_body_option(app, body, kDeflectionBodies);
  bool json = false, summary = false;
  int degree = 0;
  double grid_step_deg = 0.0;
  app.add_option("--utc", utc_text, "time (ISO 8601, ...Z) of the Earth's tide on the Moon; without it the tide "
                                    "enters the uncertainty")->type_name("ISO8601");
  app.add_flag("--json", json, "one JSON object instead of the text");
  app.add_option("--degree", degree, "truncate the harmonic field to this degree (Mars, Moon; 0: the model's own)")
      ->check(CLI::Range(0, 2000));
  app.add_option("--grid", grid_step_deg, "a global grid of this step instead of a site: CSV rows, statistics on stderr")
      ->check(CLI::Range(0.05, 30.0));
  app.add_flag("--summary", summary, "with --grid: only the grid's area-weighted statistics (JSON) on stdout");
  app.add_option("--upload", port, "send xi, eta to the firmware at PORT as its deflection setting (SET_DEFLECTION)");
  CLI11_PARSE(app, argc, argv);
  std::string error;
  if (!site.resolve(error)) {
    std::fprintf(stderr, "dss deflection: %s\n", error.c_str());
    return kExitUsage;
  }
  const bool site_given = app.count("--lat-deg") > 0 || app.count("--site") > 0;
  if (grid_step_deg <= 0.0 && (!site_given || app.count("--lon-deg") + app.count("--site") == 0)) {
    std::fprintf(stderr, "dss deflection: give the site (--lat-deg and --lon-deg, or --site) or --grid STEP_DEG\n");
    return kExitUsage;
  }
  std::optional<astro::UtcTime> utc;
  if (!utc_text.empty()) {
    astro::UtcTime t;
    if (!host::parse_iso8601_utc(utc_text, t)) {
      std::fprintf(stderr, "dss deflection: --utc '%s' is not an ISO 8601 UTC time (...Z)\n", utc_text.c_str());
      return kExitUsage;
    }
    utc = t;
  }
  astro::BodyId id = astro::BodyId::kEarth;
  astro::body_from_name(body, id);
  const std::unique_ptr<gravity::DeflectionModel> model =
      gravity::load_deflection_model(id, gravity::default_gravity_paths(), degree, error);
  if (!model) {
    std::fprintf(stderr, "dss deflection: %s\n", error.c_str());
    return kExitRejected;
  }
  if (grid_step_deg > 0.0) return run_grid(body, *model, grid_step_deg, summary);
  const Site& s = site.site;
  const gravity::DeflectionEstimate e = model->at(s.lat_deg * kRadPerDeg, s.lon_deg * kRadPerDeg, s.h_m, utc);
  const ordered_json j = estimate_json(body, *model, s, utc, e);
  const std::string height_name = id == astro::BodyId::kMars ? "areoid height" : id == astro::BodyId::kMoon ? "selenoid height" : "geoid height";
  if (json) std::printf("%s\n", j.dump().c_str());
  else print_text(j, e, height_name);
  if (!port.empty() && !upload_deflection(port, e.xi_arcsec, e.eta_arcsec)) return kExitRejected;
  return finish_stdout("dss deflection", kExitOk);
}

}  // namespace dss::tools
