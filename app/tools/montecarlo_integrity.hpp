#pragma once
// `dss montecarlo --figure integrity`: the integrity test's false-alarm, missed-detection and
// exclusion rates over Monte Carlo frames with tracker faults (hil/fault_montecarlo.hpp), as a
// table on stdout and two CSV files in the output directory (docs/integrity.md).
#include <string>

#include "hil/fault_montecarlo.hpp"

namespace dss::tools {

// Returns the exit status (0, or 1 when a file cannot be written or no frame was solved).
int run_integrity_figure(const hil::FaultMonteCarloOptions& options, const std::string& out_dir);

}  // namespace dss::tools
