// `dss calibrate`: the 14-parameter calibration of paper §3-4 at a known site. Reads the
// configuration (its calibration is the starting point) and an observation log, fits the
// parameters the mask selects, writes one JSON object to stdout (calibration, sigma, metrics,
// svd, ...) and the readable report to stderr or --report FILE.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "calib/calibrate.hpp"
#include "calib/campaign_from_log.hpp"
#include "calib/campaign_json.hpp"
#include "calib/report.hpp"
#include "calib/result_json.hpp"
#include "host/config.hpp"
#include "tools/output_file.hpp"
#include "tools/subcommands.hpp"

namespace dss::tools {

namespace {

bool parse_site(const std::string& text, calib::CalSite& site, std::string& error) {
  double v[3];
  std::stringstream ss(text);
  std::string part;
  int n = 0;
  while (std::getline(ss, part, ',')) {
    if (n == 3) {  // a fourth field
      error = "--site wants LAT_DEG,LON_DEG,H_M (3 fields, got more)";
      return false;
    }
    char* end = nullptr;
    v[n] = std::strtod(part.c_str(), &end);
    if (part.empty() || end == part.c_str() || *end != '\0' || !std::isfinite(v[n])) {
      error = "--site: '" + part + "' is not a number";
      return false;
    }
    ++n;
  }
  if (n != 3 || (!text.empty() && text.back() == ',')) {
    error = "--site wants LAT_DEG,LON_DEG,H_M";
    return false;
  }
  if (std::fabs(v[0]) > 90.0 || std::fabs(v[1]) > 360.0) {
    error = "--site: latitude must be within +-90 deg and longitude within +-360 deg";
    return false;
  }
  site.lat_rad = v[0] * kRadPerDeg;
  site.lon_rad = v[1] * kRadPerDeg;
  site.h_m = v[2];
  return true;
}

}  // namespace

int run_calibrate(int argc, char** argv) {
  CLI::App app{"Fit the calibration (paper Table 1) at a known site from an observation log.\n"
               "Parameters: r_x1 r_x2 r_x3 r_y1 r_y2 r_y3 dt_s dphi_rad S_x S_y K_S_x K_S_y K_Z_x "
               "K_Z_y (groups: r_x r_y S K_S K_Z)."};
  app.name("dss calibrate");
  std::string config_path, log_path, site_text, fit_list, omit_list, report_path;
  calib::CalibrationOptions options;
  app.add_option("--config", config_path, "configuration JSON (its calibration is the start)")
      ->required();
  app.add_option("--log", log_path, "observation log (JSON Lines)")->required();
  app.add_option("--site", site_text, "known site: LAT_DEG,LON_DEG,H_M (geodetic, WGS 84)")
      ->required();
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
  app.get_formatter()->column_width(34);
  CLI11_PARSE(app, argc, argv);

  std::string error;
  calib::CalSite site;
  if (!parse_site(site_text, site, error)) {
    std::fprintf(stderr, "dss calibrate: %s\n", error.c_str());
    return 2;
  }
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
  calib::Campaign campaign;
  calib::LogCampaignStats stats;
  if (!calib::campaign_from_log(log, config, site, calib::LogCampaignOptions{}, campaign, stats,
                                error)) {
    std::fprintf(stderr, "dss calibrate: %s: %s\n", log_path.c_str(), error.c_str());
    return 1;
  }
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

  const calib::CalibrationParams start =
      calib::CalibrationParams::from_inclinometer(config.incl, config.dt_s, config.dphi_rad);
  options.progress = [](std::string_view s) {
    std::fprintf(stderr, "%.*s\n", static_cast<int>(s.size()), s.data());
  };
  calib::CalibrationResult result;
  if (!calib::calibrate(campaign, start, options, result, error)) {
    std::fprintf(stderr, "dss calibrate: %s\n", error.c_str());
    return 1;
  }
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
  std::printf("%s\n", calib::result_to_json(result).dump(2).c_str());
  return finish_stdout("dss calibrate", kExitOk);
}

}  // namespace dss::tools
