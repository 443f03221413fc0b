#include "host/leap_seconds_file.hpp"

#include <fstream>
#include <sstream>

#include "astro/leap_seconds_list.hpp"

namespace dss::host {

bool load_leap_seconds_file(const std::string& path, astro::LeapSecondTable& out, std::string& error) {
  std::ifstream in(path);
  if (!in) {
    error = "leap seconds: cannot open " + path;
    return false;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  astro::LeapSecondTable table;
  const astro::LeapSecondsParseResult r = astro::parse_leap_seconds_list(ss.str(), table);
  if (r.status != Status::kOk) {
    error = path + ": line " + std::to_string(r.error_line) + ": not a leap-seconds.list line (" +
            to_string(r.status) + ")";
    return false;
  }
  out = table;
  return true;
}

}  // namespace dss::host
