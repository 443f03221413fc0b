// `dss decode [FILE|-]`: the firmware's fix link (a byte stream of COBS frames) to JSON lines:
// fix lines of DESIGN.md §4 with "type": "fix", status lines with "type": "status" (and ack,
// nak, settings lines). Bad frames are reported on stderr with their byte offset and counted in
// a summary; ids this decoder does not know are skipped.
#include <CLI/CLI.hpp>
#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <string>

#include "host/frame_json.hpp"
#include "tools/output_file.hpp"
#include "tools/subcommands.hpp"

namespace dss::tools {

int run_decode(int argc, char** argv) {
  CLI::App app{"Decode the firmware's frame stream (FILE or - for stdin) into JSON lines."};
  app.name("dss decode");
  std::string input = "-";
  bool fixes_only = false, quiet = false, strict = false;
  app.add_option("input", input, "file with the raw bytes of the fix link, or - for stdin");
  app.add_flag("--fixes-only", fixes_only, "print fix lines only");
  app.add_flag("-q,--quiet", quiet, "do not report each bad frame (the summary still counts them)");
  app.add_flag("--strict", strict, "exit with status 1 when any bad frame or implausible fix was seen");
  CLI11_PARSE(app, argc, argv);

  std::FILE* in = stdin;
  if (input != "-") {
    in = std::fopen(input.c_str(), "rb");
    if (!in) {
      std::fprintf(stderr, "dss decode: cannot open %s: %s\n", input.c_str(), std::strerror(errno));
      return 1;
    }
  }
  host::FrameStreamDecoder decoder(
      [&](const nlohmann::ordered_json& j) {
        if (fixes_only && j["type"] != "fix") return;
        std::fputs(j.dump().c_str(), stdout);
        std::fputc('\n', stdout);
        std::fflush(stdout);  // live use behind a pipe (a failed write is reported at the end)
      },
      [&](std::uint64_t offset, const std::string& what) {
        if (!quiet) std::fprintf(stderr, "dss decode: byte %" PRIu64 ": %s\n",
                                 offset, what.c_str());
      });
  std::uint8_t buf[4096];
  for (;;) {
    const std::size_t n = std::fread(buf, 1, sizeof buf, in);
    if (n > 0) decoder.push(buf, n);
    if (n < sizeof buf) {
      if (std::ferror(in)) {
        std::fprintf(stderr, "dss decode: read error on %s\n", input.c_str());
        if (in != stdin) std::fclose(in);
        return 1;
      }
      if (std::feof(in)) break;
    }
  }
  if (in != stdin) std::fclose(in);
  decoder.finish();
  const auto& c = decoder.counts();
  const auto& fc = decoder.frame_counters();
  std::fprintf(stderr,
               "dss decode: %" PRIu64 " fixes, %" PRIu64 " status, %" PRIu64 " ack, %" PRIu64
               " nak, %" PRIu64 " settings; %" PRIu64 " bad frames (crc %u, cut short %u, too long %u, "
               "too short %u, version %u, bad payload %" PRIu64 ", unterminated %" PRIu64 "); %" PRIu64
               " implausible fixes shown invalid; %" PRIu64 " unknown ids skipped\n",
               c.fixes, c.statuses, c.acks, c.naks, c.settings, decoder.bad_frames(), fc.bad_crc,
               fc.truncated, fc.overruns, fc.too_short, fc.bad_version, c.bad_payloads,
               c.unterminated, c.implausible_fixes, c.unknown_ids);
  return finish_stdout("dss decode",
                       strict && (decoder.bad_frames() > 0 || c.implausible_fixes > 0) ? kExitRejected
                                                                                       : kExitOk);
}

}  // namespace dss::tools
