#include "emulators/emulator_cli.hpp"

#include <unistd.h>

#include <csignal>
#include <cstdio>

#include "emulators/runner.hpp"
#include "hal/posix/pty_pair.hpp"
#include "hal/posix/tcp_port.hpp"

namespace dss::emu {

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }
}  // namespace

void add_emulator_options(CLI::App& app, EmulatorOptions& o) {
  app.add_option("--tcp", o.tcp_port, "serve on 127.0.0.1:PORT instead of a pty (0: any free port)")
      ->each([&o](const std::string&) { o.tcp = true; });
  app.add_option("--duration-s", o.duration_s, "stop after this many seconds (0: run until killed)")
      ->check(CLI::Range(0.0, 1e7));
  SceneConfig& s = o.scene;
  app.add_option("--lat-deg", s.lat_deg, "site geodetic latitude")->check(CLI::Range(-89.9, 89.9));
  app.add_option("--lon-deg", s.lon_deg, "site east longitude")->check(CLI::Range(-180.0, 180.0));
  app.add_option("--heading-deg", s.heading_deg, "azimuth of the inclinometer x axis");
  app.add_option("--beta-deg", s.beta_deg, "inclinometer tilt beta")->check(CLI::Range(-45.0, 45.0));
  app.add_option("--gamma-deg", s.gamma_deg, "inclinometer tilt gamma")->check(CLI::Range(-45.0, 45.0));
  app.add_option("--t0-utc-us", s.t0_utc_us, "scene UTC at start, us since 1970");
  app.add_option("--stars", s.n_stars, "stars per tracker frame")->check(CLI::Range(0, 64));
  app.add_option("--sigma-star-arcsec", s.sigma_star_arcsec, "star direction noise per axis")->check(CLI::Range(0.0, 3600.0));
  app.add_option("--sigma-incl-arcsec", s.sigma_incl_arcsec, "inclinometer noise per axis")->check(CLI::Range(0.0, 3600.0));
  app.add_option("--temp-c", s.temp_c, "inclinometer temperature")->check(CLI::Range(-40.0, 85.0));
  app.add_option("--temp-drift-c-per-s", s.temp_drift_c_per_s, "temperature drift");
  app.add_option("--seed", s.seed, "scene random seed");
  FaultConfig& f = o.faults;
  app.add_option("--drop-byte", f.drop_byte, "probability a byte is dropped")->check(CLI::Range(0.0, 1.0));
  app.add_option("--flip-byte", f.flip_byte, "probability a byte has a bit flipped")->check(CLI::Range(0.0, 1.0));
  app.add_option("--max-byte-faults", f.max_byte_faults_per_reply, "at most this many drops + flips per reply (0: no cap)")
      ->check(CLI::Range(0, 1000000));
  app.add_option("--truncate", f.truncate_reply, "probability a reply is cut short")->check(CLI::Range(0.0, 1.0));
  app.add_option("--garbage", f.garbage_reply, "probability of wrong-baud garbage before a reply")->check(CLI::Range(0.0, 1.0));
  app.add_option("--noise-prefix", f.noise_prefix,
                 "probability a reply is preceded by a garbage line and a truncated copy of itself")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--stall", f.stall_reply, "probability a reply is held back --stall-us")->check(CLI::Range(0.0, 1.0));
  app.add_option("--stall-us", f.stall_us, "length of a stall");
  app.add_option("--ignore", f.ignore_request, "probability a request is never answered")->check(CLI::Range(0.0, 1.0));
  app.add_option("--nak", f.nak_reply, "probability a request is NAKed (tracker)")->check(CLI::Range(0.0, 1.0));
  app.add_option("--disconnect", f.disconnect_reply, "probability of a hang-up instead of a reply")->check(CLI::Range(0.0, 1.0));
  app.add_option("--fault-seed", f.seed, "fault random seed");
}

int run_emulator(const char* name, Device& device, const EmulatorOptions& o,
                 const std::function<void(std::FILE*)>& report_extra) {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::signal(SIGPIPE, SIG_IGN);
  hal::posix::PtyMaster pty;
  hal::posix::TcpServerPort tcp;
  hal::ISerialPort* port = nullptr;
  hal::SerialPortAdapter<hal::posix::PtyMaster> pty_port(pty);
  hal::SerialPortAdapter<hal::posix::TcpServerPort> tcp_port(tcp);
  if (o.tcp) {
    if (tcp.listen(o.tcp_port) != hal::IoStatus::kOk) {
      std::fprintf(stderr, "%s: cannot listen on 127.0.0.1:%u\n", name, o.tcp_port);
      return 1;
    }
    std::printf("tcp 127.0.0.1:%u\n", tcp.port());
    port = &tcp_port;
  } else {
    if (pty.open() != hal::IoStatus::kOk) {
      std::fprintf(stderr, "%s: cannot create a pseudo-terminal\n", name);
      return 1;
    }
    std::printf("pty %s\n", pty.slave_path().c_str());
    port = &pty_port;
  }
  std::fflush(stdout);
  Runner runner(device, *port, o.faults);
  runner.hang_up = [&] {
    if (o.tcp) {
      tcp.drop_client();
    } else if (pty.open() == hal::IoStatus::kOk) {
      std::printf("pty %s\n", pty.slave_path().c_str());
      std::fflush(stdout);
    }
  };
  const hal::posix::PosixClock clock;
  const std::uint64_t t_end = o.duration_s > 0 ? clock.now_us() + static_cast<std::uint64_t>(o.duration_s * 1e6) : 0;
  while (!g_stop.load()) {
    const std::uint64_t now = clock.now_us();
    if (t_end != 0 && now >= t_end) break;
    runner.step(now);
    ::usleep(200);
  }
  const FaultCounters& f = runner.faults();
  std::fprintf(stderr,
               "{\"emulator\":\"%s\",\"requests\":%u,\"readings_sent\":%u,\"bytes_in\":%llu,\"bytes_out\":%llu,"
               "\"faults\":{\"bytes_dropped\":%u,\"bytes_flipped\":%u,\"replies_truncated\":%u,"
               "\"garbage_bursts\":%u,\"noise_prefixes\":%u,\"stalls\":%u,\"requests_ignored\":%u,\"naks\":%u,\"disconnects\":%u}",
               name, device.requests, device.readings_sent,
               static_cast<unsigned long long>(runner.bytes_in()),
               static_cast<unsigned long long>(runner.bytes_out()), f.bytes_dropped, f.bytes_flipped,
               f.replies_truncated, f.garbage_bursts, f.noise_prefixes, f.stalls, f.requests_ignored, f.naks, f.disconnects);
  if (report_extra) report_extra(stderr);
  std::fprintf(stderr, "}\n");
  return 0;
}

}  // namespace dss::emu
