#pragma once
// An observation log (docs/file-formats.md) and a configuration turned into a calibration campaign at
// a known site: each frame's stars get their apparent places in F_F at the stamped time (the
// full reduction, advanced on the CIP fast path for frames near the reduction's epoch) with the
// site's refraction added, so that they compare directly with the tracker's apparent vectors;
// the frame keeps its raw inclinometer reading and the CIP axis for the timing model.
#include <istream>
#include <string>
#include <vector>

#include "astro/body.hpp"
#include "calib/campaign.hpp"
#include "host/config.hpp"

namespace dss::calib {

struct LogCampaignOptions {
  double fast_path_max_s = 60.0;  // a new full reduction when a frame is further from the last
  // The body of the site (docs/bodies.md): its orientation, surface and air. On Mars the site's
  // latitude is planetocentric and is taken to the surface normal (planetographic) here.
  astro::BodyId body = astro::BodyId::kEarth;
};

struct LogCampaignStats {
  int lines = 0;
  int frames_used = 0;
  int malformed_lines = 0;
  int frames_without_inclinometer = 0;
  int frames_unusable = 0;        // fewer than one identified star, or an astronomy failure
  int frames_without_temp = 0;    // used frames with no incl.temp_c: taken at T_cal_c
  std::vector<int> lines_without_temp;  // the first few of their line numbers
  int stars_used = 0;
  int stars_unidentified = 0;     // no ra/dec and no catalog entry for the id
  std::vector<std::string> errors;  // the first few "line N: ..." messages
};

// Reads the whole log. The campaign's site is the configured astronomic vertical of the known
// geodetic site (latitude + xi, longitude + eta / cos(latitude)), which is what the sextant
// measures. Returns false with a message when nothing usable remains.
bool campaign_from_log(std::istream& log, const host::Config& config, const CalSite& site,
                       const LogCampaignOptions& options, Campaign& out, LogCampaignStats& stats,
                       std::string& error);

}  // namespace dss::calib
