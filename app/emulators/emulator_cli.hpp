#pragma once
// The command line shared by dss-emu-st16 and dss-emu-tilt: transport (pty or TCP), scene, faults.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <functional>

#include "emulators/device.hpp"
#include "emulators/faults.hpp"
#include "emulators/scene.hpp"

namespace dss::emu {

struct EmulatorOptions {
  bool tcp = false;
  std::uint16_t tcp_port = 0;
  double duration_s = 0.0;  // 0: until SIGINT / SIGTERM
  SceneConfig scene{};
  FaultConfig faults{};
};

void add_emulator_options(CLI::App& app, EmulatorOptions& o);

// Serves `device` until the duration elapses or a signal arrives. Prints "pty /dev/pts/N" or
// "tcp 127.0.0.1:PORT" as the first stdout line (again after each injected pty hang-up), the
// counters as one JSON line on stderr at exit.
int run_emulator(const char* name, Device& device, const EmulatorOptions& o,
                 const std::function<void(std::FILE*)>& report_extra);

}  // namespace dss::emu
