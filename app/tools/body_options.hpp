#pragma once
// The body and the observer height of a `dss solve` / `dss simulate` run (docs/bodies.md): the
// configuration's "body" and "height_m", or the command line's --body and --height-m.
#include <string>

#include "host/config.hpp"

namespace dss::tools {

// cli_body: the --body value when given (nullptr otherwise). A --body that contradicts the
// file's "body" is an error; --height-m, when given, wins over "height_m", else the file's
// height lands in height_m. Prints the error (prefixed by tool) and returns false.
bool resolve_body_and_height(host::Config& config, const std::string* cli_body,
                             bool cli_height_given, double& height_m, const char* tool);

}  // namespace dss::tools
