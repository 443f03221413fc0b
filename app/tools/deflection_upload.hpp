#pragma once
// Sends a deflection of the vertical to the running firmware as its deflection setting
// (SET_DEFLECTION, app/protocol/PROTOCOL.md) and reads the settings back to check it.
#include <string>

namespace dss::tools {

// False (with the reason on stderr) when the values lie outside the firmware's range, the
// firmware refuses them, does not answer, or reads back other values.
bool upload_deflection(const std::string& port_spec, double xi_arcsec, double eta_arcsec);

}  // namespace dss::tools
