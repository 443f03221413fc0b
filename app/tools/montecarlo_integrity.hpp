#pragma once
// `dss montecarlo --figure integrity`: the integrity test's false-alarm, missed-detection and
// exclusion rates over Monte Carlo frames with tracker faults (hil/fault_montecarlo.hpp), as a
// table on stdout and two CSV files in the output directory (docs/integrity.md).
#include <filesystem>
#include <string>

#include "hil/fault_montecarlo.hpp"

namespace dss::tools {

// Writes one of `dss montecarlo`'s tables only when the whole text is ready (temporary file and
// rename), so a failed run leaves nothing half-written; names the file or the error on stderr.
bool write_montecarlo_table(const std::filesystem::path& path, const std::string& text);

// Returns the exit status (0, or 1 when a file cannot be written or no frame was solved).
int run_integrity_figure(const hil::FaultMonteCarloOptions& options, const std::string& out_dir);

}  // namespace dss::tools
