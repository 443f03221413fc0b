#include "emulators/tilt_device.hpp"

#include <cstdio>
#include <cstdlib>

namespace dss::emu {

using tufftilt::D801Format;

std::string TiltDevice::format_reading(D801Format f, double x, double y, double t, const std::string& sn) {
  char buf[128];
  if (f == D801Format::kSim) {
    std::snprintf(buf, sizeof buf, "$%07.3f,%07.3f,%07.3f,%s\r\n", x, y, t, sn.c_str());
  } else {
    char body[112];
    std::snprintf(body, sizeof body, "YXXDR,A,%07.3f,D,N,A,%07.3f,D,E,C,%07.3f,C,T-%s", y, x, t, sn.c_str());
    std::snprintf(buf, sizeof buf, "$%s*%02X\r\n", body,
                  tufftilt::nmea_checksum(body, std::char_traits<char>::length(body)));
  }
  return buf;
}

void TiltDevice::send_line(const std::string& s, std::uint64_t due_us, bool reading) {
  PendingReply r;
  r.bytes.assign(s.begin(), s.end());
  r.due_us = due_us;
  r.reading = reading;
  outbox.push_back(std::move(r));
}

void TiltDevice::send_reading(std::uint64_t now_us, std::uint64_t due_us) {
  const TiltObservation o = scene_.tilt_reading(utc_us(now_us, scene_.config().t0_utc_us));
  // Logged as printed: printf rounds the binary value, so round(v * 1000) / 1000 differs from the
  // wire text at near-ties (a drifting temperature hits them about once in 4000 readings).
  const auto as_printed = [](double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%07.3f", v);
    return std::strtod(text, nullptr);
  };
  sent_log.push_back({as_printed(o.x_deg), as_printed(o.y_deg), as_printed(o.temp_c)});
  send_line(format_reading(format, o.x_deg, o.y_deg, o.temp_c, serial_), due_us, true);
}

void TiltDevice::command(const std::string& line, std::uint64_t now_us) {
  if (echo) send_line(line + "\r\n", now_us, false);
  if (line.size() < 5 || line[0] != '*') return;
  const std::string target = line.substr(1, 2), cmd = line.substr(5);
  if (target != id_ && target != "99") return;
  ++requests;
  if (faults && faults->ignore_request()) return;
  if (cmd == "XY") {
    send_reading(now_us, now_us + latency_us);
  } else if (cmd == "XYC-OFF") {
    continuous_period_us = 0;
  } else if (cmd == "XYC0" || cmd == "XYC1" || cmd == "XYC2") {
    continuous_period_us = cmd == "XYC0" ? 1'000'000 : cmd == "XYC1" ? 250'000 : 100'000;
    next_continuous_us_ = now_us;
  } else if (cmd == "SO-XDR") {
    format = D801Format::kXdr;
  } else if (cmd == "SO-SIM") {
    format = D801Format::kSim;
  } else if (cmd.rfind("SO-", 0) == 0) {
    send_line("ERR XY-SO BAD PARAMETER\r\n", now_us + 1000, false);
  } else if (cmd == "ECHO-OFF") {
    echo = false;
  } else if (cmd == "ECHO-ON") {
    echo = true;
  } else {
    send_line("ERR " + cmd + " UNKNOWN COMMAND\r\n", now_us + 1000, false);
  }
}

void TiltDevice::on_byte(std::uint8_t b, std::uint64_t now_us) {
  if (b == '\n') {
    command(line_, now_us);
    line_.clear();
  } else if (b != '\r') {
    if (line_.size() < 256) line_.push_back(static_cast<char>(b));
  }
}

void TiltDevice::tick(std::uint64_t now_us) {
  if (continuous_period_us == 0 || now_us < next_continuous_us_) return;
  next_continuous_us_ = now_us + continuous_period_us;
  send_reading(now_us, now_us);
}

}  // namespace dss::emu
