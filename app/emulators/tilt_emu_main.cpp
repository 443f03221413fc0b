// dss-emu-tilt: an emulated Tuff Tilt Digital ("D801") inclinometer on a pty (default) or TCP port.
#include "emulators/emulator_cli.hpp"
#include "emulators/tilt_device.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Emulated Tuff Tilt Digital inclinometer (ASCII, 9600 8N1) on a pty or TCP socket.\n"
               "Prints 'pty /dev/pts/N' or 'tcp 127.0.0.1:PORT' first; counters on stderr at exit."};
  app.name("dss-emu-tilt");
  dss::emu::EmulatorOptions o;
  dss::emu::add_emulator_options(app, o);
  std::uint64_t latency_us = 20000;
  bool xdr = false, no_echo = false;
  std::string continuous;
  app.add_option("--latency-us", latency_us, "XY command to reply delay (averaging)");
  app.add_flag("--xdr", xdr, "start in XDR format (default SIM)");
  app.add_flag("--no-echo", no_echo, "start with echo off");
  app.add_option("--continuous", continuous, "start in continuous mode XYC0, XYC1 or XYC2")
      ->check(CLI::IsMember({"XYC0", "XYC1", "XYC2"}));
  app.get_formatter()->column_width(34);
  CLI11_PARSE(app, argc, argv);
  dss::emu::SceneModel scene(o.scene);
  dss::emu::TiltDevice dev(scene);
  dev.latency_us = latency_us;
  dev.echo = !no_echo;
  if (xdr) dev.format = dss::tufftilt::D801Format::kXdr;
  if (!continuous.empty())
    dev.continuous_period_us = continuous == "XYC0" ? 1'000'000 : continuous == "XYC1" ? 250'000 : 100'000;
  return dss::emu::run_emulator("tilt", dev, o, nullptr);
}
