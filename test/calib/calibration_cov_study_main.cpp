// The Monte Carlo of docs/calibration.md, "Calibration uncertainty in fixes": sigma_geo of fixes
// made with a fitted calibration, with and without the calibration term, against their scatter
// about the truth over many campaigns.
//
// usage: dss_calcov_study [--campaigns N] [--frames F] [--fixes M] [--pool P] [--free-site]
//                         [--seed S] [--check] [--table]
//   --check: exit 1 unless sigma_geo with the term is within 15 % of the scatter and without it
//            is not (the scatter exceeds it by more than 15 %).
//   --table: the docs table (short and long campaigns, known and free site).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "calibration_cov_study.hpp"

using namespace dss::calib::study;

namespace {

bool run(const StudyOptions& o, StudyResult& r) {
  std::string error;
  if (run_study(o, r, error)) return true;
  std::fprintf(stderr, "dss_calcov_study: %s\n", error.c_str());
  return false;
}

void print_row(const char* label, const StudyOptions& o, const StudyResult& r) {
  const double term = std::sqrt(std::fmax(0.0, r.rms_sigma_with_m * r.rms_sigma_with_m -
                                                   r.rms_sigma_without_m * r.rms_sigma_without_m));
  std::printf("| %s | %d x %d | %d | %.1f | %.1f | %.1f | %.1f | %.2f | %.2f |\n", label, o.campaigns,
              o.fixes_per_campaign, r.fixes, r.rms_sigma_without_m, term, r.rms_sigma_with_m,
              r.rms_error_m, r.ratio_with, r.ratio_without);
}

int table(StudyOptions base) {
  std::printf("| campaign | campaigns x fixes | fixes | sigma_geo noise only (m) | calibration term (m) | "
              "sigma_geo with it (m) | RMS error (m) | error / sigma with | error / sigma without |\n"
              "| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
  struct Row {
    const char* label;
    int frames;
    bool free_site;
  };
  const Row rows[] = {{"strapdown 20 x 1, known site", 1, false},
                      {"strapdown 20 x 5, known site", 5, false},
                      {"strapdown 20 x 20, known site", 20, false},
                      {"strapdown 20 x 1, no site", 1, true},
                      {"strapdown 20 x 5, no site", 5, true},
                      {"strapdown 20 x 20, no site", 20, true}};
  for (const Row& row : rows) {
    StudyOptions o = base;
    o.frames_per_orientation = row.frames;
    o.fit_site = row.free_site;
    StudyResult r;
    if (!run(o, r)) return 1;
    print_row(row.label, o, r);
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  StudyOptions o;
  bool check = false, print_table = false;
  for (int i = 1; i < argc; ++i) {
    const bool more = i + 1 < argc;
    if (!std::strcmp(argv[i], "--campaigns") && more) o.campaigns = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--frames") && more) o.frames_per_orientation = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--fixes") && more) o.fixes_per_campaign = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--pool") && more) o.frames_per_fix = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--seed") && more) o.seed = std::strtoull(argv[++i], nullptr, 10);
    else if (!std::strcmp(argv[i], "--free-site")) o.fit_site = true;
    else if (!std::strcmp(argv[i], "--check")) check = true;
    else if (!std::strcmp(argv[i], "--table")) print_table = true;
    else {
      std::fprintf(stderr, "usage: dss_calcov_study [--campaigns N] [--frames F] [--fixes M] [--pool P] "
                           "[--free-site] [--seed S] [--check] [--table]\n");
      return 2;
    }
  }
  if (o.campaigns < 1 || o.frames_per_orientation < 1 || o.fixes_per_campaign < 1 || o.frames_per_fix < 1) {
    std::fprintf(stderr, "dss_calcov_study: counts must be positive\n");
    return 2;
  }
  if (print_table) return table(o);
  StudyResult r;
  if (!run(o, r)) return 1;
  std::printf("campaigns %d, fixes %d: RMS error %.2f m, sigma_geo with the term %.2f m (ratio %.3f), "
              "without %.2f m (ratio %.3f), %.1f s\n",
              r.campaigns, r.fixes, r.rms_error_m, r.rms_sigma_with_m, r.ratio_with,
              r.rms_sigma_without_m, r.ratio_without, r.seconds);
  if (!check) return 0;
  const bool with_ok = std::fabs(r.ratio_with - 1.0) <= 0.15;
  const bool without_off = r.ratio_without > 1.15;
  if (!with_ok) std::printf("FAIL: with the calibration term the ratio is outside 1 +- 0.15\n");
  if (!without_off) std::printf("FAIL: without the term sigma_geo already matches: the test cannot tell\n");
  return with_ok && without_off ? 0 : 1;
}
