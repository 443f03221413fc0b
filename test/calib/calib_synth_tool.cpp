// Test helper: writes a synthetic campaign (the prepared form of --dump-campaign) and the
// result of fitting it, so that scripts can be checked against the fit without an observation
// log; or, with --log, the same campaign as an observation log and a configuration for
// `dss calibrate` (the injected calibration is synth::typical_errors()).
// Usage: dss_calib_synth [--articulate] [--frames N] [--seed S] [--outliers N] [--log] OUT1 OUT2
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>

#include "calib/calibrate.hpp"
#include "calib/campaign_json.hpp"
#include "calib/result_json.hpp"
#include "synthetic_campaign.hpp"
#include "synthetic_log.hpp"

using namespace dss::calib;

int main(int argc, char** argv) {
  synth::CampaignSpec spec;
  spec.truth = synth::typical_errors();
  spec.outlier_stars = 5;
  std::uint64_t seed = 1;
  const char* paths[2] = {nullptr, nullptr};
  int n_paths = 0;
  bool as_log = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--articulate")) {
      spec.plan = synth::Plan::kArticulate;
    } else if (!std::strcmp(argv[i], "--frames") && i + 1 < argc) {
      spec.frames_per_orientation = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--log")) {
      as_log = true;
    } else if (!std::strcmp(argv[i], "--outliers") && i + 1 < argc) {
      spec.outlier_stars = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--seed") && i + 1 < argc) {
      seed = std::strtoull(argv[++i], nullptr, 10);
    } else if (n_paths < 2) {
      paths[n_paths++] = argv[i];
    }
  }
  if (n_paths != 2 || spec.frames_per_orientation < 1) {
    std::fprintf(stderr, "usage: dss_calib_synth [--articulate] [--frames N] [--seed S] [--outliers N] "
                         "CAMPAIGN.json RESULT.json | --log LOG.jsonl CONFIG.json\n");
    return 2;
  }
  std::mt19937_64 rng(seed);
  if (as_log) {
    std::ofstream log(paths[0]), cfg(paths[1]);
    // 2021-06-01T04:12:00Z
    if (!synth::write_log_campaign(spec, 1622520720LL * 1000000LL, rng, log, cfg)) {
      std::fprintf(stderr, "dss_calib_synth: cannot write the log\n");
      return 1;
    }
    return 0;
  }
  const Campaign c = synth::make_campaign(spec, rng);
  CalibrationResult r;
  std::string err;
  if (!calibrate(c, CalibrationParams{}, CalibrationOptions{}, r, err)) {
    std::fprintf(stderr, "dss_calib_synth: %s\n", err.c_str());
    return 1;
  }
  std::ofstream(paths[0]) << campaign_to_json(c, r.initial, r.fit, r.inlier).dump() << "\n";
  std::ofstream(paths[1]) << result_to_json(r).dump(2) << "\n";
  return 0;
}
