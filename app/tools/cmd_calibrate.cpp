// `dss calibrate`: the 14-parameter calibration of paper §3-4 at a known site, or without one
// (docs/calibration.md): the site joins the unknowns and dt, dphi are held. Reads the
// configuration (its calibration is the starting point) and an observation log, fits the
// parameters the mask selects, writes one JSON object to stdout (calibration, sigma, site,
// metrics, svd, ...) and the readable report to stderr or --report FILE.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "astro/body.hpp"
#include "calib/calibrate.hpp"
#include "calib/campaign_from_log.hpp"
#include "calib/campaign_json.hpp"
#include "calib/report.hpp"
#include "calib/result_json.hpp"
#include "host/config.hpp"
#include "tools/body_options.hpp"
#include "tools/calibrate_site.hpp"
#include "tools/output_file.hpp"
#include "tools/shared_options.hpp"
#include "tools/subcommands.hpp"

namespace dss::tools {

namespace {

// Parameters the fit found unobservable are held at their configured (start) value: the fit is
// repeated without them, so they are not left wherever the optimiser wandered. Returns them.
std::vector<std::string> hold_unobservable(const calib::Campaign& campaign,
                                           const calib::CalibrationParams& start,
                                           const calib::CalibrationOptions& options,
                                           calib::CalibrationResult& result) {
  if (result.unobservable.empty()) return {};
  calib::CalibrationOptions held_options = options;
  std::string list, error;
  for (const std::string& name : result.unobservable) {
    if (name == "site_lat" || name == "site_lon") continue;  // the site cannot be held
    list += (list.empty() ? "" : ",") + name;
  }
  if (list.empty()) return {};
  calib::ParamMask held{};
  if (!calib::parse_param_list(list, held, error)) return {};
  for (std::size_t i = 0; i < held.size(); ++i)
    if (held[i]) held_options.fit[i] = false;
  calib::CalibrationResult refit;
  if (calib::count_fitted(held_options.fit) == 0 ||
      !calib::calibrate(campaign, start, held_options, refit, error)) {
    std::fprintf(stderr, "dss calibrate: could not refit with %s held: %s\n", list.c_str(),
                 error.c_str());
    return {};
  }
  std::fprintf(stderr, "dss calibrate: unobservable, held at the configured value: %s\n", list.c_str());
  // The held parameters stay listed as unobservable, with the first fit's warnings on them.
  const std::vector<std::string> names = result.unobservable;
  std::vector<std::string> held_names;
  for (const std::string& n : names)
    if (n != "site_lat" && n != "site_lon") held_names.push_back(n);
  std::vector<std::string> warnings = result.warnings;
  for (std::string& w : refit.warnings) warnings.push_back(std::move(w));
  result = std::move(refit);
  for (const std::string& n : names)
    if (std::find(result.unobservable.begin(), result.unobservable.end(), n) == result.unobservable.end())
      result.unobservable.push_back(n);
  result.warnings = std::move(warnings);
  return held_names;
}

// Fitted parameters that end on the bound of their validity box: not determined by the data.
std::vector<std::string> params_at_bound(const calib::CalibrationResult& r) {
  std::vector<std::string> out;
  for (std::size_t j = 0; j < calib::kNumParams; ++j) {
    const double x = r.fitted.x[j];
    if (r.fit[j] && (x <= calib::kValidityLow[j] || x >= calib::kValidityHigh[j]))
      out.emplace_back(calib::kParamNames[j]);
  }
  return out;
}

void print_log_stats(const calib::LogCampaignStats& stats, const host::Config& config) {
  std::fprintf(stderr,
               "dss calibrate: %d lines, %d frames used (%d malformed, %d without inclinometer, "
               "%d unusable), %d stars (%d unidentified)\n",
               stats.lines, stats.frames_used, stats.malformed_lines,
               stats.frames_without_inclinometer, stats.frames_unusable, stats.stars_used,
               stats.stars_unidentified);
  for (const std::string& e : stats.errors) std::fprintf(stderr, "dss calibrate: %s\n", e.c_str());
  if (stats.frames_without_temp > 0) {
    std::string lines;
    for (int l : stats.lines_without_temp) lines += (lines.empty() ? "line " : ", line ") + std::to_string(l);
    if (stats.frames_without_temp > static_cast<int>(stats.lines_without_temp.size())) lines += ", ...";
    std::fprintf(stderr,
                 "dss calibrate: %d frames without incl.temp_c (%s): taken at T_cal_c = %g deg C, so "
                 "they carry no information on K_S and K_Z\n",
                 stats.frames_without_temp, lines.c_str(), config.incl.t_cal_c);
  }
}

}  // namespace

int run_calibrate(int argc, char** argv) {
  CLI::App app{"Fit the calibration (paper Table 1) from an observation log, at a known site or "
               "without one, on the Earth, Mars or the Moon.\n"
               "Parameters: r_x1 r_x2 r_x3 r_y1 r_y2 r_y3 dt_s dphi_rad S_x S_y K_S_x K_S_y K_Z_x "
               "K_Z_y (groups: r_x r_y S K_S K_Z)."};
  app.name("dss calibrate");
  std::string config_path, log_path, fit_list, omit_list, report_path, body;
  calib::CalibrationOptions options;
  app.add_option("--config", config_path, "configuration JSON (its calibration is the start)")
      ->required();
  app.add_option("--log", log_path, "observation log (JSON Lines)")->required();
  // A calibration site is surveyed truth: all three coordinates, none defaulted. Without one the
  // site is fitted (its height from --h-m, else the configuration's "height_m", else 0).
  SiteOptions site_options(app, SiteHeight::kRequired, SiteNeed::kOptional);
  add_body_option(app, body, kBodiesWithModels);
  auto* fit_opt = app.add_option("--fit", fit_list, "comma-separated parameters to fit (default all)");
  app.add_option("--omit", omit_list, "comma-separated parameters to hold at the start")
      ->excludes(fit_opt);
  app.add_option("--report", report_path, "write the readable report here instead of stderr");
  std::string dump_path;
  app.add_option("--dump-campaign", dump_path,
                 "write the prepared campaign (inlier stars) as JSON, for peer checks");
  app.add_option("--gate-sigma", options.gate_sigma, "outlier gate in robust standard deviations")
      ->check(CLI::Range(2.0, 100.0));
  app.add_option("--max-iterations", options.max_iterations, "solver iterations per pass")
      ->check(CLI::Range(1, 100000));
  double dt_sigma_s = 0.0, dphi_sigma_arcsec = 0.0;
  app.add_option("--dt-sigma-s", dt_sigma_s,
                 "1 sigma of the configured dt_s when held (clock sync error), passed on to the "
                 "sigmas and the site covariance")
      ->check(CLI::Range(0.0, 60.0));
  app.add_option("--dphi-sigma-arcsec", dphi_sigma_arcsec,
                 "1 sigma of the configured dphi_rad when held (deflection model), passed on")
      ->check(CLI::Range(0.0, 200.0));
  bool allow_partial = false;
  app.add_flag("--allow-partial", allow_partial,
               "exit 0 even when a fitted parameter ends on its bound (\"usable\": false)");
  app.footer(
      "Without --site (or --lat-deg/--lon-deg) the site's latitude and longitude are fitted with "
      "the orientation-dependent parameters, dt_s and dphi_rad are held (they only move the "
      "whole site) and \"site\" is written (on Mars and the Moon planetocentric, as --site takes "
      "it; docs/bodies.md); sigma_T is then undefined. "
      "Parameters the data cannot observe are held at the configuration's value and listed in "
      "\"held\". A parameter still on the bound of its validity box makes the result "
      "\"usable\": false and the exit status 1 unless --allow-partial; dss upload-calibration "
      "refuses such a result. Exit status: 0 usable result, 1 input rejected or no usable "
      "result, 2 usage (docs/host-inputs.md).");
  app.get_formatter()->column_width(34);
  CLI11_PARSE(app, argc, argv);

  std::string error;
  if (!site_options.resolve(error)) {
    std::fprintf(stderr, "dss calibrate: %s\n", error.c_str());
    return 2;
  }
  calib::CalSite site;
  site.lat_rad = site_options.site.lat_deg * kRadPerDeg;
  site.lon_rad = site_options.site.lon_deg * kRadPerDeg;
  site.h_m = site_options.site.h_m;
  if (!fit_list.empty() && !calib::parse_param_list(fit_list, options.fit, error)) {
    std::fprintf(stderr, "dss calibrate: --fit: %s\n", error.c_str());
    return 2;
  }
  if (!omit_list.empty()) {
    calib::ParamMask omit{};
    if (!calib::parse_param_list(omit_list, omit, error)) {
      std::fprintf(stderr, "dss calibrate: --omit: %s\n", error.c_str());
      return 2;
    }
    options.fit = calib::complement(omit);
  }
  host::Config config;
  const host::ConfigParseResult cr = host::load_config_file(config_path, config);
  if (!cr.ok) {
    std::fprintf(stderr, "dss calibrate: %s\n", cr.error.c_str());
    return 1;
  }
  if (const std::string overlap =
          output_overlap_error({config_path, log_path}, {report_path, dump_path});
      !overlap.empty()) {
    std::fprintf(stderr, "dss calibrate: %s\n", overlap.c_str());
    return kExitUsage;
  }
  std::ifstream log;
  if (!open_input_file(log_path, log, error)) {
    std::fprintf(stderr, "dss calibrate: log: %s\n", error.c_str());
    return kExitRejected;
  }
  std::fprintf(stderr, "dss calibrate: reading %s\n", log_path.c_str());
  std::ostringstream log_buffer;
  log_buffer << log.rdbuf();
  const std::string log_text = log_buffer.str();
  // --body, else the configuration's "body" (a --body that contradicts the file is refused); the
  // file's "height_m" when no height is on the command line.
  if (!resolve_body_and_height(config, app.count("--body") > 0 ? &body : nullptr,
                               site_options.height_given(), site.h_m, "dss calibrate"))
    return kExitUsage;
  SiteReduction reduction;
  if (!reduction.init(config, log_text, error)) {
    std::fprintf(stderr, "dss calibrate: %s\n", error.c_str());
    return kExitRejected;
  }
  const calib::CalibrationParams start =
      calib::CalibrationParams::from_inclinometer(config.incl, config.dt_s, config.dphi_rad);
  options.held_prior_sigma[calib::kDt] = dt_sigma_s;
  options.held_prior_sigma[calib::kDphi] = dphi_sigma_arcsec * kRadPerArcsec;
  options.fit_site = !site_options.given();
  options.progress = [](std::string_view s) {
    std::fprintf(stderr, "%.*s\n", static_cast<int>(s.size()), s.data());
  };
  calib::Campaign campaign;
  calib::LogCampaignStats stats;
  calib::CalibrationResult result;
  const bool fitted = options.fit_site
      ? reduction.calibrate_free_site(site.h_m, start, options, campaign, stats, result, error)
      : reduction.campaign_at(site, campaign, stats, error) &&
            calib::calibrate(campaign, start, options, result, error);
  print_log_stats(stats, config);
  if (!fitted) {
    std::fprintf(stderr, "dss calibrate: %s: %s\n", log_path.c_str(), error.c_str());
    return 1;
  }
  const std::vector<std::string> held = hold_unobservable(campaign, start, options, result);
  reduction.add_plumb_line_sigma(result);
  const std::vector<std::string> at_bound = params_at_bound(result);
  if (!dump_path.empty()) {
    OutputFile dump(dump_path);
    if (!dump.write(calib::campaign_to_json(campaign, start, options.fit, result.inlier).dump() + "\n") ||
        !dump.commit()) {
      std::fprintf(stderr, "dss calibrate: %s\n", dump.error().c_str());
      return kExitRejected;
    }
  }
  const std::string report = calib::format_report(result);
  if (report_path.empty()) {
    std::fputs(report.c_str(), stderr);
  } else {
    OutputFile rep(report_path);
    if (!rep.write(report) || !rep.commit()) {
      std::fprintf(stderr, "dss calibrate: report: %s\n", rep.error().c_str());
      return kExitRejected;
    }
    std::fprintf(stderr, "dss calibrate: report written to %s\n", report_path.c_str());
  }
  nlohmann::ordered_json out = calib::result_to_json(result);
  if (result.site_fitted) reduction.write_site(result, out);
  std::vector<std::string> all_held = result.held_unobservable;
  all_held.insert(all_held.end(), held.begin(), held.end());
  out["held"] = all_held;
  out["at_bound"] = at_bound;
  out["usable"] = at_bound.empty();
  std::printf("%s\n", out.dump(2).c_str());
  if (!at_bound.empty())
    std::fprintf(stderr, "dss calibrate: not usable: %zu parameters on their bounds%s\n",
                 at_bound.size(), allow_partial ? " (--allow-partial: exit 0)" : "");
  return finish_stdout("dss calibrate", at_bound.empty() || allow_partial ? kExitOk : kExitRejected);
}

}  // namespace dss::tools
