#include "tools/body_options.hpp"

#include <cstdio>

namespace dss::tools {

bool resolve_body_and_height(host::Config& config, const std::string* cli_body,
                             bool cli_height_given, double& height_m, const char* tool) {
  if (cli_body != nullptr) {
    if (config.body_in_file && *cli_body != config.body) {
      std::fprintf(stderr, "%s: --body %s contradicts the configuration's \"body\": \"%s\"\n", tool,
                   cli_body->c_str(), config.body.c_str());
      return false;
    }
    astro::BodyId id{};
    if (!astro::body_from_name(*cli_body, id)) {
      std::fprintf(stderr, "%s: unknown body '%s'\n", tool, cli_body->c_str());
      return false;
    }
    if (astro::body(id).atmosphere == astro::AtmosphereKind::kNone &&
        config.atmosphere.pressure_hpa != 0.0) {
      std::fprintf(stderr, "%s: the %s has no atmosphere: the configuration's pressure must be 0\n",
                   tool, cli_body->c_str());
      return false;
    }
    config.body = *cli_body;
    config.body_id = id;
  }
  if (!cli_height_given && config.height_m) height_m = *config.height_m;
  return true;
}

}  // namespace dss::tools
