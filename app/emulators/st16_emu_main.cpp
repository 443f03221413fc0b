// dss-emu-st16: an emulated ST-16RT star tracker on a pty (default) or TCP port.
#include "emulators/emulator_cli.hpp"
#include "emulators/st16_device.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Emulated ST-16RT star tracker speaking NSP (115200 8N1) on a pty or TCP socket.\n"
               "Prints 'pty /dev/pts/N' or 'tcp 127.0.0.1:PORT' first; counters on stderr at exit."};
  app.name("dss-emu-st16");
  dss::emu::EmulatorOptions o;
  dss::emu::add_emulator_options(app, o);
  std::uint64_t latency_us = 5000;
  app.add_option("--latency-us", latency_us, "command to reply delay");
  app.get_formatter()->column_width(34);
  CLI11_PARSE(app, argc, argv);
  dss::emu::SceneModel scene(o.scene);
  dss::emu::St16Device dev(scene);
  dev.latency_us = latency_us;
  return dss::emu::run_emulator("st16", dev, o, nullptr);
}
