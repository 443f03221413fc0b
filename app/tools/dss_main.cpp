// `dss`: the host tools of the digital star sextant, one subcommand each.
#include <cstdio>
#include <cstring>
#include <exception>

#include "tools/subcommands.hpp"

namespace {

struct Subcommand {
  const char* name;
  const char* summary;
  int (*run)(int, char**);
};

constexpr Subcommand kSubcommands[] = {
    {"demo", "solve simulated frames at a random site and compare with the truth",
     dss::tools::run_demo},
    {"montecarlo", "Monte Carlo of fix error vs the covariance model (paper Fig. 7-10), CSV out",
     dss::tools::run_montecarlo},
    {"simulate", "write an observation log and truth file for a site, time span and orientation plan",
     dss::tools::run_simulate},
    {"decode", "decode the firmware's frame stream (FILE or -) into fix and status lines",
     dss::tools::run_decode},
    {"deflection", "the deflection of the vertical and geoid height at a site (Earth, Mars, Moon), or a grid",
     dss::tools::run_deflection},
    {"solve", "solve an observation log for position (fix lines on stdout)",
     dss::tools::run_solve},
    {"calibrate", "fit the 14-parameter calibration at a known site (JSON out, report on stderr)",
     dss::tools::run_calibrate},
    {"upload-calibration", "send a calibration to the running firmware and read it back",
     dss::tools::run_upload_calibration},
    {"probe", "read a star tracker or inclinometer (tty, tcp: or usb:) and print JSON lines",
     dss::tools::run_probe},
    {"record-frame", "write one recorded frame of a simulated site for the firmware's replay build",
     dss::tools::run_record_frame},
    {"hil", "firmware in the loop: the firmware (QEMU or --host) with emulated sensors, live fixes",
     dss::tools::run_hil},
    {"input-fields", "print the fields of the configuration and log with their ranges (Markdown)",
     dss::tools::run_input_fields},
};

void usage(std::FILE* out) {
  std::fprintf(out,
               "dss - digital star sextant host tools\n\n"
               "usage: dss <command> [options]   (dss <command> --help for its options)\n\n"
               "commands:\n");
  for (const Subcommand& c : kSubcommands) std::fprintf(out, "  %-20s %s\n", c.name, c.summary);
  std::fprintf(out,
               "\nexit status (every command, docs/host-inputs.md):\n"
               "  0  success: every input accepted and a result written\n"
               "  1  some input rejected, no result, or an output could not be written\n"
               "  2  usage: the command line itself is wrong\n");
}

// CLI11 reports its command-line errors with codes 100-127; the policy has one code for them.
int usage_policy(int code) { return code >= 100 && code <= 127 ? 2 : code; }

int run_guarded(const Subcommand& c, int argc, char** argv) {
  try {
    return usage_policy(c.run(argc, argv));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dss %s: %s\n", c.name, e.what());
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    usage(stderr);
    return 2;
  }
  if (!std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h") ||
      !std::strcmp(argv[1], "help")) {
    usage(stdout);
    return 0;
  }
  for (const Subcommand& c : kSubcommands) {
    if (!std::strcmp(argv[1], c.name)) return run_guarded(c, argc - 1, argv + 1);
  }
  std::fprintf(stderr, "dss: unknown command '%s'\n\n", argv[1]);
  usage(stderr);
  return 2;
}
