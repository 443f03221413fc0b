#include "tools/deflection_upload.hpp"

#include <cstdio>

#include "protocol/commands.hpp"
#include "tools/command_link.hpp"
#include "tools/port_spec.hpp"

namespace dss::tools {

namespace {

constexpr const char* kTool = "dss deflection";
constexpr double kTimeoutS = 2.0;
constexpr int kAttempts = 3;

// The firmware's range of each field (protocol/settings.hpp).
struct RangeCheck {
  bool ok = true;
  void f64(double& v, double lo, double hi) { ok = ok && v >= lo && v <= hi; }
};

}  // namespace

bool upload_deflection(const std::string& port_spec, double xi_arcsec, double eta_arcsec) {
  protocol::DeflectionSettings d{xi_arcsec, eta_arcsec};
  RangeCheck range;
  protocol::visit_fields(d, range);
  if (!range.ok) {
    std::fprintf(stderr, "%s: xi %.3f, eta %.3f arcsec lie outside the firmware's deflection range; not sent\n", kTool,
                 xi_arcsec, eta_arcsec);
    return false;
  }
  std::uint8_t payload[64];
  const std::size_t n = protocol::encode_group(d, payload, sizeof payload);
  std::string error;
  auto opened = open_port(port_spec, hal::line_8n1(115200), error);
  if (!opened) {
    std::fprintf(stderr, "%s: %s\n", kTool, error.c_str());
    return false;
  }
  Link link(opened->port());
  const std::optional<Reply> reply = command(link, protocol::kCmdSetDeflection, payload, n, kTimeoutS, kAttempts, kTool);
  if (!reply || !reply->ack) {
    std::fprintf(stderr, "%s: SET_DEFLECTION %s\n", kTool,
                 reply ? protocol::to_string(static_cast<protocol::NakReason>(reply->nak_msg.reason))
                       : "had no reply");
    return false;
  }
  const std::optional<protocol::Settings> now = read_back(link, kTimeoutS, kAttempts);
  if (!now || now->deflection.xi_arcsec != xi_arcsec || now->deflection.eta_arcsec != eta_arcsec) {
    std::fprintf(stderr, "%s: acknowledged, but the settings read back %s\n", kTool,
                 now ? "differ from what was sent" : "could not be read");
    return false;
  }
  std::fprintf(stderr, "%s: uploaded to %s and read back (settings CRC 0x%08x)\n", kTool, port_spec.c_str(),
               reply->ack_msg.settings_crc);
  return true;
}

}  // namespace dss::tools
