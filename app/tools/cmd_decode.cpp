// `dss decode [FILE|-]`: the firmware's fix link (a byte stream of COBS frames) to JSON lines:
// fix lines of docs/file-formats.md with "type": "fix", status lines with "type": "status" (and ack,
// nak, settings lines). Bad frames are reported on stderr with their byte offset and counted in
// a summary; ids this decoder does not know are skipped. On a terminal the live table instead
// (live_output.hpp); -f follows a growing file, a FIFO or a port until interrupted. `--nmea`
// prints the fixes as the firmware's NMEA 0183 sentences instead (the same encoder; a
// ground-station bridge, docs/nmea.md).
#include <CLI/CLI.hpp>
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <optional>
#include <string>

#include "host/frame_json.hpp"
#include "protocol/nmea.hpp"
#include "tools/fix_plot.hpp"
#include "tools/fix_truth.hpp"
#include "tools/live_output.hpp"
#include "tools/output_file.hpp"
#include "tools/stream_reader.hpp"
#include "tools/subcommands.hpp"

namespace dss::tools {

int run_decode(int argc, char** argv) {
  CLI::App app{"Decode the firmware's frame stream (FILE or - for stdin) into JSON lines (a live table "
               "on a terminal)."};
  app.name("dss decode");
  std::string input = "-";
  bool fixes_only = false, quiet = false, strict = false, follow = false, json = false, nmea = false;
  std::string truth_path, plot_path;
  std::string talker = "GP";
  int sentences = protocol::nmea::kAllSentences;
  app.add_option("input", input, "file with the raw bytes of the fix link, or - for stdin");
  app.add_flag("-f,--follow", follow, "at the end wait for more (a growing file, a FIFO, a port) until interrupted");
  app.add_flag("--json", json, "JSON lines even on a terminal (default there: the live table)");
  app.add_option("--truth", truth_path, "truth file (JSON with lat_deg, lon_deg): add each fix's error_m, within_3_sigma");
  app.add_option("--plot", plot_path, "draw the fixes (and the truth) into this PNG at the end (scripts/plot-fixes)");
  app.add_flag("--fixes-only", fixes_only, "print fix lines only");
  app.add_flag("-q,--quiet", quiet, "do not report each bad frame (the summary still counts them)");
  app.add_flag("--strict", strict, "exit with status 1 when any bad frame or implausible fix was seen");
  app.add_flag("--nmea", nmea, "print NMEA 0183 sentences (RMC, GGA, GST, ZDA) for each fix instead of JSON");
  app.add_option("--talker", talker, "NMEA talker id (two letters A-Z)")
      ->check([](const std::string& t) {
        return t.size() == 2 && t[0] >= 'A' && t[0] <= 'Z' && t[1] >= 'A' && t[1] <= 'Z'
                   ? std::string() : std::string("two letters A-Z");
      });
  app.add_option("--sentences", sentences, "NMEA sentence mask: 1 GGA, 2 GST, 4 RMC, 8 ZDA")
      ->check(CLI::Range(1, 15));
  CLI11_PARSE(app, argc, argv);
  protocol::NmeaSettings nmea_settings;
  nmea_settings.enabled = 1;
  nmea_settings.talker[0] = static_cast<std::uint8_t>(talker[0]);
  nmea_settings.talker[1] = static_cast<std::uint8_t>(talker[1]);
  nmea_settings.sentences = static_cast<std::uint8_t>(sentences);

  std::optional<Truth> truth;
  if (!truth_path.empty()) {
    std::string why;
    if (!(truth = read_truth_file(truth_path, why))) {
      std::fprintf(stderr, "dss decode: %s\n", why.c_str());
      return 1;
    }
  }
  FixPlot plot(plot_path);
  if (std::string why; plot.wanted() && !plot.check(why)) {
    std::fprintf(stderr, "dss decode: %s\n", why.c_str());
    return 1;
  }
  int fd = STDIN_FILENO;
  if (input != "-") {
    fd = ::open(input.c_str(), O_RDONLY);
    if (fd < 0) {
      std::fprintf(stderr, "dss decode: cannot open %s: %s\n", input.c_str(), std::strerror(errno));
      return 1;
    }
  }
  if (std::string why; fd != STDIN_FILENO && !make_raw_if_tty(fd, why)) {
    std::fprintf(stderr, "dss decode: cannot set %s raw: %s\n", input.c_str(), why.c_str());
    return 1;
  }
  // NMEA on stdout is text for a ground station, never the table.
  LiveOutput out(stdout, "dss decode", {.json = json || nmea, .fixes_only = fixes_only});
  FixSummary summary;
  host::FrameStreamDecoder decoder(
      [&](const nlohmann::ordered_json& line) {
        if (line["type"] != "fix") {
          if (!nmea) out.emit(line);
          return;
        }
        nlohmann::ordered_json j = line;
        if (truth) add_error_against_truth(j, *truth);
        summary.add(j);
        if (plot.wanted()) plot.add(j);
        if (!nmea) out.emit(j);
      },
      [&](std::uint64_t offset, const std::string& what) {
        if (!quiet) out.error("byte " + std::to_string(offset) + ": " + what);
      });
  if (nmea) {
    decoder.on_fix = [&](const protocol::FixMessage& m) {
      protocol::nmea::for_each_sentence(m, nmea_settings, [](const char* text, std::size_t n) {
        std::fwrite(text, 1, n, stdout);
      });
      std::fflush(stdout);
    };
  }
  std::string read_error;
  const StreamEnd end = read_stream(fd, follow, [&](const std::uint8_t* b, std::size_t n) { decoder.push(b, n); },
                                    read_error);
  if (fd != STDIN_FILENO) ::close(fd);
  if (end == StreamEnd::kError) {
    std::fprintf(stderr, "dss decode: read error on %s: %s\n", input.c_str(), read_error.c_str());
    return 1;
  }
  decoder.finish();
  out.finish(summary);
  const auto& c = decoder.counts();
  const auto& fc = decoder.frame_counters();
  std::fprintf(stderr,
               "dss decode: %" PRIu64 " fixes, %" PRIu64 " status, %" PRIu64 " ack, %" PRIu64
               " nak, %" PRIu64 " settings, %" PRIu64 " calibration_cov, %" PRIu64 " integrity, %" PRIu64
               " fault; %" PRIu64 " bad frames (crc %u, cut short %u, too long %u, "
               "too short %u, version %u, bad payload %" PRIu64 ", unterminated %" PRIu64 "); %" PRIu64
               " implausible fixes shown invalid; %" PRIu64 " unknown ids skipped\n",
               c.fixes, c.statuses, c.acks, c.naks, c.settings, c.calibration_cov, c.integrity, c.faults,
               decoder.bad_frames(), fc.bad_crc,
               fc.truncated, fc.overruns, fc.too_short, fc.bad_version, c.bad_payloads,
               c.unterminated, c.implausible_fixes, c.unknown_ids);
  if (std::string why; plot.wanted() && !plot.write(truth, summary.text(), why)) {
    std::fprintf(stderr, "dss decode: %s\n", why.c_str());
    return kExitRejected;
  }
  return finish_stdout("dss decode",
                       strict && (decoder.bad_frames() > 0 || c.implausible_fixes > 0) ? kExitRejected
                                                                                       : kExitOk);
}

}  // namespace dss::tools
