// Firmware image that proves the on-board star catalog links and works on the Cortex-M7 without
// a heap: looks stars up by id, identifies perturbed directions, reports over UART0 and exits
// through semihosting with 0 when every check holds.
#include <cmath>
#include <cstdint>

#include "catalog/catalog.hpp"
#include "mcu/cmsdk_uart.hpp"

namespace {

dss::mcu::CmsdkUart g_uart0(dss::mcu::kUart0Base);

void put(const char* s) {
  while (*s) {
    if (g_uart0.try_write(static_cast<std::uint8_t>(*s))) ++s;
  }
}

void put_uint(std::uint32_t u) {
  char buf[12];
  int n = 0;
  do {
    buf[n++] = static_cast<char>('0' + u % 10u);
    u /= 10u;
  } while (u != 0u);
  char out[12];
  for (int i = 0; i < n; ++i) out[i] = buf[n - 1 - i];
  out[n] = '\0';
  put(out);
}

dss::Vec3 unit(double ra, double dec) {
  return dss::Vec3(std::cos(dec) * std::cos(ra), std::cos(dec) * std::sin(ra), std::sin(dec));
}

}  // namespace

int main() {
  g_uart0.enable();
  using namespace dss;
  using namespace dss::catalog;
  int failures = 0;

  // Sirius (stars.dat: 064508.92 -164258.0 -000546.0-001223.100379.2 -1.44).
  CatalogEntry sirius{};
  const std::uint32_t sirius_id = make_id(7328, 10128, 0);
  if (!find_by_id(sirius_id, sirius) || std::fabs(sirius.v_mag + 1.44f) > 1e-4f ||
      std::fabs(sirius.ra_rad * kDegPerRad - 101.28717) > 1e-5) {
    ++failures;
  }

  // Every star of the table, displaced by 10", is found again (or rejected as ambiguous).
  std::uint32_t matched = 0, ambiguous = 0, wrong = 0;
  const double tol = 60.0 * kRadPerArcsec;
  for (std::size_t i = 0; i < size(); ++i) {
    CatalogEntry e{};
    if (!entry_at(i, e)) {
      ++wrong;
      continue;
    }
    const Vec3 s = unit(e.ra_rad, e.dec_rad + 10.0 * kRadPerArcsec);
    const IdentifyResult r = identify_by_attitude(s, e.v_mag, tol);
    if (r.status == IdentifyStatus::kMatched) {
      if (r.entry.id == e.id) {
        ++matched;
      } else {
        ++wrong;
      }
    } else if (r.status == IdentifyStatus::kAmbiguous) {
      ++ambiguous;
    } else {
      ++wrong;
    }
  }
  if (wrong != 0 || matched < size() * 9 / 10) ++failures;

  // Empty sky near the south celestial pole region has no V <= 6.5 star within 60".
  const IdentifyResult none = identify_by_attitude(unit(0.3, -1.2), 3.0f, tol);
  if (none.status == IdentifyStatus::kMatched) ++failures;

  put("DSS catalog selftest: stars=");
  put_uint(static_cast<std::uint32_t>(size()));
  put(" table_bytes=");
  put_uint(static_cast<std::uint32_t>(table_bytes()));
  put(" matched=");
  put_uint(matched);
  put(" ambiguous=");
  put_uint(ambiguous);
  put(" wrong=");
  put_uint(wrong);
  put(failures == 0 ? " ok\n" : " FAILED\n");
  return failures == 0 ? 0 : 1;
}
