// dss-firmware-host: the firmware's superloop on a Linux host against the POSIX HAL, for bench
// and rover use with the real sensors (USB-serial or RS-232/485 ttys) or with the emulators.
//   dss-firmware-host --tracker /dev/ttyUSB0 --inclinometer /dev/ttyUSB1 --link listen:5000
// and optionally --nmea PORT for the NMEA 0183 output (docs/nmea.md).
// `--lockstep-fd FD` (what `dss hil --host` uses) replaces the four ports and the clock by one
// lockstep socket: one superloop step per STEP message at the simulated time it gives
// (hal/posix/lockstep.hpp, docs/hil.md).
// Port specs: a tty path (opened at the sensor's baud, 8N1), tcp:HOST:PORT (client) or
// listen:PORT (TCP server on 127.0.0.1; PORT 0 picks a free one, printed on stdout).
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <array>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <memory>
#include <string>

#include "firmware/superloop.hpp"
#include "hal/posix/fd_port.hpp"
#include "hal/posix/lockstep.hpp"
#include "hal/posix/file_block_storage.hpp"
#include "hal/posix/tcp_port.hpp"
#include "hal/posix/tty_port.hpp"
#include "st16rt/st16rt_wire.hpp"
#include "tufftilt/d801_wire.hpp"

namespace {

using namespace dss;

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

// One opened port behind the run-time interface, whatever its kind.
struct OpenedPort {
  std::unique_ptr<hal::posix::TtyPort> tty;
  std::unique_ptr<hal::posix::TcpClientPort> client;
  std::unique_ptr<hal::posix::TcpServerPort> server;
  std::unique_ptr<hal::SerialPortAdapter<hal::posix::TtyPort>> tty_adapter;
  std::unique_ptr<hal::SerialPortAdapter<hal::posix::TcpClientPort>> client_adapter;
  std::unique_ptr<hal::SerialPortAdapter<hal::posix::TcpServerPort>> server_adapter;
  hal::ISerialPort* port = nullptr;
};

bool open_port(const std::string& spec, std::uint32_t baud, const char* what, OpenedPort& out) {
  if (spec.rfind("tcp:", 0) == 0) {
    const std::string rest = spec.substr(4);
    const auto colon = rest.rfind(':');
    if (colon == std::string::npos) {
      std::fprintf(stderr, "dss-firmware-host: %s: expected tcp:HOST:PORT, got %s\n", what, spec.c_str());
      return false;
    }
    out.client = std::make_unique<hal::posix::TcpClientPort>();
    const int port = std::stoi(rest.substr(colon + 1));
    // A refused connection is retried by the port itself; only bad arguments fail here.
    if (out.client->open(rest.substr(0, colon), static_cast<std::uint16_t>(port)) ==
        hal::IoStatus::kInvalidArgument) {
      std::fprintf(stderr, "dss-firmware-host: %s: bad address %s\n", what, spec.c_str());
      return false;
    }
    out.client_adapter = std::make_unique<hal::SerialPortAdapter<hal::posix::TcpClientPort>>(*out.client);
    out.port = out.client_adapter.get();
    return true;
  }
  if (spec.rfind("listen:", 0) == 0) {
    out.server = std::make_unique<hal::posix::TcpServerPort>();
    if (out.server->listen(static_cast<std::uint16_t>(std::stoi(spec.substr(7)))) != hal::IoStatus::kOk) {
      std::fprintf(stderr, "dss-firmware-host: %s: cannot listen on %s\n", what, spec.c_str());
      return false;
    }
    std::printf("%s tcp 127.0.0.1:%u\n", what, out.server->port());
    std::fflush(stdout);
    out.server_adapter = std::make_unique<hal::SerialPortAdapter<hal::posix::TcpServerPort>>(*out.server);
    out.port = out.server_adapter.get();
    return true;
  }
  out.tty = std::make_unique<hal::posix::TtyPort>();
  if (out.tty->open(spec, hal::line_8n1(baud)) != hal::IoStatus::kOk) {
    std::fprintf(stderr, "dss-firmware-host: %s: cannot open %s\n", what, spec.c_str());
    return false;
  }
  out.tty_adapter = std::make_unique<hal::SerialPortAdapter<hal::posix::TtyPort>>(*out.tty);
  out.port = out.tty_adapter.get();
  return true;
}

template <typename Clock>
using HostLoop = firmware::Superloop<hal::ISerialPort, hal::ISerialPort, hal::ISerialPort, Clock,
                                     hal::posix::FileBlockStorage, hal::ISerialPort>;

int run_real_time(OpenedPort& tracker, OpenedPort& incl, OpenedPort& link, OpenedPort& nmea,
                  hal::posix::FileBlockStorage& storage, double duration_s) {
  const hal::posix::PosixClock clock;
  HostLoop<hal::posix::PosixClock> loop(*tracker.port, *incl.port, *link.port, clock, storage);
  if (nmea.port) loop.attach_nmea(*nmea.port);
  loop.start();
  const std::uint64_t t_end =
      duration_s > 0 ? clock.now_us() + static_cast<std::uint64_t>(duration_s * 1e6) : 0;
  while (!g_stop.load()) {
    if (t_end != 0 && clock.now_us() >= t_end) break;
    loop.step();
    ::usleep(200);  // the host has other work; 200 us keeps up with 115200 baud (11.5 bytes/ms)
  }
  return 0;
}

// One step per STEP message, at its time; the run ends when dss hil closes the socket.
int run_lockstep(int fd, hal::posix::FileBlockStorage& storage) {
  using namespace hal::posix;
  std::array<LockstepPort, kLockChannels> ports;
  std::array<std::unique_ptr<hal::SerialPortAdapter<LockstepPort>>, kLockChannels> io;
  for (std::size_t c = 0; c < kLockChannels; ++c) io[c] = std::make_unique<hal::SerialPortAdapter<LockstepPort>>(ports[c]);
  VirtualClock clock;
  HostLoop<VirtualClock> loop(*io[kLockTracker], *io[kLockInclinometer], *io[kLockLink], clock, storage);
  loop.attach_nmea(*io[kLockNmea]);  // silent unless NMEA is enabled, as on the MCU
  LockstepMessage in, out;
  bool started = false;
  while (!g_stop.load()) {
    const LockstepStatus st = read_lockstep(fd, in, -1);
    if (st == LockstepStatus::kClosed) return 0;
    if (st != LockstepStatus::kOk) {
      std::fprintf(stderr, "dss-firmware-host: malformed lockstep message\n");
      return 1;
    }
    clock.set_us(in.now_us);
    for (std::size_t c = 0; c < kLockChannels; ++c) {
      if (in.hang_up[c]) ports[c].lose_connection();
      ports[c].deliver(in.bytes[c]);
    }
    if (!started) loop.start(), started = true;
    loop.step();
    out.now_us = in.now_us;
    for (std::size_t c = 0; c < kLockChannels; ++c) out.bytes[c] = ports[c].take_written();
    if (!write_lockstep(fd, out)) return 0;  // dss hil has gone
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The DSS firmware's superloop on a Linux host (POSIX HAL)."};
  app.name("dss-firmware-host");
  std::string tracker_spec, incl_spec, link_spec, storage_path = "dss-settings.bin";
  std::string nmea_spec;
  std::uint32_t nmea_baud = 9600;
  double duration_s = 0.0;
  int lockstep_fd = -1;
  app.add_option("--tracker", tracker_spec, "ST-16RT port (tty path, tcp:HOST:PORT, listen:PORT)");
  app.add_option("--inclinometer", incl_spec, "Tuff Tilt port (tty path, tcp:HOST:PORT, listen:PORT)");
  app.add_option("--link", link_spec, "fix/command link port (tty path, tcp:HOST:PORT, listen:PORT)");
  app.add_option("--lockstep-fd", lockstep_fd,
                 "lockstep socket from dss hil instead of the ports and the clock (docs/hil.md)")
      ->check(CLI::Range(0, 1 << 20))
      ->excludes("--tracker")
      ->excludes("--inclinometer")
      ->excludes("--link");
  app.add_option("--nmea", nmea_spec, "NMEA 0183 output port (tty path, tcp:HOST:PORT, listen:PORT)");
  app.add_option("--nmea-baud", nmea_baud, "baud of an NMEA tty")->check(CLI::Range(1200, 921600));
  app.add_option("--storage", storage_path, "file that keeps the settings (two slots)");
  app.add_option("--duration-s", duration_s, "stop after this many seconds (0: until SIGINT/SIGTERM)")
      ->check(CLI::Range(0.0, 1e9));
  CLI11_PARSE(app, argc, argv);
  if (lockstep_fd < 0 && (tracker_spec.empty() || incl_spec.empty() || link_spec.empty())) {
    std::fprintf(stderr, "dss-firmware-host: --tracker, --inclinometer and --link are required (or --lockstep-fd)\n");
    return 2;
  }

  hal::posix::FileBlockStorage storage;
  if (storage.open(storage_path, settings::kStoreBlocks, settings::kStoreRawBlockBytes) != hal::StorageStatus::kOk) {
    std::fprintf(stderr, "dss-firmware-host: cannot open the settings file %s\n", storage_path.c_str());
    return 1;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::signal(SIGPIPE, SIG_IGN);
  if (lockstep_fd >= 0) return run_lockstep(lockstep_fd, storage);

  OpenedPort tracker, incl, link, nmea;
  if (!open_port(tracker_spec, st16rt::wire::kBaud, "tracker", tracker) ||
      !open_port(incl_spec, tufftilt::wire::kBaud, "inclinometer", incl) ||
      !open_port(link_spec, 115200, "link", link) ||
      (!nmea_spec.empty() && !open_port(nmea_spec, nmea_baud, "nmea", nmea)))
    return 1;
  return run_real_time(tracker, incl, link, nmea, storage, duration_s);
}
