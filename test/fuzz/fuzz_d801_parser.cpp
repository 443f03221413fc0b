// libFuzzer target: the Tuff Tilt ("D801") line parser on arbitrary bytes. Invariants: every
// byte counted, and a delivered reading is finite, inside ±50° and a plausible temperature.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "tufftilt/d801_parser.hpp"

using namespace dss::tufftilt;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  D801Parser p;
  std::uint32_t readings = 0;
  for (std::size_t i = 0; i < size; ++i) {
    if (p.push(data[i]) != D801Event::kReading) continue;
    ++readings;
    const D801Reading& r = p.reading();
    if (!std::isfinite(r.x_deg) || !std::isfinite(r.y_deg) || !std::isfinite(r.temp_c)) std::abort();
    if (std::fabs(r.x_deg) > wire::kRangeDeg || std::fabs(r.y_deg) > wire::kRangeDeg) std::abort();
    if (r.temp_c < wire::kMinTempC || r.temp_c > wire::kMaxTempC) std::abort();
    if (std::strlen(r.serial.data()) > wire::kMaxSerial) std::abort();
  }
  if (p.counters().bytes != size || p.counters().readings != readings) std::abort();
  // The decimal parser on its own, on the whole input.
  double v = 0;
  if (parse_decimal(reinterpret_cast<const char*>(data), size, v) && !std::isfinite(v)) std::abort();
  return 0;
}
