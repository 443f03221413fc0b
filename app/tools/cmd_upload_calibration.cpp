// `dss upload-calibration`: sends a calibration (the output of `dss calibrate`, a configuration,
// or a bare docs/file-formats.md calibration object) to the running firmware as SET_CALIBRATION over its
// command link, and its calibration_cov, when the file has one, as SET_CALIBRATION_COV's two
// parts (the float factor of host/calibration_settings.hpp); waits for each ACK or NAK, and
// reads the settings back (GET_SETTINGS) to show what the firmware now uses. The values are checked against the firmware's ranges before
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
#include "protocol/calibration_cov_link.hpp"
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

bool same(const protocol::CalibrationCovSettings& a, const protocol::CalibrationCovSettings& b) {
  return a.present == b.present && std::memcmp(a.factor, b.factor, sizeof a.factor) == 0;
}

constexpr const char* kTool = "dss upload-calibration";

// The file as a configuration: a bare calibration object is wrapped; a configuration or dss
// calibrate's output is used as it stands (the configuration parser ignores their other fields).
int read_input(const std::string& file, bool no_local_check, host::Config& config) {
  std::ifstream in(file);
  if (!in) {
    std::fprintf(stderr, "%s: cannot open '%s'\n", kTool, file.c_str());
    return kExitRejected;
  }
  std::stringstream text;
  text << in.rdbuf();
  std::string body = text.str();
  try {
    const nlohmann::json j = nlohmann::json::parse(body);
    if (!j.is_object()) throw std::runtime_error("not a JSON object");
    if (!j.contains("calibration")) body = nlohmann::json{{"calibration", j}}.dump();
    if (const auto u = j.find("usable"); u != j.end() && *u == false) {
      std::fprintf(stderr, "%s: %s: dss calibrate marked this result unusable (parameters at their bounds: %s); not sent\n",
                   kTool, file.c_str(), j.value("at_bound", nlohmann::json::array()).dump().c_str());
      return kExitRejected;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s: %s\n", kTool, file.c_str(), e.what());
    return kExitRejected;
  }
  const host::ConfigParseResult pr = host::parse_config(
      body, config, no_local_check ? host::CalibrationRanges::kUnchecked : host::CalibrationRanges::kFirmware);
  if (!pr.ok) {
    std::fprintf(stderr, "%s: %s: %s\n", kTool, file.c_str(), pr.error.c_str());
    return kExitRejected;
  }
  return kExitOk;
}

struct Options {
  std::string port_spec, file;
  std::uint32_t baud = 115200;
  double timeout_s = 2.0;
  int attempts = 3;
  bool no_local_check = false;
};

// The covariance's two parts (SET_CALIBRATION, already acknowledged, cleared the old one).
// Fills out["calibration_cov"]; false when a part was refused or unanswered.
bool send_covariance(Link& link, const Options& o, const protocol::CalibrationCovSettings& cov,
                     double max_error, ordered_json& out) {
  ordered_json& j = out["calibration_cov"];
  j["max_relative_error"] = max_error;
  for (int part = 0; part < protocol::kCovParts; ++part) {
    std::uint8_t payload[protocol::kMaxPayload];
    const std::size_t n = protocol::encode_set_calibration_cov(cov, part, payload, sizeof payload);
    const std::optional<Reply> r =
        command(link, protocol::kCmdSetCalibrationCov, payload, n, o.timeout_s, o.attempts, kTool);
    if (r && r->ack) continue;
    j["ack"] = false;
    j["part"] = part;
    if (r) {
      j["nak"] = protocol::to_string(static_cast<protocol::NakReason>(r->nak_msg.reason));
      if (r->nak_msg.field != 0xFF) j["field"] = r->nak_msg.field;
    }
    std::fprintf(stderr, "%s: SET_CALIBRATION_COV part %d %s\n", kTool, part,
                 r ? j["nak"].get<std::string>().c_str() : "had no reply");
    return false;
  }
  j["ack"] = true;
  return true;
}

// What the firmware now uses against what was sent; the verdict in out["verified"].
bool verify(const std::optional<protocol::Settings>& now, const protocol::CalibrationSettings& cal,
            const protocol::CalibrationCovSettings& cov, bool acked, ordered_json& out) {
  bool verified = false;
  if (now) {
    out["in_use"] = to_json(now->calibration);
    out["calibration_set"] = now->calibration_set != 0;
    out["calibration_cov_in_use"] = now->calibration_cov.present != 0;
    verified = acked && same(now->calibration, cal) && now->calibration_set != 0 &&
               same(now->calibration_cov, cov);
  }
  out["verified"] = verified;
  return verified;
}

int report(const Reply& reply, bool verified, bool read, ordered_json& out) {
  std::printf("%s\n", out.dump().c_str());
  if (!reply.ack) {
    const bool field = reply.nak_msg.field != 0xFF;
    std::fprintf(stderr, "%s: refused by the firmware: %s%s%s\n", kTool, out["nak"].get<std::string>().c_str(),
                 field ? " at " : "", field ? host::calibration_field_name(reply.nak_msg.field) : "");
    return kExitRejected;
  }
  if (!verified) {
    std::fprintf(stderr, "%s: acknowledged, but the settings read back %s\n", kTool,
                 read ? "differ from what was sent" : "could not be read");
    return kExitRejected;
  }
  std::fprintf(stderr, "%s: acknowledged and read back (settings CRC 0x%08x)\n", kTool,
               reply.ack_msg.settings_crc);
  return finish_stdout(kTool, kExitOk);
}

}  // namespace

int run_upload_calibration(int argc, char** argv) {
  CLI::App app{"Upload a calibration to the running firmware (SET_CALIBRATION, and its covariance "
               "with SET_CALIBRATION_COV when the file has calibration_cov), wait for the ACK or "
               "NAK and read the settings back. FILE: the JSON of dss calibrate, a configuration, "
               "or a bare calibration object."};
  app.name(kTool);
  Options o;
  app.add_option("--port", o.port_spec, "command link: tty path, tcp:HOST:PORT or usb:VID:PID")->required();
  app.add_option("--baud", o.baud, "baud rate of a tty link")->check(CLI::Range(1200, 4000000));
  app.add_option("--timeout-s", o.timeout_s, "wait this long for each reply")->check(CLI::Range(0.05, 60.0));
  app.add_option("--attempts", o.attempts, "send a command this many times without a reply")->check(CLI::Range(1, 20));
  app.add_flag("--no-local-check", o.no_local_check,
               "send even values outside the firmware's ranges (to see its NAK)");
  app.add_option("FILE", o.file, "calibration JSON")->required();
  app.get_formatter()->column_width(30);
  CLI11_PARSE(app, argc, argv);

  host::Config config;
  if (const int rc = read_input(o.file, o.no_local_check, config); rc != kExitOk) return rc;
  const protocol::CalibrationSettings cal = host::calibration_settings(config);
  protocol::CalibrationCovSettings cov;  // absent unless the file has one
  double max_error = 0.0;
  if (config.calibration_cov.present) {
    if (const std::string why = host::calibration_cov_factor(config.calibration_cov.p, cov, max_error); !why.empty()) {
      std::fprintf(stderr, "%s: %s: %s; not sent\n", kTool, o.file.c_str(), why.c_str());
      return kExitRejected;
    }
  }
  std::uint8_t payload[256];
  const std::size_t n = protocol::encode_group(cal, payload, sizeof payload);

  std::string error;
  auto opened = open_port(o.port_spec, hal::line_8n1(o.baud), error);
  if (!opened) {
    std::fprintf(stderr, "%s: %s\n", kTool, error.c_str());
    return kExitRejected;
  }
  Link link(opened->port());
  std::fprintf(stderr, "%s: sending SET_CALIBRATION%s to %s\n", kTool,
               cov.present ? " and SET_CALIBRATION_COV" : "", o.port_spec.c_str());
  const std::optional<Reply> reply =
      command(link, protocol::kCmdSetCalibration, payload, n, o.timeout_s, o.attempts, kTool);
  if (!reply) {
    std::fprintf(stderr, "%s: the firmware did not answer\n", kTool);
    return kExitRejected;
  }
  ordered_json out;
  out["ack"] = reply->ack;
  if (reply->ack) {
    out["settings_crc"] = reply->ack_msg.settings_crc;
  } else {
    out["nak"] = protocol::to_string(static_cast<protocol::NakReason>(reply->nak_msg.reason));
    if (reply->nak_msg.field != 0xFF) out["field"] = host::calibration_field_name(reply->nak_msg.field);
  }
  out["sent"] = to_json(cal);
  out["calibration_cov_sent"] = cov.present != 0;
  const bool cov_ok = !reply->ack || !cov.present || send_covariance(link, o, cov, max_error, out);
  const std::optional<protocol::Settings> now = read_back(link, o.timeout_s, o.attempts);
  const bool verified = verify(now, cal, cov, reply->ack && cov_ok, out);
  // The firmware's own word on whether it now fixes with a calibration (STATUS flag bit 1).
  if (const auto st = next_status(link, 2.5)) {
    out["default_calibration_in_use"] = (st->flags & protocol::kStatusDefaultCalibration) != 0;
  }
  return report(*reply, verified, now.has_value(), out);
}

}  // namespace dss::tools
