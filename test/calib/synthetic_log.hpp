#pragma once
// A synthetic campaign written as an observation log (docs/file-formats.md) and a configuration, for
// end-to-end checks of `dss calibrate`: the campaign of synthetic_campaign.hpp (with its CIP set
// to the astronomy's at the epoch) whose catalog directions are turned into ICRS places that the
// astronomy's apparent place maps back onto them at each stamped time.
#include <cstdint>
#include <ostream>
#include <random>

#include "synthetic_campaign.hpp"

namespace dss::calib::synth {

// Writes one JSON line per frame to `log` and the configuration (nominal calibration, the
// spec's noise) to `config`. t0_utc_us is the first stamp. Returns false if the astronomy fails.
bool write_log_campaign(CampaignSpec spec, std::int64_t t0_utc_us, std::mt19937_64& rng,
                        std::ostream& log, std::ostream& config);

}  // namespace dss::calib::synth
