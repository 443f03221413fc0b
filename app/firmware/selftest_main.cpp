// Minimal firmware image: proves the core links and runs on the Cortex-M7 without a heap.
// Solves one built-in, noise-free 10-star frame at a known site, reports over UART0 and exits
// through semihosting with 0 when the site is recovered to 1e-9 rad.
#include <cmath>
#include <cstdint>

#include "core/covariance.hpp"
#include "core/elevation_solver.hpp"
#include "core/frames.hpp"
#include "core/geodesy.hpp"
#include "core/inclinometer_model.hpp"
#include "core/rotations.hpp"
#include "mcu/cmsdk_uart.hpp"
#include "mcu/uart_text.hpp"

extern "C" std::uint32_t dss_stack_unused_bytes(void);
extern "C" std::uint32_t dss_stack_size_bytes(void);

namespace {

dss::mcu::CmsdkUart g_uart0(dss::mcu::kUart0Base);
dss::StarBatch g_batch;  // 3 KiB: static, not on the stack

void put(const char* s) { dss::mcu::uart_write_text(g_uart0, s); }

void put_int(std::int64_t v) { dss::mcu::uart_write_int(g_uart0, v); }

}  // namespace

int main() {
  g_uart0.enable();
  using namespace dss;
  const double lat = 43.6577 * kRadPerDeg, lon = -79.3788 * kRadPerDeg, heading = 0.5;
  const Mat3 c_an = c_al_from_tilt({0.05, -0.03}) * c_ln_nominal();
  const Mat3 c_fs = c_fn_from_angles(lon, lat, heading) * c_an.transpose();  // C_SA = I
  const Vec3 g_f = gravity_f_from_lat_lon(lat, lon);
  if (g_batch.reset(10, 1) != Status::kOk) return 2;
  for (int i = 0; i < 10; ++i) {
    const double u = 0.15 * std::cos(1.7 * i + 0.3) * (0.3 + 0.07 * i);
    const double v = 0.12 * std::sin(2.3 * i + 0.1) * (0.4 + 0.06 * i);
    const Vec3 s_s = Vec3(u, v, 1.0).normalized();
    g_batch.set_star(i, c_fs * s_s, s_s, 0);
  }
  g_batch.set_gravity(0, c_fs.transpose() * g_f);

  GravitySolution sol;
  const Status st = solve_gravity(g_batch, SolveOptions{}, sol);
  FixCovariance cov;
  const Status cs = fix_covariance(g_batch, sol, NoiseModel{}, kWgs84, cov);
  if (st != Status::kOk || cs != Status::kOk) {
    put("DSS selftest: solve failed: ");
    put(to_string(st));
    put("\n");
    return 1;
  }
  const GeoAngles ll = lat_lon_from_gravity_f(sol.g_f);
  const double err = great_circle_rad(ll.lat_rad, ll.lon_rad, lat, lon);
  put("DSS selftest: lat_urad=");
  put_int(static_cast<std::int64_t>(std::llround(ll.lat_rad * 1e6)));
  put(" lon_urad=");
  put_int(static_cast<std::int64_t>(std::llround(ll.lon_rad * 1e6)));
  put(" err_prad=");
  put_int(static_cast<std::int64_t>(std::llround(err * 1e12)));
  put(" sigma_geo_mm=");
  put_int(static_cast<std::int64_t>(std::llround(cov.sigma_geo_m * 1e3)));
  put(" stack_used_bytes=");
  put_int(static_cast<std::int64_t>(dss_stack_size_bytes() - dss_stack_unused_bytes()));
  put("\n");
  return err < 1e-9 ? 0 : 1;
}
