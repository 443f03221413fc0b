// `dss upload-calibration`: sends a calibration (the output of `dss calibrate`, a configuration,
// or a bare docs/file-formats.md calibration object) to the running firmware as SET_CALIBRATION over its
// command link, waits for the ACK or NAK, and reads the settings back (GET_SETTINGS) to show
// what the firmware now uses. The values are checked against the firmware's ranges before
// sending (--no-local-check sends them anyway, so that the firmware's own refusal can be seen).
// stdout: one JSON object; exit 0 only when the firmware acknowledged and reads back the values.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <thread>

#include "host/calibration_settings.hpp"
#include "host/config.hpp"
#include "protocol/commands.hpp"
#include "protocol/frame.hpp"
#include "protocol/messages.hpp"
#include "protocol/settings.hpp"
#include "tools/command_link.hpp"
#include "tools/port_spec.hpp"
#include "tools/output_file.hpp"
#include "tools/subcommands.hpp"

namespace dss::tools {

namespace {

using nlohmann::ordered_json;

ordered_json to_json(const protocol::CalibrationSettings& s) {
  ordered_json j;
  j["r_x"] = {s.r_x_rad[0], s.r_x_rad[1], s.r_x_rad[2]};
  j["r_y"] = {s.r_y_rad[0], s.r_y_rad[1], s.r_y_rad[2]};
  j["dt_s"] = s.dt_s;
  j["dphi_rad"] = s.dphi_rad;
  j["S"] = {s.scale[0], s.scale[1]};
  j["K_S"] = {s.k_scale_per_c[0], s.k_scale_per_c[1]};
  j["K_Z"] = {s.k_zero_rad_per_c[0], s.k_zero_rad_per_c[1]};
  j["T_cal_c"] = s.t_cal_c;
  return j;
}

// The next STATUS message (the firmware sends one a second), for its calibration flag.
std::optional<protocol::StatusMessage> next_status(Link& link, double timeout_s) {
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(timeout_s));
  protocol::Frame f;
  while (link.next(f, deadline)) {
    protocol::StatusMessage m;
    if (f.message_id == protocol::kMsgStatus && protocol::decode_status(f.payload, f.payload_size, m)) {
      return m;
    }
  }
  return std::nullopt;
}

bool same(const protocol::CalibrationSettings& a, const protocol::CalibrationSettings& b) {
  std::uint8_t x[256], y[256];
  const std::size_t nx = protocol::encode_group(a, x, sizeof x);
  const std::size_t ny = protocol::encode_group(b, y, sizeof y);
  return nx == ny && nx > 0 && std::memcmp(x, y, nx) == 0;
}

}  // namespace

int run_upload_calibration(int argc, char** argv) {
  CLI::App app{"Upload a calibration to the running firmware (SET_CALIBRATION), wait for its "
               "ACK or NAK and read the settings back. FILE: the JSON of dss calibrate, a "
               "configuration, or a bare calibration object."};
  app.name("dss upload-calibration");
  std::string port_spec, file;
  std::uint32_t baud = 115200;
  double timeout_s = 2.0;
  int attempts = 3;
  bool no_local_check = false;
  app.add_option("--port", port_spec, "command link: tty path, tcp:HOST:PORT or usb:VID:PID")->required();
  app.add_option("--baud", baud, "baud rate of a tty link")->check(CLI::Range(1200, 4000000));
  app.add_option("--timeout-s", timeout_s, "wait this long for each reply")->check(CLI::Range(0.05, 60.0));
  app.add_option("--attempts", attempts, "send a command this many times without a reply")->check(CLI::Range(1, 20));
  app.add_flag("--no-local-check", no_local_check,
               "send even values outside the firmware's ranges (to see its NAK)");
  app.add_option("FILE", file, "calibration JSON")->required();
  app.get_formatter()->column_width(30);
  CLI11_PARSE(app, argc, argv);

  std::ifstream in(file);
  if (!in) {
    std::fprintf(stderr, "dss upload-calibration: cannot open '%s'\n", file.c_str());
    return 1;
  }
  std::stringstream text;
  text << in.rdbuf();
  // A bare calibration object is wrapped; a configuration or dss calibrate's output is used as
  // it stands (the configuration parser ignores their other fields).
  std::string body = text.str();
  try {
    const nlohmann::json j = nlohmann::json::parse(body);
    if (!j.is_object()) throw std::runtime_error("not a JSON object");
    if (!j.contains("calibration")) body = nlohmann::json{{"calibration", j}}.dump();
    if (const auto u = j.find("usable"); u != j.end() && *u == false) {
      std::fprintf(stderr,
                   "dss upload-calibration: %s: dss calibrate marked this result unusable "
                   "(parameters at their bounds: %s); not sent\n",
                   file.c_str(), j.value("at_bound", nlohmann::json::array()).dump().c_str());
      return kExitRejected;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dss upload-calibration: %s: %s\n", file.c_str(), e.what());
    return 1;
  }
  host::Config config;
  const host::ConfigParseResult pr = host::parse_config(
      body, config, no_local_check ? host::CalibrationRanges::kUnchecked : host::CalibrationRanges::kFirmware);
  if (!pr.ok) {
    std::fprintf(stderr, "dss upload-calibration: %s: %s\n", file.c_str(), pr.error.c_str());
    return 1;
  }
  if (config.calibration_cov.present)
    std::fprintf(stderr, "dss upload-calibration: %s: calibration_cov is not sent: the firmware has no "
                         "settings group for it yet (docs/calibration.md, \"Calibration uncertainty in "
                         "fixes\"); its fixes count sensor noise only\n", file.c_str());
  protocol::CalibrationSettings cal = host::calibration_settings(config);
  std::uint8_t payload[256];
  const std::size_t n = protocol::encode_group(cal, payload, sizeof payload);

  std::string error;
  auto opened = open_port(port_spec, hal::line_8n1(baud), error);
  if (!opened) {
    std::fprintf(stderr, "dss upload-calibration: %s\n", error.c_str());
    return 1;
  }
  Link link(opened->port());
  std::fprintf(stderr, "dss upload-calibration: sending SET_CALIBRATION to %s\n", port_spec.c_str());
  const std::optional<Reply> reply =
      command(link, protocol::kCmdSetCalibration, payload, n, timeout_s, attempts, "dss upload-calibration");
  if (!reply) {
    std::fprintf(stderr, "dss upload-calibration: the firmware did not answer\n");
    return 1;
  }
  const std::optional<protocol::Settings> now = read_back(link, timeout_s, attempts);
  ordered_json out;
  out["ack"] = reply->ack;
  if (reply->ack) {
    out["settings_crc"] = reply->ack_msg.settings_crc;
  } else {
    out["nak"] = protocol::to_string(static_cast<protocol::NakReason>(reply->nak_msg.reason));
    if (reply->nak_msg.field != 0xFF) out["field"] = host::calibration_field_name(reply->nak_msg.field);
  }
  out["sent"] = to_json(cal);
  bool verified = false;
  if (now) {
    out["in_use"] = to_json(now->calibration);
    out["calibration_set"] = now->calibration_set != 0;
    verified = reply->ack && same(now->calibration, cal) && now->calibration_set != 0;
  }
  out["verified"] = verified;
  // The firmware's own word on whether it now fixes with a calibration (STATUS flag bit 1).
  if (const auto st = next_status(link, 2.5)) {
    out["default_calibration_in_use"] = (st->flags & protocol::kStatusDefaultCalibration) != 0;
  }
  std::printf("%s\n", out.dump().c_str());
  if (!reply->ack) {
    std::fprintf(stderr, "dss upload-calibration: refused by the firmware: %s%s%s\n",
                 out["nak"].get<std::string>().c_str(), reply->nak_msg.field != 0xFF ? " at " : "",
                 reply->nak_msg.field != 0xFF ? host::calibration_field_name(reply->nak_msg.field) : "");
    return 1;
  }
  if (!verified) {
    std::fprintf(stderr, "dss upload-calibration: acknowledged, but the settings read back %s\n",
                 now ? "differ from what was sent" : "could not be read");
    return 1;
  }
  std::fprintf(stderr, "dss upload-calibration: acknowledged and read back (settings CRC 0x%08x)\n",
               reply->ack_msg.settings_crc);
  return finish_stdout("dss upload-calibration", kExitOk);
}

}  // namespace dss::tools
